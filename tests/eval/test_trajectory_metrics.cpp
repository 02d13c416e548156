#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "concord/eval/trajectory_metrics.h"
#include "concord/geometry/se3.h"

namespace concord::eval {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

io::Trajectory straight_line(std::size_t n, double step) {
  io::Trajectory t;
  for (std::size_t k = 0; k < n; ++k) {
    io::StampedPose p;
    p.time = 0.1 * static_cast<double>(k);
    p.T_world_sensor.translation() = Eigen::Vector3d(step * static_cast<double>(k), 0, 0);
    t.push_back(p);
  }
  return t;
}

// 1% scale drift: every 10 m segment is estimated 10.1 m long -> 0.1 m error, 1.0 %.
TEST(Rpe, ScaleDriftGivesTheDevkitPercentage) {
  const io::Trajectory gt = straight_line(201, 1.0);
  const io::Trajectory est = straight_line(201, 1.01);
  const Result<std::vector<SegmentErrors>> rpe = relative_pose_error(gt, est, {10.0, 100.0, 500.0});
  ASSERT_TRUE(rpe.ok()) << rpe.status().message();
  const SegmentErrors& ten = (*rpe)[0];
  EXPECT_EQ(ten.segments, 191u);  // starts 0..190
  EXPECT_NEAR(ten.trans_rmse_m, 0.1, 1e-12);
  EXPECT_NEAR(ten.trans_mean_m, 0.1, 1e-12);
  EXPECT_NEAR(ten.trans_median_m, 0.1, 1e-12);
  EXPECT_NEAR(ten.trans_pct, 1.0, 1e-10);
  EXPECT_NEAR(ten.rot_rmse_deg, 0.0, 1e-12);
  EXPECT_EQ((*rpe)[1].segments, 101u);
  EXPECT_NEAR((*rpe)[1].trans_pct, 1.0, 1e-10);
  EXPECT_EQ((*rpe)[2].segments, 0u);  // longer than the drive
}

// A constant yaw error of delta per frame: a segment of k frames has rotation error k * delta.
TEST(Rpe, YawDriftGivesTheAnalyticRotationRate) {
  const double delta = 0.002;
  const io::Trajectory gt = straight_line(101, 1.0);
  io::Trajectory est;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (std::size_t k = 0; k < 101; ++k) {
    est.push_back({gt[k].time, pose});
    Eigen::Isometry3d increment = Eigen::Isometry3d::Identity();
    increment.linear() = Eigen::AngleAxisd(delta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    increment.translation() = Eigen::Vector3d(1, 0, 0);
    pose = pose * increment;
  }
  const Result<std::vector<SegmentErrors>> rpe = relative_pose_error(gt, est, {10.0});
  ASSERT_TRUE(rpe.ok());
  EXPECT_NEAR((*rpe)[0].rot_mean_deg, 10 * delta * kDeg, 1e-9);
  EXPECT_NEAR((*rpe)[0].rot_deg_per_m, delta * kDeg, 1e-10);
  EXPECT_NEAR((*rpe)[0].rot_rmse_deg, 10 * delta * kDeg, 1e-9);
}

TEST(Rpe, IdenticalTrajectoriesHaveZeroError) {
  io::Trajectory gt;
  for (int k = 0; k < 50; ++k) {
    geometry::Vector6d xi;
    xi << k, 0.3 * k, 0.1, 0.0, 0.0, 0.05 * k;
    gt.push_back({0.1 * k, geometry::se3_from_vector(xi)});
  }
  const Result<std::vector<SegmentErrors>> rpe = relative_pose_error(gt, gt, {1.0, 10.0});
  ASSERT_TRUE(rpe.ok());
  for (const SegmentErrors& e : *rpe) {
    EXPECT_GT(e.segments, 0u);
    EXPECT_NEAR(e.trans_rmse_m, 0.0, 1e-9);
    EXPECT_NEAR(e.rot_rmse_deg, 0.0, 1e-6);
  }
}

// Path length: the sum of the position steps, whatever the orientation (a 3-4-5 zig-zag).
TEST(PathLength, SumsThePositionSteps) {
  EXPECT_EQ(path_length_m({}), 0.0);
  EXPECT_EQ(path_length_m(straight_line(1, 1.0)), 0.0);
  EXPECT_DOUBLE_EQ(path_length_m(straight_line(11, 0.5)), 5.0);
  io::Trajectory zigzag;
  for (int i = 0; i < 5; ++i) {
    io::StampedPose p;
    p.time = i;
    p.T_world_sensor.translation() = Eigen::Vector3d(3.0 * i, i % 2 ? 4.0 : 0.0, 0.0);
    p.T_world_sensor.linear() = Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitZ()).matrix();
    zigzag.push_back(p);
  }
  EXPECT_DOUBLE_EQ(path_length_m(zigzag), 20.0);
  EXPECT_EQ(path_distances(zigzag), (std::vector<double>{0, 5, 10, 15, 20}));
}

// A constant-rate yaw and a straight drive: position and rotation are linear in time, so linear
// interpolation and slerp between 100 Hz poses reproduce them exactly at any time between.
TEST(InterpolatePoses, ReproducesAConstantTwistBetweenSamples) {
  auto pose_at = [](double t) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(0.4 * t, Eigen::Vector3d(0.2, -0.3, 1.0).normalized()).matrix();
    T.translation() = Eigen::Vector3d(2.0 * t, -0.5 * t, 0.1 * t);
    return T;
  };
  io::Trajectory gt;
  for (int k = 0; k <= 500; ++k) {
    io::StampedPose p;
    p.time = 1000.0 + 0.01 * k;
    p.T_world_sensor = pose_at(0.01 * k);
    gt.push_back(p);
  }
  std::vector<double> times;
  for (int i = 0; i < 40; ++i) times.push_back(1000.0 + 0.1234 * i + 0.003);
  const Result<io::Trajectory> at = interpolate_poses(gt, times, 0.05);
  ASSERT_TRUE(at.ok()) << at.status().message();
  ASSERT_EQ(at->size(), times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    EXPECT_EQ((*at)[i].time, times[i]);
    const Eigen::Isometry3d expected = pose_at(times[i] - 1000.0);
    EXPECT_LT(((*at)[i].T_world_sensor.translation() - expected.translation()).norm(), 1e-9);
    EXPECT_LT(
        Eigen::AngleAxisd((*at)[i].T_world_sensor.linear().transpose() * expected.linear()).angle(),
        1e-9);
  }
  // Exactly on a sample, and at both ends of the span.
  const Result<io::Trajectory> ends = interpolate_poses(gt, {1000.0, 1002.5, 1005.0}, 0.05);
  ASSERT_TRUE(ends.ok());
  EXPECT_TRUE((*ends)[1].T_world_sensor.isApprox(gt[250].T_world_sensor));
  EXPECT_TRUE((*ends)[2].T_world_sensor.isApprox(gt.back().T_world_sensor));

