// A pose graph ready to optimise: poses indexed 0..N-1 (file ids mapped in ascending order),
// edges split into odometry (consecutive ids) and loop closures (everything else), and an
// initial guess for files without vertex lines (composition along a spanning tree).
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "concord/core/result.h"
#include "concord/io/g2o.h"

namespace concord::pose_graph {

struct PoseGraph {
  int dimension = 3;
  std::vector<long long> ids;              // file id of pose k, ascending
  std::vector<Eigen::Isometry3d> initial;  // pose k's initial estimate
  struct Edge {
    std::size_t from = 0, to = 0;                                   // pose indices
    Eigen::Isometry3d measurement = Eigen::Isometry3d::Identity();  // T_from^-1 T_to
    io::Matrix6d information = io::Matrix6d::Identity();
    bool odometry = false;  // |id_to - id_from| == 1
    std::size_t line = 0;
  };
  std::vector<Edge> edges;                 // in file order
  std::vector<std::size_t> loop_closures;  // indices into edges, ascending
  std::vector<std::size_t> fixed;          // poses held by the optimiser (the file's FIX lines)

  std::size_t num_poses() const { return ids.size(); }
  // Degrees of freedom of one edge's residual: 3 in 2D (x, y, yaw), 6 in 3D.
  int residual_dof() const { return dimension == 2 ? 3 : 6; }
};

// Which spanning tree an initial guess composes the edge measurements along (from pose 0).
enum class GuessTree {
  // Fewest edges from pose 0, odometry first among a pose's edges: loop closures are shortcuts
  // (sphere2500: pose 50 comes from pose 0 through the closure 0 -> 50, not 50 odometry steps).
  kFewestEdges,
  // Fewest loop closures from pose 0: the odometry chain, closures only to bridge where it is
  // broken: no closure, possibly wrong, bends the guess; but dead reckoning drifts on long
  // trajectories (w20000: least squares from it converges worse than from kFewestEdges).
  kOdometryFirst,
};

// The poses obtained by composing edge measurements along `tree`. Fails with kInvalidInput
// (naming a pose without a path to pose 0) when the graph is disconnected.
Result<std::vector<Eigen::Isometry3d>> compose_along_tree(const PoseGraph& graph, GuessTree tree);

// Maps ids, classifies edges and fills the initial guess: the file's vertices when it has them,
// otherwise compose_along_tree(kFewestEdges); the CLI injects its wrong closures after this, so
// they never shape the guess. Fails with kInvalidInput (naming the parts) when the graph is
// disconnected.
Result<PoseGraph> make_pose_graph(const io::PoseGraphData& data);

// The odometry edge of each step k -> k + 1 (an index into graph.edges, the first in file order),
// kNoStep where none joins them. Each missing step starts another chain of the odometry: another
// robot's trajectory (multi-robot graphs key each robot's poses by consecutive ids), or one
// robot's odometry broken.
inline constexpr std::size_t kNoStep = static_cast<std::size_t>(-1);
std::vector<std::size_t> odometry_steps(const PoseGraph& graph);
std::size_t odometry_chains(const PoseGraph& graph);  // 1 + the missing steps (0 without poses)
// Each pose's chain, 0, 1, ... in pose order (a chain is a run of consecutive poses).
std::vector<std::size_t> chain_of_poses(const PoseGraph& graph);
// Poses that no odometry edge joins to either neighbouring id: chains of one pose. Many of them
// mean a numbering with gaps (keyframes 0, 5, 10, ...), where every edge reads as a loop closure.
std::size_t poses_without_odometry(const PoseGraph& graph);

// Back to the file layout with the given poses (same ids, same edges), for writing.
io::PoseGraphData to_data(const PoseGraph& graph, const std::vector<Eigen::Isometry3d>& poses);

}  // namespace concord::pose_graph
