#include "concord/io/bag_recording.h"

#include <algorithm>
#include <map>
#include <set>

#include "concord/io/ros_messages.h"
#include "concord/io/rosbag.h"
#include "concord/io/time_order.h"

namespace concord::io {
namespace {

constexpr char kPointCloud2[] = "sensor_msgs/PointCloud2";

std::string join(const std::set<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

// Topic -> its type; a topic recorded under two types is an error.
Result<std::map<std::string, const BagConnection*>> topics_of(const Bag& bag,
                                                              const std::string& path) {
  std::map<std::string, const BagConnection*> topics;
  for (const BagConnection& c : bag.connections) {
    const auto [it, added] = topics.emplace(c.topic, &c);
    if (!added && it->second->type != c.type) {
      return invalid_input(path + ": topic " + c.topic + " is recorded as both " +
                           it->second->type + " and " + c.type);
    }
  }
  return topics;
}

std::set<std::string> topics_where(const std::map<std::string, const BagConnection*>& topics,
                                   bool (*accept)(const BagConnection&)) {
  std::set<std::string> out;
  for (const auto& [name, c] : topics) {
    if (accept(*c)) out.insert(name);
  }
  return out;
}

bool is_point_cloud2(const BagConnection& c) { return c.type == kPointCloud2; }
bool is_stamped_pose(const BagConnection& c) { return is_stamped_pose_type(c.type); }

// Checks that `topic` is in the bag and accepted; `what` says what it should be.
Status check_topic(const std::map<std::string, const BagConnection*>& topics,
                   const std::string& topic, bool (*accept)(const BagConnection&),
                   const std::string& what, const std::string& option, const std::string& path) {
  const auto it = topics.find(topic);
  const std::string candidates = join(topics_where(topics, accept));
  if (it == topics.end()) {
    return invalid_argument(path + ": no topic " + topic + " (" + option + "; topics of " + what +
                            ": " + candidates + ")");
  }
  if (!accept(*it->second)) {
    return invalid_argument(path + ": topic " + topic + " is " + it->second->type + ", not " +
                            what + " (" + option + "; such topics: " + candidates + ")");
  }
  return ok_status();
}

std::string describe(const std::string& path, const std::string& topic, std::size_t index,
                     const BagMessage& m) {
  return path + ": " + topic + " message " + std::to_string(index) + " (record at byte " +
         std::to_string(m.file_offset) + ")";
}

double record_time(const BagMessage& m) {
  return static_cast<double>(m.record_sec) + 1e-9 * static_cast<double>(m.record_nsec);
}

}  // namespace

Result<BagRecording> read_bag_recording(const std::string& path,
                                        const BagRecordingOptions& options) {
  Result<Bag> listing = read_rosbag(path);
  if (!listing.ok()) return listing.status();
  Result<std::map<std::string, const BagConnection*>> topics = topics_of(*listing, path);
  if (!topics.ok()) return topics.status();

  BagRecording out;
  out.scan_topic = options.scan_topic;
  if (out.scan_topic.empty()) {
    const std::set<std::string> clouds = topics_where(*topics, is_point_cloud2);
    if (clouds.size() != 1) {
      std::set<std::string> all;
      for (const auto& [name, c] : *topics) all.insert(name + " (" + c->type + ")");
      return invalid_argument(path + ": " +
                              (clouds.empty() ? "no " + std::string(kPointCloud2) + " topic"
                                              : std::to_string(clouds.size()) + " " + kPointCloud2 +
                                                    " topics: choose one with --topic") +
                              " (topics: " + join(all) + ")");
    }
    out.scan_topic = *clouds.begin();
  }
  if (Status s =
          check_topic(*topics, out.scan_topic, is_point_cloud2, kPointCloud2, "--topic", path);
      !s.ok()) {
    return s;
  }
  if (!options.trigger_topic.empty()) {
    if (Status s = check_topic(*topics, options.trigger_topic, starts_with_header,
                               "a message with a header", "--trigger-topic", path);
        !s.ok()) {
      return s;
    }
  }
  if (!options.groundtruth_topic.empty()) {
    if (Status s = check_topic(*topics, options.groundtruth_topic, is_stamped_pose,
                               "stamped poses (PoseStamped, PoseWithCovarianceStamped, "
                               "TransformStamped, Odometry)",
                               "--groundtruth-topic", path);
        !s.ok()) {
      return s;
    }
  }

  const std::set<std::string> wanted{out.scan_topic, options.trigger_topic,
                                     options.groundtruth_topic};
  // Decode each wanted topic's messages as they are read, in file order.
  std::vector<RosPointCloud> clouds;
  std::vector<double> receive_times;
  std::vector<std::string> cloud_names;
  std::map<std::uint32_t, std::pair<RosHeader, std::string>> triggers;  // seq -> header, name
  std::vector<std::pair<RosStampedPose, std::string>> poses;
  std::map<std::string, std::size_t> counts;
  const auto decode = [&](const BagConnection& connection, const BagMessage& m) -> Status {
    const BagConnection* c = &connection;
    const std::string name = describe(path, c->topic, counts[c->topic]++, m);
    if (c->topic == out.scan_topic) {
      Result<RosPointCloud> cloud = decode_point_cloud2(m.data, name);
      if (!cloud.ok()) return cloud.status();
      out.dropped_non_finite += cloud->dropped_non_finite;
      clouds.push_back(std::move(*cloud));
      receive_times.push_back(record_time(m));
      cloud_names.push_back(name);
    }
    if (c->topic == options.trigger_topic) {
      Result<RosHeader> h = decode_leading_header(m.data, name);
      if (!h.ok()) return h.status();
      const auto [it, added] = triggers.emplace(h->seq, std::pair{*h, name});
      if (!added && (it->second.first.sec != h->sec || it->second.first.nsec != h->nsec)) {
        return invalid_input(name + ": header.seq " + std::to_string(h->seq) + " again, at " +
                             std::to_string(h->stamp_s()) + " s; " + it->second.second +
                             " had it at " + std::to_string(it->second.first.stamp_s()) + " s");
      }
    }
    if (c->topic == options.groundtruth_topic) {
      Result<RosStampedPose> pose = decode_stamped_pose(c->type, m.data, name);
      if (!pose.ok()) return pose.status();
      if (pose->header.stamp_is_zero()) {
        return invalid_input(name + ": header stamp 0 (a ground-truth pose needs its time)");
      }
      poses.emplace_back(std::move(*pose), name);
    }
    return ok_status();
  };
  if (Status s = visit_rosbag_messages(
          path, [&wanted](const BagConnection& c) { return wanted.count(c.topic) > 0; }, decode);
      !s.ok()) {
    return s;
  }
  if (clouds.empty()) return invalid_input(path + ": topic " + out.scan_topic + " has no message");

  // One time per scan.
  std::vector<double> times(clouds.size());
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    const RosHeader& h = clouds[i].header;
    if (!options.trigger_topic.empty()) {
      const auto it = triggers.find(h.seq);
      if (it == triggers.end()) {
        return invalid_input(cloud_names[i] + ": header.seq " + std::to_string(h.seq) +
                             " has no message on " + options.trigger_topic +
                             (triggers.empty()
                                  ? " (it has none)"
                                  : " (its seqs run " + std::to_string(triggers.begin()->first) +
                                        ".." + std::to_string(triggers.rbegin()->first) + ")"));
      }
      times[i] = it->second.first.stamp_s();
    } else if (options.stamps == BagStamps::kRecord) {
      times[i] = receive_times[i];
    } else {
      if (h.stamp_is_zero()) {
        return invalid_input(cloud_names[i] +
                             ": header stamp 0 (the driver does not stamp its clouds): give "
                             "--trigger-topic, or --stamps record for the bag's receive times");
      }
      times[i] = h.stamp_s();
    }
  }
  out.time_source = !options.trigger_topic.empty()
                        ? "header stamps of " + options.trigger_topic + " joined on header.seq"
                    : options.stamps == BagStamps::kRecord ? "receive times of " + out.scan_topic
                                                           : "header stamps of " + out.scan_topic;