  // Outside the span, across a gap, ground truth out of order, times out of order.
  EXPECT_NE(interpolate_poses(gt, {999.9}, 0.05).status().message().find("spans"),
            std::string::npos);
  io::Trajectory gappy = gt;
  gappy.erase(gappy.begin() + 100, gappy.begin() + 120);  // 1001.00 .. 1001.19 missing
  const Result<io::Trajectory> gap = interpolate_poses(gappy, {1001.1}, 0.05);
  ASSERT_FALSE(gap.ok());
  EXPECT_NE(gap.status().message().find("more than"), std::string::npos) << gap.status().message();
  EXPECT_TRUE(interpolate_poses(gappy, {1001.1}, 0.5).ok());
  io::Trajectory shuffled = gt;
  std::swap(shuffled[3], shuffled[4]);
  EXPECT_FALSE(interpolate_poses(shuffled, {1000.5}, 0.05).ok());
  EXPECT_FALSE(interpolate_poses(gt, {1002.0, 1001.0}, 0.05).ok());
  EXPECT_FALSE(interpolate_poses({}, {1000.0}, 0.05).ok());
}

TEST(Rpe, BadInput) {
  const io::Trajectory a = straight_line(10, 1.0), b = straight_line(9, 1.0);
  EXPECT_NE(relative_pose_error(a, b, {1.0}).status().message().find("associate them first"),
            std::string::npos);
  EXPECT_FALSE(relative_pose_error(a, a, {-1.0}).ok());
  EXPECT_FALSE(relative_pose_error(straight_line(1, 1.0), straight_line(1, 1.0), {1.0}).ok());
}

