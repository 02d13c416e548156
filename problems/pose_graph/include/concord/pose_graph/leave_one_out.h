// The windowed leave-one-out statistic of loop closures: how much the rest of the graph
// disagrees with each closure.
//
// For a closure c from pose a to pose b kept in a solution x*, the exact leave-one-out
// likelihood-ratio statistic is 2 (F(x*) - min_x F_without_c(x)), F the total cost (odometry
// least squares, kept closures under the strategy's kernel): chi^2(d) for a correct closure of a
// linear Gaussian model, larger for one the rest of the graph refutes. The exact form costs one
// full re-optimisation per closure (seconds each on w20000); the windowed form re-optimises only
// the poses within `window` steps of a and of b, every other pose held at x*, over the edges that
// touch them. Both sides (with and without c) are solved in the same window, so the statistic is
// the exact one of that local problem; it is at most the global one, and equals it when the
// graph's response to removing c stays inside the window.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <vector>

#include "concord/core/result.h"
#include "concord/core/robust_loss.h"
#include "concord/pose_graph/pose_graph.h"

namespace concord::pose_graph {

struct LeaveOneOutParams {
  std::size_t window = 20;  // poses on each side of each endpoint re-optimised
  int max_iterations = 100;
  std::optional<RobustLoss> loop_closure_loss;  // the kernel the solution used on closures
  Status validate() const;
};

// One statistic per entry of `kept` (indices into graph.edges, loop closures), in that order.
// `poses`: the solution the closures were kept in.
Result<std::vector<double>> windowed_leave_one_out(const PoseGraph& graph,
                                                   const std::vector<Eigen::Isometry3d>& poses,
                                                   const std::vector<std::size_t>& kept,
                                                   const LeaveOneOutParams& params);

}  // namespace concord::pose_graph
