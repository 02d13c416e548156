// DrivePath: the ground-truth route of the simulated vehicle through the mine, and the sensor
// poses and velocities along it.
//
// From the berm two levels above the floor: an arc along the berm (a long, gently curved stretch
// beside a uniform wall: degenerate along-track for ICP), the ramp down (a slope), the next berm,
// the last ramp, then a left turn onto the floor and a straight, feature-poor drive across it.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "concord/core/result.h"
#include "concord/io/trajectory.h"
#include "concord/sim/open_pit_mine.h"

namespace concord::sim {

class DrivePath {
 public:
  static DrivePath build(const OpenPitMine& mine, const TrajectoryParams& params);

  double length() const { return arc_length_.empty() ? 0.0 : arc_length_.back(); }
  // Road point (on the ground) at arc length s, clamped to the path.
  Eigen::Vector3d point_at(double s) const;
  // Sensor pose at arc length s: x along the (smoothed) road direction, z up-ish, at
  // sensor_height above the road.
  Eigen::Isometry3d sensor_pose_at(double s, double sensor_height) const;
  const std::vector<Eigen::Vector3d>& points() const { return points_; }

 private:
  std::vector<Eigen::Vector3d> points_;
  std::vector<double> arc_length_;
};

struct SensorState {
  double time = 0.0;
  Eigen::Isometry3d T_world_sensor = Eigen::Isometry3d::Identity();
  Eigen::Vector3d velocity_world = Eigen::Vector3d::Zero();
};

// Poses at `frames` times 1/rate apart, driving at params.speed_mps. Fails when the path is
// shorter than the drive.
Result<std::vector<SensorState>> drive(const DrivePath& path, const TrajectoryParams& params,
                                       int frames, double rate_hz);

}  // namespace concord::sim
