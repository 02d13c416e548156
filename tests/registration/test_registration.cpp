#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "concord/geometry/se3.h"
#include "concord/registration/correspondence_io.h"
#include "concord/registration/registration.h"
#include "concord/registration/synthetic.h"

namespace concord::registration {
namespace {

RegistrationParams params_for(const std::string& strategy, double noise_bound) {
  RegistrationParams p;
  p.strategy = *RejectionStrategy::parse(strategy);
  p.noise_bound = noise_bound;
  return p;
}

double rotation_error_deg(const geometry::Similarity& est, const Eigen::Matrix3d& truth) {
  return geometry::rotation_distance(est.rotation, truth) * 180.0 / M_PI;
}

// Synthetic sweeps: N = 1000 correspondences in a unit cube, per-axis noise sigma, noise bound
// 5.5 sigma (|e| of a 3-D Gaussian exceeds 5.5 sigma with probability ~1e-6). Success: rotation
// < 1 deg, translation < 1% of the cloud size (the target).
// A clique can hold a few outliers that happen to agree with every inlier distance; at 99%
// outliers (10 inliers in 1000) with sigma = 1 cm, chance cliques of outliers rival the inlier
// clique and even the inliers alone give ~1 deg (docs/benchmarks.md has the success rates), so
// 99% is tested at sigma = 2 mm.
void expect_recovers_rigid_motion(const std::string& strategy, const std::vector<double>& ratios,
                                  double sigma) {
  for (const double ratio : ratios) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      SyntheticCorrespondenceParams gen;
      gen.num_correspondences = 1000;
      gen.outlier_ratio = ratio;
      gen.noise_sigma_m = sigma;
      gen.attach_covariances = strategy.find("mahalanobis") != std::string::npos;
      gen.seed = seed;
      const SyntheticCorrespondences data = *make_synthetic_correspondences(gen);
      const RegistrationResult r =
          register_correspondences(data.set, params_for(strategy, 5.5 * sigma));
      ASSERT_TRUE(r.status.ok()) << ratio << " seed " << seed << ": " << r.status.to_string();
      EXPECT_LT(rotation_error_deg(r.estimate, data.T_target_source.linear()), 1.0)
          << ratio << " seed " << seed;
      EXPECT_LT((r.estimate.translation - data.T_target_source.translation()).norm(), 0.01)
          << ratio << " seed " << seed;
      EXPECT_TRUE(r.clique_proven_optimal);
      std::size_t true_kept = 0;
      for (const std::size_t i : r.inliers) true_kept += data.is_inlier[i];
      EXPECT_GE(true_kept, data.num_inliers() * 95 / 100) << ratio << " seed " << seed;
      EXPECT_LE(r.inliers.size() - true_kept, 1 + r.inliers.size() / 20)
          << ratio << " seed " << seed;
    }
  }
}

TEST(Registration, PcmRecoversRigidMotionUpTo95PercentOutliers) {
  expect_recovers_rigid_motion("pcm:euclidean:exact", {0.0, 0.5, 0.9, 0.95}, 0.01);
  expect_recovers_rigid_motion("pcm:euclidean:exact+gnc:tls", {0.0, 0.5, 0.9, 0.95}, 0.01);
}

TEST(Registration, PcmRecoversRigidMotionAt99PercentOutliers) {
  expect_recovers_rigid_motion("pcm:euclidean:exact", {0.99}, 0.002);
  expect_recovers_rigid_motion("pcm:euclidean:exact+gnc:tls", {0.99}, 0.002);
  expect_recovers_rigid_motion("pcm:mahalanobis:exact+gnc:tls", {0.99}, 0.002);
}

// TEASER++'s benchmark problems (the bunny with scale ~1.9 and 0-90% outliers): s, R, t
// recovered within the noise bound, and every exact inlier kept. Inlier counts from the data's
// README (residual < 1e-3 against the reference for the noise-free ones).
TEST(Registration, TeaserBenchmarksWithScale) {
  const std::size_t inliers[] = {10, 9, 7, 25, 10, 10};
  for (int k = 1; k <= 6; ++k) {
    const std::string folder =
        "../shared/data/bunny_registration/test/benchmark/data/benchmark_" + std::to_string(k);
    Result<TeaserBenchmark> bench = read_teaser_benchmark(folder);
    ASSERT_TRUE(bench.ok()) << bench.status().to_string();
    for (const char* strategy : {"pcm:euclidean:exact", "pcm:euclidean:exact+gnc:tls"}) {
      RegistrationParams p = params_for(strategy, bench->noise_bound);
      p.estimate_scale = true;
      const RegistrationResult r = register_correspondences(bench->set, p);
      ASSERT_TRUE(r.status.ok()) << folder << " " << strategy << ": " << r.status.to_string();
      const geometry::Similarity& gt = bench->ground_truth;
      EXPECT_NEAR(r.estimate.scale, gt.scale, 0.01 * gt.scale) << folder;
      EXPECT_LT(rotation_error_deg(r.estimate, gt.rotation), k == 6 ? 2.0 : 0.01) << folder;
      EXPECT_LT((r.estimate.translation - gt.translation).norm(), bench->noise_bound) << folder;
      // The exact inliers of the reference are all kept, nothing else.
      std::size_t exact = 0;
      for (std::size_t i = 0; i < bench->set.size(); ++i) {
        exact += (bench->set.target[i] - gt.apply(bench->set.source[i])).norm() < 0.1;
      }
      EXPECT_EQ(exact, inliers[k - 1]) << folder;
      EXPECT_EQ(r.inliers.size(), inliers[k - 1]) << folder << " " << strategy;
    }
  }
}

}  // namespace
}  // namespace concord::registration
