// A radar (or lidar) recording in a ROS 1 bag, as `concord import --bag` turns it into a sequence
// folder: one scan per sensor_msgs/PointCloud2 message of a topic, each with a time, and
// optionally a ground-truth trajectory from a topic of stamped poses.
//
// Scan times, one of:
// - the clouds' header stamps (the default; drivers that leave them 0 are an error that says what
//   else to use);
// - the bag's receive times (`record`: includes the transport's delay and jitter);
// - a trigger topic's header stamps, joined on header.seq (a hardware-triggered sensor whose
//   clouds carry the trigger's sequence number, as the TI mmWave recording of shared/data does).
// Scans are put in time order; two scans at the same time are an error naming both messages.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "concord/core/result.h"
#include "concord/geometry/point_cloud.h"
#include "concord/io/trajectory.h"

namespace concord::io {

enum class BagStamps { kHeader, kRecord };

struct BagRecordingOptions {
  std::string scan_topic = {};  // empty: the bag's only sensor_msgs/PointCloud2 topic
  BagStamps stamps = BagStamps::kHeader;
  std::string trigger_topic = {};      // set: scan times from it (overrides `stamps`)
  std::string groundtruth_topic = {};  // optional: PoseStamped, Odometry, ... (ros_messages.h)
};

struct BagRecording {
  std::string scan_topic;
  std::vector<PointCloud> scans;    // in time order
  std::vector<double> times;        // strictly increasing, seconds
  std::vector<std::uint32_t> seqs;  // each scan's header.seq
  std::size_t dropped_non_finite = 0;
  std::string time_source;  // e.g. "header stamps of /radar/points"
  Trajectory groundtruth;   // poses of the groundtruth topic at its header stamps, time order
};

Result<BagRecording> read_bag_recording(const std::string& path,
                                        const BagRecordingOptions& options);

// What a bag holds, per topic (as `rosbag info` would tell, plus what import needs to know: whose
// header stamps are 0, how many points its clouds have, which topics can time or ground-truth
// the scans).
struct BagTopicSummary {
  std::string topic;
  std::string type;
  std::size_t messages = 0;
  double first_record_s = 0.0, last_record_s = 0.0;  // receive times
  bool has_header = false;                           // starts with a std_msgs/Header
  std::size_t zero_stamps = 0;                       // messages whose header stamp is 0
  bool point_cloud = false;                          // sensor_msgs/PointCloud2: then
  std::size_t min_points = 0, max_points = 0;        // finite points per message
  bool doppler = false, intensity = false;           // fields read as Doppler / intensity
  bool stamped_pose = false;                         // usable as --groundtruth-topic
  // Cloud topics this one can time as a trigger topic: its header stamps are set, it carries the
  // header.seq of every cloud, and it has about one message per cloud (at most 10% more), which
  // tells a trigger from a fast sensor whose sequence numbers merely overlap.
  std::vector<std::string> trigger_for;
};
Result<std::vector<BagTopicSummary>> summarize_bag(const std::string& path);

}  // namespace concord::io
