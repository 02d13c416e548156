#include "concord/sim/drive_path.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace concord::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kSpacing = 0.25;  // m between path samples

}  // namespace

DrivePath DrivePath::build(const OpenPitMine& mine, const TrajectoryParams& params) {
  DrivePath path;
  auto add = [&](double x, double y) {
    path.points_.emplace_back(x, y, mine.height(x, y));
  };
  auto add_polar = [&](double profile_radius, double theta) {
    const double rho = profile_radius - mine.waviness(theta);
    add(rho * std::cos(theta), rho * std::sin(theta));
  };
  double theta = params.start_angle_deg * kDeg;
  for (int level = mine.first_level(); level < mine.levels(); ++level) {
    // Berm arc up to the ramp, then the ramp, both counter-clockwise.
    const double ramp_start = mine.ramp_start_angle(level);
    const double r_berm = mine.berm_middle_radius(level);
    for (; theta < ramp_start; theta += kSpacing / r_berm) add_polar(r_berm, theta);
    const double r_next = mine.berm_middle_radius(level + 1);
    const double span = mine.ramp_span();
    for (double a = 0.0; a < span; a += kSpacing / std::min(r_berm, r_next)) {
      const double s = a / span;
      add_polar(r_berm + s * (r_next - r_berm), ramp_start + a);
    }
    theta = ramp_start + span;
  }
  // Onto the floor: a left turn of radius 20 m towards the pit centre, then straight.
  const Eigen::Vector3d end = path.points_.back();
  Eigen::Vector2d heading(-std::sin(theta), std::cos(theta));
  Eigen::Vector2d position = end.head<2>();
  const double turn_radius = 20.0;
  const double turn_step = kSpacing / turn_radius;
  for (double turned = 0.0; turned < kPi / 2; turned += turn_step) {
    position += kSpacing * heading;
    heading = Eigen::Rotation2Dd(turn_step) * heading;
    add(position.x(), position.y());
  }
  const double room = 2.0 * mine.floor_radius() - 30.0;
  const double straight = std::min(params.floor_straight_m, std::max(0.0, room));
  for (double s = 0.0; s < straight; s += kSpacing) {
    position += kSpacing * heading;
    add(position.x(), position.y());
  }
  path.arc_length_.resize(path.points_.size(), 0.0);
  for (std::size_t i = 1; i < path.points_.size(); ++i) {
    path.arc_length_[i] = path.arc_length_[i - 1] + (path.points_[i] - path.points_[i - 1]).norm();
  }
  return path;
}

Eigen::Vector3d DrivePath::point_at(double s) const {
  if (points_.empty()) return Eigen::Vector3d::Zero();
  s = std::clamp(s, 0.0, length());
  const auto it = std::upper_bound(arc_length_.begin(), arc_length_.end(), s);
  if (it == arc_length_.end()) return points_.back();
  const std::size_t i = static_cast<std::size_t>(it - arc_length_.begin());
  if (i == 0) return points_.front();
  const double span = arc_length_[i] - arc_length_[i - 1];
  const double u = span > 0.0 ? (s - arc_length_[i - 1]) / span : 0.0;
  return (1.0 - u) * points_[i - 1] + u * points_[i];
}

Eigen::Isometry3d DrivePath::sensor_pose_at(double s, double sensor_height) const {
  // The vehicle's attitude follows the road averaged over its wheelbase (+-2.5 m), which
  // filters the surface roughness as a suspension would.
  const Eigen::Vector3d forward = (point_at(s + 2.5) - point_at(s - 2.5)).normalized();
  const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(forward).normalized();
  const Eigen::Vector3d up = forward.cross(left);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = forward;
  pose.linear().col(1) = left;
  pose.linear().col(2) = up;
  const Eigen::Vector3d ground =
      0.25 * (point_at(s - 1.5) + point_at(s + 1.5) + 2.0 * point_at(s));
  pose.translation() = ground + sensor_height * up;
  return pose;
}

Result<std::vector<SensorState>> drive(const DrivePath& path, const TrajectoryParams& params,
                                       int frames, double rate_hz) {
  const double dt = 1.0 / rate_hz;
  const double needed = params.speed_mps * dt * (frames - 1) + 5.0;
  if (needed > path.length()) {
    return invalid_argument("the drive needs " + std::to_string(static_cast<int>(needed)) +
                            " m but the mine's path is " +
                            std::to_string(static_cast<int>(path.length())) +
                            " m: lower frames or trajectory.speed_mps, or lengthen "
                            "trajectory.berm_arc_deg / floor_straight_m");
  }
  std::vector<SensorState> states;
  states.reserve(static_cast<std::size_t>(frames));
  const double start = 2.5;  // so the attitude window stays on the path
  for (int k = 0; k < frames; ++k) {
    const double s = start + params.speed_mps * dt * k;
    SensorState state;
    state.time = k * dt;
    state.T_world_sensor = path.sensor_pose_at(s, params.sensor_height_m);
    const double h = 0.05;
    state.velocity_world = params.speed_mps *
                           (path.sensor_pose_at(s + h, params.sensor_height_m).translation() -
                            path.sensor_pose_at(s - h, params.sensor_height_m).translation()) /
                           (2 * h);
    states.push_back(state);
  }
  return states;
}

}  // namespace concord::sim
