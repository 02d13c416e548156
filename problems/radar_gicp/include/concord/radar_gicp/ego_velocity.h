// Ego-velocity from Doppler (DESIGN.md §3, beyond the reference method): a static detection at
// direction u (unit, sensor frame) shows the radial velocity  d = -u . v  for sensor velocity v,
// so one scan's static detections are a linear system in v (3 unknowns). Moving objects and
// clutter break it, so the fit is robust: seeded RANSAC on 3-detection minimal sets, then least
// squares on the consensus set, whose residual variance gives the covariance of v.
//
// The velocity explains which detections are static (|d + u . v| small) — the moving-detection
// filter — and, times the frame interval, it predicts the translation between scans (the Doppler
// motion constraint of odometry).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "concord/core/result.h"
#include "concord/geometry/point_cloud.h"

namespace concord::radar_gicp {

struct EgoVelocityParams {
  double inlier_threshold_mps = 0.3;  // |d + u . v| of a static detection: several sigma_doppler
                                      // (0.05-0.1 m/s for 4D radars) plus the angular noise's
                                      // share at 10 m/s
  int ransac_iterations = 60;         // 3-point sets: 60 draws find a clean set with p > 0.999
                                      // at 60% outliers
  double min_inlier_fraction = 0.2;   // fewer static-looking detections: no estimate
  double min_range_m = 0.5;           // directions of closer points are too noisy
  std::uint64_t seed = 7;             // fixed so the estimate is deterministic
  Status validate() const;
};

struct EgoVelocity {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // sensor frame, m/s
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::vector<bool> is_static;  // one per detection of the cloud
  std::size_t inliers = 0;
};

// Fails with kInvalidInput when the cloud has no Doppler, kTooFewCorrespondences when fewer than
// 3 usable detections or too few agree, kDegenerate when the directions do not span 3D.
Result<EgoVelocity> estimate_ego_velocity(const PointCloud& cloud, const EgoVelocityParams& params);

}  // namespace concord::radar_gicp