// The estimate is the ground truth moved rigidly (and scaled): aligned ATE vanishes.
TEST(Ate, AlignmentRemovesRigidAndSimilarityOffsets) {
  io::Trajectory gt;
  for (int k = 0; k < 40; ++k) {
    io::StampedPose p;
    p.time = k;
    p.T_world_sensor.translation() =
        Eigen::Vector3d(10 * std::cos(0.1 * k), 5 * std::sin(0.13 * k), 0.2 * k);
    gt.push_back(p);
  }
  const Eigen::Isometry3d g = Eigen::Translation3d(3, -2, 1) *
                              Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized());
  io::Trajectory rigid = gt, scaled = gt;
  for (std::size_t k = 0; k < gt.size(); ++k) {
    rigid[k].T_world_sensor = g * gt[k].T_world_sensor;
    scaled[k].T_world_sensor.translation() = 2.0 * (g * gt[k].T_world_sensor.translation());
  }
  EXPECT_NEAR(absolute_trajectory_error(gt, rigid, Alignment::kSE3)->rmse_m, 0.0, 1e-9);
  EXPECT_GT(absolute_trajectory_error(gt, rigid, Alignment::kNone)->rmse_m, 1.0);
  const Result<AteResult> sim = absolute_trajectory_error(gt, scaled, Alignment::kSim3);
  ASSERT_TRUE(sim.ok());
  EXPECT_NEAR(sim->rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(sim->scale, 0.5, 1e-12);
  EXPECT_GT(absolute_trajectory_error(gt, scaled, Alignment::kSE3)->rmse_m, 1.0);
  // A pure offset without alignment: every error is |offset|.
  io::Trajectory shifted = gt;
  for (io::StampedPose& p : shifted) p.T_world_sensor.translation() += Eigen::Vector3d(3, 4, 0);
  EXPECT_NEAR(absolute_trajectory_error(gt, shifted, Alignment::kNone)->rmse_m, 5.0, 1e-12);
  EXPECT_EQ(parse_alignment("umeyama").status().code(), StatusCode::kInvalidArgument);
}

// An estimate that never moved (all registrations failed) is still scored: the best alignment
// of a single point is the translation onto the ground truth's centroid, so the ATE is the RMS
// distance of the ground truth from its centroid (a 0..9 m line: sqrt(8.25) m).
TEST(Ate, StationaryEstimateIsScoredNotRejected) {
  const io::Trajectory gt = straight_line(10, 1.0);
  io::Trajectory still = gt;
  for (io::StampedPose& p : still) p.T_world_sensor.translation() = Eigen::Vector3d(7, 7, 7);
  for (const Alignment a : {Alignment::kSE3, Alignment::kSim3}) {
    const Result<AteResult> ate = absolute_trajectory_error(gt, still, a);
    ASSERT_TRUE(ate.ok()) << ate.status().to_string();
    EXPECT_NEAR(ate->rmse_m, std::sqrt(8.25), 1e-12);
  }
}

TEST(Associate, NearestWithinTolerance) {
  const io::Trajectory gt = straight_line(50, 1.0);
  io::Trajectory est = straight_line(50, 1.0);
  for (io::StampedPose& p : est) p.time += 0.004;
  const auto pairs = associate(gt, est, 0.01);
  ASSERT_TRUE(pairs.ok());
  EXPECT_EQ(pairs->second.size(), 50u);
  EXPECT_EQ(pairs->first[7].time, gt[7].time);
  for (io::StampedPose& p : est) p.time += 0.05;  // now 0.054 s off: the nearest is too far
  EXPECT_NE(associate(gt, est, 0.01).status().message().find("same clock"), std::string::npos);
}

}  // namespace
}  // namespace concord::eval
