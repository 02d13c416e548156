#include "concord/pose_graph/outliers.h"

#include <algorithm>
#include <cmath>

#include "concord/core/random.h"
#include "concord/geometry/se3.h"

namespace concord::pose_graph {

Result<OutlierMode> parse_outlier_mode(const std::string& name) {
  if (name == "random") return OutlierMode::kRandom;
  if (name == "grouped") return OutlierMode::kGrouped;
  return invalid_argument("unknown outlier mode '" + name + "' (valid: random, grouped)");
}

Result<std::vector<bool>> inject_outliers(PoseGraph& graph, const OutlierParams& params,
                                          const std::vector<Eigen::Isometry3d>* reference) {
  const std::size_t n = graph.num_poses();
  const std::vector<Eigen::Isometry3d>& truth = reference ? *reference : graph.initial;
  if (truth.size() != n) return invalid_argument("outlier injection: reference has the wrong size");
  if (params.count > 0 && n < 4) {
    return invalid_argument("outlier injection needs at least 4 poses, the graph has " +
                            std::to_string(n));
  }
  if (params.mode == OutlierMode::kGrouped &&
      (params.group_size < 1 || params.group_size * 2 + 2 > n)) {
    return invalid_argument("outlier group_size must be >= 1 and small against the pose count");
  }
  // Each pose's odometry chain (pose_graph.h): a chain is a run of poses, so one chain's span
  // is [first, last] in pose order.
  const std::vector<std::size_t> chain = chain_of_poses(graph);
  std::vector<std::size_t> chain_last(n > 0 ? chain.back() + 1 : 0, 0);
  for (std::size_t k = 0; k < n; ++k) chain_last[chain[k]] = k;
  if (params.between_chains && params.count > 0 && chain_last.size() < 2) {
    return invalid_argument(
        "outliers between odometry chains need a graph of several chains (robots), this one has " +
        std::to_string(chain_last.size()));
  }
  const auto allowed = [&](std::size_t u, std::size_t v) {
    return !params.between_chains || chain[u] != chain[v];
  };
  // A group of `span` closures from u and v stays within u's and v's chains.
  const auto group_fits = [&](std::size_t u, std::size_t v, std::size_t span) {
    return !params.between_chains ||
           (u + span - 1 <= chain_last[chain[u]] && v + span - 1 <= chain_last[chain[v]]);
  };
  std::vector<bool> injected(graph.edges.size(), false);
  // Information of injected closures: the median loop closure's (by trace), else odometry's.
  io::Matrix6d information =
      graph.edges.empty() ? io::Matrix6d::Identity() : graph.edges.front().information;
  if (!graph.loop_closures.empty()) {
    std::vector<std::size_t> sorted = graph.loop_closures;
    std::sort(sorted.begin(), sorted.end(), [&](std::size_t a, std::size_t b) {
      return graph.edges[a].information.trace() < graph.edges[b].information.trace();
    });
    information = graph.edges[sorted[sorted.size() / 2]].information;
  }
  Eigen::Vector3d lo = truth[0].translation(), hi = lo;
  for (const Eigen::Isometry3d& p : truth) {
    lo = lo.cwiseMin(p.translation());
    hi = hi.cwiseMax(p.translation());
  }
  const Eigen::Vector3d extent = (hi - lo).cwiseMax(Eigen::Vector3d::Constant(1.0));
  Rng rng(params.seed);
  const bool planar = graph.dimension == 2;
  auto random_relative = [&]() {
    Eigen::Isometry3d z = Eigen::Isometry3d::Identity();
    for (int a = 0; a < (planar ? 2 : 3); ++a)
      z.translation()[a] = rng.uniform(-extent[a], extent[a]);
    if (planar) {
      z.linear() =
          Eigen::AngleAxisd(rng.uniform(-M_PI, M_PI), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    } else {
      Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
      z.linear() = q.normalized().toRotationMatrix();
    }
    return z;
  };
  const double min_translation = 0.1 * (hi - lo).norm(), min_angle = 20.0 * M_PI / 180.0;
  auto wrong_enough = [&](std::size_t u, std::size_t v, const Eigen::Isometry3d& z) {
    const Eigen::Isometry3d error = (truth[u].inverse() * truth[v]).inverse() * z;
    return error.translation().norm() > min_translation ||
           geometry::rotation_angle(error.linear()) > min_angle;
  };
  auto add = [&](std::size_t u, std::size_t v, const Eigen::Isometry3d& z) {
    PoseGraph::Edge e;
    e.from = u;
    e.to = v;
    e.measurement = z;
    e.information = information;
    e.odometry = false;
    graph.loop_closures.push_back(graph.edges.size());
    graph.edges.push_back(e);
    injected.push_back(true);
  };
  std::size_t added = 0;
  // Draws are rejected until they fit; a graph where none can (chains shorter than a group) must
  // end in an error, not a loop without end.
  const std::size_t max_draws = 100000 + 1000 * params.count;
  for (std::size_t draws = 0; added < params.count; ++draws) {
    if (draws == max_draws) {
      return invalid_argument("outlier injection: placed " + std::to_string(added) + " of " +
                              std::to_string(params.count) + " wrong closures in " +
                              std::to_string(max_draws) +
                              " draws (the graph leaves too few pose pairs that fit)");
    }
    if (params.mode == OutlierMode::kRandom) {
      std::size_t u = rng.below(n), v = rng.below(n);
      if (u == v || (u > v ? u - v : v - u) <= 1 || !allowed(u, v)) continue;
      const Eigen::Isometry3d z = random_relative();
      if (!wrong_enough(u, v, z)) continue;
      add(u, v, z);
      ++added;
    } else {
      const std::size_t span = params.group_size;
      const std::size_t u = rng.below(n - span), v = rng.below(n - span);
      if ((u > v ? u - v : v - u) <= span + 1 || !allowed(u, v) || !group_fits(u, v, span)) {
        continue;
      }
      const Eigen::Isometry3d wrong = random_relative();  // the aliased T_u^-1 T_v
      if (!wrong_enough(u, v, wrong)) continue;
      for (std::size_t m = 0; m < span && added < params.count; ++m, ++added) {
        // Consistent with `wrong` along the initial trajectory: T_{u+m}^-1 T_u wrong T_v^-1
        // T_{v+m}.
        const Eigen::Isometry3d z =
            truth[u + m].inverse() * truth[u] * wrong * truth[v].inverse() * truth[v + m];
        add(u + m, v + m, z);
      }
    }
  }
  return injected;
}

}  // namespace concord::pose_graph
