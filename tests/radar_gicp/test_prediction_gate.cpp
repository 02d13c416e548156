// The body gate's parts against independent answers: single linkage against connected
// components of the brute-force neighbour graph, and the body test at both sides of its bound.
#include <gtest/gtest.h>

#include <functional>

#include "concord/core/random.h"
#include "prediction_gate.h"

namespace concord::radar_gicp {
namespace {

// Every pair within the radius is an edge; the groups are the graph's connected components.
TEST(LinkWithin, MatchesTheComponentsOfTheBruteForceNeighbourGraph) {
  Rng rng(7);
  for (const double radius : {0.3, 1.0, 2.5}) {
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 300; ++i) {
      points.emplace_back(rng.uniform(0.0, 20.0), rng.uniform(0.0, 10.0), rng.uniform(0.0, 2.0));
    }
    points.push_back(points[5]);  // a duplicate joins its twin's group
    const std::vector<std::size_t> group = link_within(points, radius);
    ASSERT_EQ(group.size(), points.size());
    const std::size_t n = points.size();
    std::vector<std::size_t> component(n, n);
    for (std::size_t start = 0; start < n; ++start) {
      if (component[start] != n) continue;
      std::vector<std::size_t> stack{start};
      component[start] = start;  // the smallest index: components are found in index order
      while (!stack.empty()) {
        const std::size_t i = stack.back();
        stack.pop_back();
        for (std::size_t j = 0; j < n; ++j) {
          if (component[j] == n && (points[i] - points[j]).norm() <= radius) {
            component[j] = start;
            stack.push_back(j);
          }
        }
      }
    }
    EXPECT_EQ(group, component) << "radius " << radius;
    EXPECT_EQ(group[n - 1], group[5]);
  }
  EXPECT_TRUE(link_within({}, 1.0).empty());
}

// Twenty matches of a mover 1 m ahead of the sensor, ten of a static patch 5 m to its left and a
// pair 12 m away, each source and target point with 0.1 m isotropic noise (0.02 m^2 per axis for
// the pair of points), a prediction with 1 cm translation and 1e-4 rad rotation spread. The
// mover shifted by d along x: each match's own test reads d^2 / 0.0201 (about 1 for these d),
// the body's d^2 / (0.02 / 20 + 1e-4) (the rotation's share, 1e-8 at 1 m, aside), so the bound
// 16.27 falls between d = 0.12 m (13.1) and d = 0.15 m (20.5). The pair is no body and stays.
// When every body is off (the static patch shifted 0.3 m too: 43 for its ten matches), the
// prediction is what is wrong and
// nothing is held back.
TEST(PredictionGate, HoldsBackABodyWhoseMeanIsOffThePrediction) {
  PreparedCloud source;
  for (int i = 0; i < 32; ++i) {
    source.points.push_back(i < 20   ? Eigen::Vector3d(1.0, 0.025 * i, 0.0)
                            : i < 30 ? Eigen::Vector3d(1.0, 5.0 + 0.05 * (i - 20), 0.0)
                                     : Eigen::Vector3d(1.0, 12.0 + 0.1 * (i - 30), 0.0));
    source.covariances.push_back(0.01 * Eigen::Matrix3d::Identity());
  }
  const MotionPrior translation;  // the prediction: the identity
  const RotationPrior rotation;
  const Eigen::Matrix3d rotation_cov = 1e-8 * Eigen::Matrix3d::Identity();
  // A gate per target cloud: it keeps each match's terms for the next call.
  const auto gate = [&](double translation_var) {
    return PredictionGate(source, translation, translation_var * Eigen::Matrix3d::Identity(),
                          rotation, rotation_cov, 16.27);
  };
  // The target: each source point shifted by `mover` (the first 20) or `rest`.
  const auto shifted = [&](double mover, double rest) {
    PreparedCloud target;
    for (std::size_t i = 0; i < source.points.size(); ++i) {
      target.points.push_back(source.points[i] + Eigen::Vector3d(i < 20 ? mover : rest, 0, 0));
      target.covariances.push_back(0.01 * Eigen::Matrix3d::Identity());
    }
    return target;
  };
  const auto all_matches = [&] {
    std::vector<Match> matches;
    for (std::size_t i = 0; i < source.points.size(); ++i) matches.push_back({i, i});
    return matches;
  };
  for (const double d : {0.12, 0.15}) {
    const PreparedCloud target = shifted(d, 0.0);
    const std::vector<Match> matches = all_matches();
    PredictionGate tight = gate(1e-4);
    for (const Match& m : matches) EXPECT_TRUE(tight.admits(m, target));  // each alone passes
    const std::vector<std::size_t> held = tight.bodies_off_prediction(matches, source, target, 2.0);
    // Called again (the next ICP iteration), the kept terms give the same answer.
    EXPECT_EQ(tight.bodies_off_prediction(matches, source, target, 2.0), held);
    if (d < 0.13) {
      EXPECT_TRUE(held.empty());
    } else {
      ASSERT_EQ(held.size(), 20u);  // the mover, in order; the patch and the pair stay
      for (std::size_t i = 0; i < held.size(); ++i) EXPECT_EQ(held[i], i);
    }
  }
  const std::vector<Match> matches = all_matches();
  EXPECT_TRUE(gate(1e-4).bodies_off_prediction(matches, source, shifted(0.3, 0.3), 2.0).empty());
  // The prediction's own uncertainty does not average out: with a 0.2 m translation spread the
  // same 0.15 m body is well within it.
  EXPECT_TRUE(gate(0.04).bodies_off_prediction(matches, source, shifted(0.15, 0.0), 2.0).empty());
}

}  // namespace
}  // namespace concord::radar_gicp