  const TimeOrder scan_order = order_by_time(times);
  if (scan_order.tie) {
    const auto [i, j] = *scan_order.tie;
    return invalid_input(cloud_names[i] + " and " + cloud_names[j] + " have the same time, " +
                         std::to_string(times[i]) + " s (from the " + out.time_source + ")");
  }
  for (const std::size_t i : scan_order.order) {
    out.times.push_back(times[i]);
    out.seqs.push_back(clouds[i].header.seq);
    out.scans.push_back(std::move(clouds[i].cloud));
  }

  std::vector<double> pose_times;
  for (const auto& pose : poses) pose_times.push_back(pose.first.header.stamp_s());
  const TimeOrder pose_order = order_by_time(pose_times);
  if (pose_order.tie) {
    const auto [i, j] = *pose_order.tie;
    return invalid_input(poses[i].second + " and " + poses[j].second + " have the same stamp, " +
                         std::to_string(pose_times[i]) + " s");
  }
  for (const std::size_t i : pose_order.order) {
    out.groundtruth.push_back({pose_times[i], poses[i].first.pose});
  }
  if (!options.groundtruth_topic.empty() && out.groundtruth.empty()) {
    return invalid_input(path + ": topic " + options.groundtruth_topic + " has no message");
  }
  return out;
}

Result<std::vector<BagTopicSummary>> summarize_bag(const std::string& path) {
  std::vector<BagTopicSummary> out;
  std::map<std::string, std::size_t> index;             // topic -> row of `out`
  std::map<std::string, std::set<std::uint32_t>> seqs;  // topic -> the header.seq values seen
  const auto row_of = [&](const BagConnection& c) -> BagTopicSummary& {
    const auto [it, added] = index.emplace(c.topic, out.size());
    if (added) {
      BagTopicSummary t;
      t.topic = c.topic;
      t.type = c.type;
      t.has_header = starts_with_header(c);
      t.point_cloud = is_point_cloud2(c);
      t.stamped_pose = is_stamped_pose(c);
      out.push_back(t);
    }
    return out[it->second];
  };
  const auto visit = [&](const BagConnection& c, const BagMessage& m) -> Status {
    BagTopicSummary& t = row_of(c);
    const double received = record_time(m);
    if (t.messages == 0) t.first_record_s = received;
    t.last_record_s = received;
    const std::string name = describe(path, c.topic, t.messages++, m);
    if (t.point_cloud) {
      Result<RosPointCloud> cloud = decode_point_cloud2(m.data, name);
      if (!cloud.ok()) return cloud.status();
      const std::size_t n = cloud->cloud.size();
      t.min_points = t.messages == 1 ? n : std::min(t.min_points, n);
      t.max_points = std::max(t.max_points, n);
      t.doppler = cloud->cloud.has_doppler();
      t.intensity = cloud->cloud.has_intensity();
      if (cloud->header.stamp_is_zero()) ++t.zero_stamps;
      seqs[c.topic].insert(cloud->header.seq);
    } else if (t.has_header) {
      Result<RosHeader> h = decode_leading_header(m.data, name);
      if (!h.ok()) return h.status();
      if (h->stamp_is_zero()) ++t.zero_stamps;
      seqs[c.topic].insert(h->seq);
    }
    return ok_status();
  };
  Result<Bag> listing = read_rosbag(path);
  if (!listing.ok()) return listing.status();
  for (const BagConnection& c : listing->connections) row_of(c);  // topics without messages too
  if (Status s = visit_rosbag_messages(
          path, [](const BagConnection&) { return true; }, visit);
      !s.ok()) {
    return s;
  }
  for (BagTopicSummary& t : out) {
    if (!t.has_header || t.point_cloud || t.zero_stamps > 0 || t.messages == 0) continue;
    for (const BagTopicSummary& cloud : out) {
      if (!cloud.point_cloud || cloud.messages == 0) continue;
      if (t.messages < cloud.messages || 10 * t.messages > 11 * cloud.messages) continue;
      const std::set<std::uint32_t>& mine = seqs[t.topic];
      bool covers = true;
      for (const std::uint32_t q : seqs[cloud.topic]) covers = covers && mine.count(q) > 0;
      if (covers) t.trigger_for.push_back(cloud.topic);
    }
  }
  return out;
}

}  // namespace concord::io
