// Does a recording's Doppler have concord's sign? concord reads Doppler as the radial velocity,
// negative when a target approaches (point_cloud.h); drivers that report it the other way round
// (positive approaching) give ego-velocities of the right speed and the opposite direction, and
// the data stay self-consistent: nothing in one scan tells them apart. With the Doppler prior
// such a recording drives the odometry backwards at the vehicle's speed, and nothing fails
// (measured on a simulated drive with the sign flipped, README's flags: RPE at 1 m 3.19 m instead
// of 0.020 m, a median of 148 matches per scan against 164, no failed scan). So the sign is
// checked where it shows: a sensor that looks along the direction of travel, as odometry radars
// do, moves towards its boresight (+x) nearly all the time, and one with the opposite sign appears
// to back away from it.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace concord::radar_gicp {

struct DopplerSignCheck {
  // Ego-velocities of at least kMinSpeedMps ...
  std::size_t moving = 0;
  // ... of those, the ones within 60 degrees of the boresight, towards it (+x) or away (-x). A
  // sensor looking sideways has few of either and is not judged.
  std::size_t forward = 0, backward = 0;

  // Below this the direction of a Doppler ego-velocity is noise (its spread is ~0.1 m/s).
  static constexpr double kMinSpeedMps = 0.5;
  // Judged on at least this many scans along the boresight (a second of driving at 10 Hz) ...
  static constexpr std::size_t kMinJudged = 10;
  // ... reversed when more than this share of them backs away: vehicles reverse, but not for
  // most of a drive.
  static constexpr double kMaxBackwardShare = 0.75;

  // True when the recording's Doppler most likely has the opposite sign to concord's.
  bool looks_reversed() const;
};

// `velocities`: ego-velocities in the sensor frame (x the boresight), e.g.
// DopplerDistance::velocities.
DopplerSignCheck check_doppler_sign(const std::vector<Eigen::Vector3d>& velocities);

}  // namespace concord::radar_gicp
