// Seeded wrong loop closures, the way pose-graph robustness papers test (Sunderhauf & Protzel
// 2012, Mangelson et al. 2018):
//   random    each closure joins two random non-consecutive poses with a random relative pose
//             (translation uniform in the trajectory's bounding box, rotation uniform; yaw only
//             in 2D)
//   grouped   perceptual aliasing: groups of `group_size` closures (u + m -> v + m), all
//             agreeing with one wrong relative pose of (u, v) along the initial trajectory, so
//             they are mutually consistent with each other and only disagree with the truth
// With `between_chains`, every injected closure joins two different odometry chains (several
// robots: wrong inter-robot matches, the failure of multi-robot map merging that PCM was made
// for); a grouped closure's ends stay within their chains.
// Injected closures take the information of the graph's median loop closure (or of its first
// odometry edge when it has none). A drawn closure is kept only when it is actually wrong: its
// relative pose differs from the reference trajectory's (the caller's outlier-free optimum, or
// the initial guess) by more than 10% of the trajectory extent in translation or 20 degrees in
// rotation; otherwise a random draw can land on the truth and count as an "outlier" that any
// method rightly keeps. Same graph, reference, count, mode and seed => the same edges.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "concord/core/result.h"
#include "concord/pose_graph/pose_graph.h"

namespace concord::pose_graph {

enum class OutlierMode { kRandom, kGrouped };
Result<OutlierMode> parse_outlier_mode(const std::string& name);  // random | grouped

struct OutlierParams {
  std::size_t count = 0;
  OutlierMode mode = OutlierMode::kRandom;
  std::size_t group_size = 5;
  std::uint64_t seed = 0;
  bool between_chains = false;  // only closures whose ends lie on different odometry chains
};

// Appends the closures to graph.edges / graph.loop_closures; returns one flag per edge of the
// result (true = injected).
Result<std::vector<bool>> inject_outliers(
    PoseGraph& graph, const OutlierParams& params,
    const std::vector<Eigen::Isometry3d>* reference = nullptr);

}  // namespace concord::pose_graph
