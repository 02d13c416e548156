#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "concord/core/euclidean_invariant.h"
#include "concord/core/mahalanobis_invariant.h"
#include "support/test_support.h"

namespace concord {
namespace {

CorrespondenceSet random_set(std::size_t n, std::uint64_t seed, bool with_covariances) {
  Rng rng(seed);
  CorrespondenceSet set;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5));
    const Eigen::Vector3d q(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5));
    if (with_covariances) {
      set.add(p, q, test::random_covariance(rng, 0.01, 0.3), test::random_covariance(rng, 0.01, 0.3));
    } else {
      set.add(p, q);
    }
  }
  return set;
}

TEST(EuclideanInvariant, ScoreIsDistanceDifference) {
  const CorrespondenceSet set = random_set(20, 1, false);
  Result<EuclideanInvariant> inv = EuclideanInvariant::create(set, {0.5});
  ASSERT_TRUE(inv.ok());
  EXPECT_EQ(inv->size(), 20u);
  EXPECT_EQ(inv->name(), "euclidean");
  for (std::size_t i = 0; i < 20; ++i) {
    for (std::size_t j = 0; j < 20; ++j) {
      const double dp = (set.source[i] - set.source[j]).norm();
      const double dq = (set.target[i] - set.target[j]).norm();
      // Single precision on centroid-relative coordinates (the documented contract): error a
      // few float ulps of the distances and coordinates involved (here |x| <= 10 m).
      EXPECT_NEAR(inv->score(i, j), std::abs(dp - dq), 1e-6 * (dp + dq + 10.0));
      EXPECT_EQ(inv->score(i, j), inv->score(j, i));
    }
  }
}

TEST(EuclideanInvariant, RigidMotionIsConsistent) {
  Rng rng(5);
  const Eigen::Isometry3d T =
      Eigen::Translation3d(1, -2, 3) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  CorrespondenceSet set;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d p(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10));
    set.add(p, T * p);
  }
  // 10 um: well above single-precision rounding over a 20 m cloud, far below any real epsilon.
  Result<EuclideanInvariant> inv = EuclideanInvariant::create(set, {1e-5});
  ASSERT_TRUE(inv.ok());
  for (std::size_t i = 0; i < 50; ++i) {
    for (std::size_t j = 0; j < 50; ++j) EXPECT_TRUE(inv->consistent(i, j)) << i << "," << j;
  }
}

TEST(EuclideanInvariant, TestRowAgreesWithConsistent) {
  const CorrespondenceSet set = random_set(300, 2, false);
  Result<EuclideanInvariant> inv = EuclideanInvariant::create(set, {1.0});
  ASSERT_TRUE(inv.ok());
  std::vector<std::uint8_t> row(300);
  for (std::size_t i = 0; i < 300; i += 7) {
    inv->test_row(i, 0, 300, row.data());
    for (std::size_t j = 0; j < 300; ++j) ASSERT_EQ(row[j] == 1, inv->consistent(i, j));
  }
}

TEST(EuclideanInvariant, RelativeToleranceWidensLongPairs) {
  // consistent iff |d_p - d_q| <= epsilon + kappa d_p, against double-precision distances
  // (pairs within float rounding of the boundary are skipped).
  const CorrespondenceSet set = random_set(200, 4, false);
  const double epsilon = 0.3, kappa = 0.15;
  Result<EuclideanInvariant> inv = EuclideanInvariant::create(set, {epsilon, kappa});
  ASSERT_TRUE(inv.ok());
  std::vector<std::uint8_t> row(200);
  std::size_t widened = 0;
  for (std::size_t i = 0; i < 200; ++i) {
    inv->test_row(i, 0, 200, row.data());
    for (std::size_t j = 0; j < 200; ++j) {
      const double dp = (set.source[i] - set.source[j]).norm();
      const double dq = (set.target[i] - set.target[j]).norm();
      const double margin = std::abs(dp - dq) - epsilon - kappa * dp;
      ASSERT_EQ(row[j] == 1, inv->consistent(i, j));
      EXPECT_EQ(inv->score(i, j), inv->score(j, i));
      if (std::abs(margin) < 1e-4) continue;
      EXPECT_EQ(inv->consistent(i, j), margin < 0) << i << "," << j;
      widened += margin < 0 && std::abs(dp - dq) > epsilon;
    }
  }
  EXPECT_GT(widened, 0u);  // the tolerance mattered for some pairs
  EXPECT_EQ(EuclideanInvariant::create(set, {0.1, -0.5}).status().code(),
            StatusCode::kInvalidArgument);
}

