// Decoding the ROS 1 messages `concord import` reads from a bag (rosbag.h), from their
// serialised bytes: little-endian, a string or array as a uint32 count then its items, nested
// messages inline. Each decoder checks that the message's bytes are used up exactly, so a message
// of another definition than the one expected is an error, not garbage.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>

#include "concord/core/result.h"
#include "concord/geometry/point_cloud.h"
#include "concord/io/rosbag.h"

namespace concord::io {

struct RosHeader {  // std_msgs/Header
  std::uint32_t seq = 0;
  std::uint32_t sec = 0;
  std::uint32_t nsec = 0;
  std::string frame_id;
  double stamp_s() const { return static_cast<double>(sec) + 1e-9 * static_cast<double>(nsec); }
  bool stamp_is_zero() const { return sec == 0 && nsec == 0; }
};

// sensor_msgs/PointCloud2. Fields x, y, z are required (any numeric datatype, count 1); Doppler
// is read from a field named doppler, velocity or v_r, intensity from intensity or rcs (the names
// every scan reader uses, scan_io.h), other fields are ignored. Points with a non-finite value in
// any of these fields are dropped and counted (organised clouds mark holes with NaN).
struct RosPointCloud {
  RosHeader header;
  PointCloud cloud;
  std::size_t dropped_non_finite = 0;
};
Result<RosPointCloud> decode_point_cloud2(const std::vector<std::uint8_t>& data,
                                          const std::string& where);

// Types whose message starts with a std_msgs/Header: std_msgs/Header itself, or any type whose
// definition's first field is `Header header` (a trigger topic, sensor_msgs/Imu, ...).
bool starts_with_header(const BagConnection& connection);
// That header (the rest of the message is not read).
Result<RosHeader> decode_leading_header(const std::vector<std::uint8_t>& data,
                                        const std::string& where);

// A stamped pose: geometry_msgs/PoseStamped, geometry_msgs/PoseWithCovarianceStamped,
// geometry_msgs/TransformStamped or nav_msgs/Odometry (its pose; the twist is not used). The
// quaternion must have unit norm within 1% (then it is normalised), as in TUM files.
struct RosStampedPose {
  RosHeader header;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};
bool is_stamped_pose_type(const std::string& type);
Result<RosStampedPose> decode_stamped_pose(const std::string& type,
                                           const std::vector<std::uint8_t>& data,
                                           const std::string& where);

}  // namespace concord::io
