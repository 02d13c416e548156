// Pose-graph optimisation with Ceres, sparse Cholesky through SuiteSparse.
//
// Residual of an edge (from i to j, measurement Z, information L^T L):
//   r = sqrt(w) L [ t_err ; rot_err ],  E = Z^-1 T_i^-1 T_j,
//   3D: t_err = trans(E), rot_err = 2 vec(quat(E)) (the rotation vector to first order)
//   2D: poses (x, y, theta); t_err = trans(E), rot_err = wrap(theta_j - theta_i - theta_Z)
// with automatic differentiation; 3D rotations on ceres::EigenQuaternionManifold. The first pose
// is held fixed (the gauge), and the first of each part the edges do not join to it (several
// robots whose joining closures were all rejected keep their own frames). The linear solver is
// SPARSE_NORMAL_CHOLESKY with SuiteSparse (CHOLMOD); the result reports what Ceres' Summary says it
// used.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "concord/core/result.h"
#include "concord/core/robust_loss.h"
#include "concord/pose_graph/pose_graph.h"

namespace concord::pose_graph {

struct OptimizeParams {
  int max_iterations = 100;
  // Ceres' evaluation threads. Above 1 the cost is summed in per-thread parts, so the solution's
  // last digits depend on the count; the CLI keeps 1 (same output for any --threads).
  int threads = 1;
  std::optional<RobustLoss> loop_closure_loss;  // kernel on loop closures (odometry stays L2)
  // Poses held at their initial values, besides the graph's own (PoseGraph::fixed, the file's FIX
  // lines); and the first pose of each connected part of the weighted edges that holds none of
  // them (the gauge; none held and one part: the first pose alone). A local solve (a window of
  // the trajectory with its boundary fixed) lists the boundary here.
  std::vector<std::size_t> constant_poses;
  // Called after each Ceres iteration with the number done (progress of long solves).
  std::function<void(int)> on_iteration;
  Status validate() const;
};

struct OptimizeResult {
  std::vector<Eigen::Isometry3d> poses;
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  bool converged = false;
  std::string linear_solver;   // e.g. "SPARSE_NORMAL_CHOLESKY"
  std::string sparse_library;  // e.g. "SUITE_SPARSE"
  double seconds = 0.0;
};

// edge_weights: one weight >= 0 per edge (0 leaves the edge out); empty = all 1.
Result<OptimizeResult> optimize(const PoseGraph& graph,
                                const std::vector<Eigen::Isometry3d>& initial,
                                const std::vector<double>& edge_weights,
                                const OptimizeParams& params);

// Whitened squared error r^T r (w = 1) of every edge at the given poses.
std::vector<double> edge_errors(const PoseGraph& graph,
                                const std::vector<Eigen::Isometry3d>& poses);

}  // namespace concord::pose_graph