TEST(EuclideanInvariant, RejectsBadInput) {
  CorrespondenceSet set = random_set(5, 3, false);
  EXPECT_EQ(EuclideanInvariant::create(set, {-1.0}).status().code(), StatusCode::kInvalidArgument);
  set.source[4].x() = std::numeric_limits<double>::quiet_NaN();
  const Result<EuclideanInvariant> inv = EuclideanInvariant::create(set, {0.1});
  EXPECT_EQ(inv.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(inv.status().message().find("correspondence 4"), std::string::npos);
}

TEST(MahalanobisInvariant, HandComputedExample) {
  // p_i = 0, p_j = (2, 0, 0): u_p = x, sigma_p^2 = Sxx_i + Sxx_j = 0.01 + 0.03.
  // q_i = 0, q_j = (0, 2.3, 0): u_q = y, sigma_q^2 = Syy_i + Syy_j = 0.02 + 0.04.
  CorrespondenceSet set;
  set.add({0, 0, 0}, {0, 0, 0}, Eigen::Vector3d(0.01, 5, 5).asDiagonal(),
          Eigen::Vector3d(5, 0.02, 5).asDiagonal());
  set.add({2, 0, 0}, {0, 2.3, 0}, Eigen::Vector3d(0.03, 5, 5).asDiagonal(),
          Eigen::Vector3d(5, 0.04, 5).asDiagonal());
  Result<MahalanobisInvariant> inv = MahalanobisInvariant::create(set, {6.63});
  ASSERT_TRUE(inv.ok());
  const double expected = 0.3 * 0.3 / (0.04 + 0.06);
  EXPECT_NEAR(inv->score(0, 1), expected, 1e-5 * expected);  // single precision
  EXPECT_NEAR(inv->score(1, 0), expected, 1e-5 * expected);
  EXPECT_TRUE(inv->consistent(0, 1));  // 0.9 <= 6.63
  Result<MahalanobisInvariant> strict = MahalanobisInvariant::create(set, {0.5});
  EXPECT_FALSE(strict->consistent(0, 1));
}

TEST(MahalanobisInvariant, ZeroLengthSidesAreHandled) {
  CorrespondenceSet set;
  const Eigen::Matrix3d c = Eigen::Matrix3d::Identity() * 0.01;
  set.add({1, 1, 1}, {0, 0, 0}, c, c);
  set.add({1, 1, 1}, {0, 0, 0}, c, c);  // both sides zero length
  set.add({1, 1, 1}, {0.1, 0, 0}, c, c);  // source side zero, target 0.1 m
  Result<MahalanobisInvariant> inv = MahalanobisInvariant::create(set, {6.63});
  ASSERT_TRUE(inv.ok());
  EXPECT_EQ(inv->score(0, 1), 0.0);
  // Direction borrowed from the target: sigma^2 = 0.02 + 0.02, z^2 = 0.01 / 0.04.
  EXPECT_NEAR(inv->score(0, 2), 0.25, 1e-6);
  EXPECT_TRUE(std::isfinite(inv->score(1, 2)));
}

TEST(MahalanobisInvariant, NeedsCovariances) {
  const CorrespondenceSet set = random_set(4, 4, false);
  const Result<MahalanobisInvariant> inv = MahalanobisInvariant::create(set, {6.63});
  EXPECT_EQ(inv.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(inv.status().message().find("covariances"), std::string::npos);
}

TEST(MahalanobisInvariant, TestRowAgreesWithConsistent) {
  CorrespondenceSet set = random_set(200, 6, true);
  // Zero-length sides take the scalar path inside test_row: duplicate some points.
  for (std::size_t k = 0; k < 20; ++k) set.source[k + 20] = set.source[k];
  for (std::size_t k = 0; k < 10; ++k) set.target[k + 50] = set.target[k + 45];
  Result<MahalanobisInvariant> inv = MahalanobisInvariant::create(set, {6.63});
  ASSERT_TRUE(inv.ok());
  std::vector<std::uint8_t> row(200);
  for (std::size_t i = 0; i < 200; i += 3) {
    inv->test_row(i, 0, 200, row.data());
    for (std::size_t j = 0; j < 200; ++j) ASSERT_EQ(row[j] == 1, inv->consistent(i, j));
  }
}

// Calibration against chi^2(1): correct pairs with noise drawn from the stated covariances
// pass z^2 <= 6.63 with probability 0.99 and z^2 <= 3.84 with probability 0.95 (first-order
// model; distances here are >> noise, so the linearisation error is negligible).
TEST(MahalanobisInvariant, ChiSquareCalibrationMonteCarlo) {
  Rng rng(11);
  const Eigen::Isometry3d T =
      Eigen::Translation3d(4, 1, -2) * Eigen::AngleAxisd(1.1, Eigen::Vector3d(0, 1, 1).normalized());
  const int trials = 20000;
  int used = 0, within_99 = 0, within_95 = 0;
  for (int trial = 0; trial < trials; ++trial) {
    CorrespondenceSet set;
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector3d p(rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-20, 20));
      const Eigen::Matrix3d cp = test::random_covariance(rng, 0.01, 0.1);
      const Eigen::Matrix3d cq = test::random_covariance(rng, 0.01, 0.1);
      const Eigen::Matrix3d lp = cp.llt().matrixL();
      const Eigen::Matrix3d lq = cq.llt().matrixL();
      const Eigen::Vector3d np(rng.normal(), rng.normal(), rng.normal());
      const Eigen::Vector3d nq(rng.normal(), rng.normal(), rng.normal());
      set.add(p + lp * np, T * p + lq * nq, cp, cq);
    }
    if ((set.source[0] - set.source[1]).norm() < 2.0) continue;  // keep d >> sigma
    const double z2 = MahalanobisInvariant::create(set, {6.63})->score(0, 1);
    ++used;
    within_99 += z2 <= 6.63;
    within_95 += z2 <= 3.84;
  }
  ASSERT_GT(used, trials * 9 / 10);
  EXPECT_NEAR(within_99 / double(used), 0.99, 0.005);
  EXPECT_NEAR(within_95 / double(used), 0.95, 0.01);
}

}  // namespace
}  // namespace concord
