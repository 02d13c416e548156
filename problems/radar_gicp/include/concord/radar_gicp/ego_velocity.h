// Ego-velocity from Doppler (DESIGN.md §3, beyond the reference method): a static detection at
// direction u (unit, sensor frame) shows the radial velocity  d = -u . v  for sensor velocity v,
// so one scan's static detections are a linear system in v (3 unknowns). Moving objects and
// clutter break it, so the fit is robust: seeded RANSAC on 3-detection minimal sets, then least
// squares on the consensus set, whose residual variance gives the covariance of v.
//
// The velocity explains which detections are static (|d + u . v| small) — the moving-detection
// filter — and, times the frame interval, it predicts the translation between scans (the Doppler
// motion constraint of odometry).
//
// Largest consensus is not always the ground: a haul truck passing close fills the field of view
// with more detections than the static scene (the simulated pit: ~300 truck detections against
// ~200 static ones), and its Doppler is consistent. Measured: plain RANSAC then reports the
// velocity relative to the truck (17 m/s for a vehicle at 8 m/s), and the Doppler prior drags
// the odometry 0.9 m in that scan. With a prediction (the previous scan's velocity, rotated into
// this scan's frame), hypotheses whose speed would need an acceleration above
// max_acceleration_mps2, or whose direction differs from it by more than 30 degrees, are
// discarded, and the prediction itself is tried first.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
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
  // The same with a prediction: the gate already excludes other objects' velocities, so a
  // minority of static detections suffices (measured: a truck crossing the pit floor leaves
  // ~100 static detections among ~500, under 20%, and the estimate must not fail there).
  double min_inlier_fraction_predicted = 0.05;
  double min_range_m = 0.5;  // directions of closer points are too noisy
  // Gate around a prediction: ||v| - |v_predicted|| <= max_acceleration_mps2 * dt +
  // inlier_threshold_mps. 10 m/s^2 (about 1 g) is above what wheeled vehicles reach braking or
  // accelerating; a scan-to-scan change beyond it is another object, not the ego-motion.
  double max_acceleration_mps2 = 10.0;
  std::uint64_t seed = 7;  // fixed so the estimate is deterministic
  Status validate() const;
};

struct EgoVelocity {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // sensor frame, m/s
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::vector<bool> is_static;  // one per detection of the cloud
  std::size_t inliers = 0;
};

// What the motion model expects: a velocity in this scan's sensor frame, `dt` seconds old.
struct VelocityPrediction {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double dt = 0.0;
};

// Fails with kInvalidInput when the cloud has no Doppler, kTooFewCorrespondences when fewer than
// 3 usable detections or too few agree (with a prediction: too few agree on a velocity inside
// its gate), kDegenerate when the directions do not span 3D.
Result<EgoVelocity> estimate_ego_velocity(
    const PointCloud& cloud, const EgoVelocityParams& params,
    const std::optional<VelocityPrediction>& prediction = std::nullopt);

// The distance travelled by the Doppler alone, with no scan matching: each scan's ego-speed
// (gated by the previous scan's estimate, which is not rotated into the new frame: the 30-degree
// direction gate covers a frame's turn) integrated over the scan intervals by the trapezoid
// rule; an interval with one estimate uses it, one with none is skipped and counted. On a
// recording without ground truth it is the reference for odometry's path length (a strategy
// that jitters travels much further).
struct DopplerDistance {
  double distance_m = 0.0;
  std::size_t scans_estimated = 0;          // scans with an ego-velocity
  std::size_t intervals_skipped = 0;        // intervals with an estimate at neither end
  std::vector<Eigen::Vector3d> velocities;  // each estimate, sensor frame, in scan order
};
// Fails with kInvalidArgument when times and scans differ in number, kInvalidInput when a scan
// has no Doppler (naming it).
Result<DopplerDistance> doppler_distance(const std::vector<PointCloud>& scans,
                                         const std::vector<double>& times,
                                         const EgoVelocityParams& params);

}  // namespace concord::radar_gicp
