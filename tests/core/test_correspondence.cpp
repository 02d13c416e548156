#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "concord/core/correspondence.h"
#include "concord/core/random.h"

namespace concord {
namespace {

CorrespondenceSet three_points() {
  CorrespondenceSet set;
  for (int i = 0; i < 3; ++i) {
    set.add(Eigen::Vector3d(i, 0, 0), Eigen::Vector3d(0, i, 0), Eigen::Matrix3d::Identity(),
            Eigen::Matrix3d::Identity() * 2.0);
  }
  return set;
}

TEST(CorrespondenceSet, ValidSetValidates) {
  const CorrespondenceSet set = three_points();
  EXPECT_EQ(set.size(), 3u);
  EXPECT_TRUE(set.has_covariances());
  EXPECT_TRUE(set.validate().ok());
}

TEST(CorrespondenceSet, SizeMismatchIsNamed) {
  CorrespondenceSet set = three_points();
  set.target.pop_back();
  const Status s = set.validate();
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("3 source points but 2 target points"), std::string::npos);
}

TEST(CorrespondenceSet, NonFiniteCoordinateNamesIndex) {
  CorrespondenceSet set = three_points();
  set.source[1].y() = std::numeric_limits<double>::quiet_NaN();
  const Status s = set.validate();
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("correspondence 1"), std::string::npos);
  set = three_points();
  set.target[2].z() = std::numeric_limits<double>::infinity();
  EXPECT_NE(set.validate().message().find("correspondence 2"), std::string::npos);
}

TEST(CorrespondenceSet, RejectsIndefiniteOrAsymmetricCovariance) {
  CorrespondenceSet set = three_points();
  set.source_covariance[0](0, 0) = -1.0;
  EXPECT_NE(set.validate().message().find("positive semi-definite"), std::string::npos);
  set = three_points();
  set.target_covariance[2](0, 1) = 0.5;  // (1, 0) stays 0
  EXPECT_FALSE(set.validate().ok());
}

// Covariances with known eigenvalues: rank-deficient ones (a flat disc, a needle) are
// accepted, one eigenvalue below zero by 1e-6 of the scale is rejected, at any orientation.
TEST(CorrespondenceSet, PsdCheckFollowsTheEigenvalues) {
  Rng rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Matrix3d v =
        Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal())
            .normalized()
            .toRotationMatrix();
    const double scale = std::pow(10.0, rng.uniform(-6, 3));
    Eigen::Vector3d values(scale, scale * rng.uniform(0, 1), 0.0);
    if (trial % 3 == 1) values(1) = 0.0;
    const bool negative = trial % 2 == 1;
    if (negative) values(2) = -1e-6 * scale;
    CorrespondenceSet set = three_points();
    set.target_covariance[1] = v * values.asDiagonal() * v.transpose();
    set.target_covariance[1] =
        0.5 * (set.target_covariance[1] + set.target_covariance[1].transpose()).eval();
    EXPECT_EQ(set.validate().ok(), !negative)
        << "trial " << trial << " eigenvalues " << values.transpose();
  }
}

TEST(CorrespondenceSet, RejectsBadWeights) {
  CorrespondenceSet set = three_points();
  set.weight = {1.0, 1.0};
  EXPECT_FALSE(set.validate().ok());
  set.weight = {1.0, -0.1, 1.0};
  EXPECT_NE(set.validate().message().find("weight"), std::string::npos);
}

TEST(CorrespondenceSet, SubsetKeepsOrderAndCovariances) {
  CorrespondenceSet set = three_points();
  set.weight = {0.1, 0.2, 0.3};
  const CorrespondenceSet sub = set.subset({2, 0});
  ASSERT_EQ(sub.size(), 2u);
  EXPECT_EQ(sub.source[0], set.source[2]);
  EXPECT_EQ(sub.target[1], set.target[0]);
  EXPECT_EQ(sub.target_covariance[0], set.target_covariance[2]);
  EXPECT_DOUBLE_EQ(sub.weight[0], 0.3);
}

}  // namespace
}  // namespace concord
