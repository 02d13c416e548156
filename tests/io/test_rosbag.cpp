// The ROS 1 bag reader, message decoders and bag recordings: the real TI mmWave bag against the
// stager's independent CSV conversion of it (shared/data/radar_real), and bags built byte by byte
// (support/ros_bag_writer.h) for layouts and damage the real one does not have.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <map>

#include "concord/io/bag_recording.h"
#include "concord/io/ros_messages.h"
#include "concord/io/rosbag.h"
#include "concord/io/scan_io.h"
#include "decompress.h"
#include "support/ros_bag_writer.h"
#include "support/test_support.h"

namespace concord::io {
namespace {

namespace fs = std::filesystem;
using test::TestConnection;
using test::TestMessage;

const std::string kTi = "radar_real/rio_ti_mmwave/";

std::string temp_bag(const std::string& name, const std::string& bytes) {
  const fs::path path =
      fs::temp_directory_path() / ("concord_bag_" + std::to_string(getpid()) + "_" + name + ".bag");
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  return path.string();
}

const TestConnection kRadar{1, "/radar/points", "sensor_msgs/PointCloud2"};

// Three radar scans on header stamps 10.0, 10.1, 10.2 s, seq 7, 8, 9, received in the opposite
// order (50 s and 2, 1, 0 ns).
std::vector<TestMessage> three_scans() {
  std::vector<TestMessage> m;
  for (std::uint32_t i = 0; i < 3; ++i) {
    const float s = static_cast<float>(i);
    m.push_back(
        {1, 50, 2 - i,
         test::radar_cloud(test::ros_header(7 + i, 10, 100000000u * i),
                           {{1.0f + s, 2.0f, 0.5f, -0.25f}, {3.0f, -1.0f - s, 0.0f, 1.5f}})});
  }
  return m;
}

TEST(RosBag, TheTiRecordingMatchesTheStagersCsvConversion) {
  BagRecordingOptions options;
  options.trigger_topic = "/sensor_platform/radar_right/trigger";
  const Result<BagRecording> bag =
      read_bag_recording(test::shared_data(kTi + "ti_mmwave_rospkg_demo.bag"), options);
  ASSERT_TRUE(bag.ok()) << bag.status().to_string();
  EXPECT_EQ(bag->scan_topic, "/ti_mmwave/radar_scan_pcl");  // the bag's only PointCloud2 topic

  CsvRecordingColumns columns;
  columns.scan_column = "scan_idx";
  columns.join_column = "header_seq";
  const Result<CsvRecording> csv =
      read_csv_recording(test::shared_data(kTi + "radar_scans.csv"), columns);
  ASSERT_TRUE(csv.ok()) << csv.status().to_string();
  const Result<std::map<std::string, double>> triggers =
      read_csv_times(test::shared_data(kTi + "radar_triggers.csv"), "header_seq",
                     {"header_stamp_sec", "header_stamp_nsec"});
  ASSERT_TRUE(triggers.ok()) << triggers.status().to_string();

  ASSERT_EQ(bag->scans.size(), 412u);  // the README's count
  ASSERT_EQ(csv->scans.size(), 412u);
  std::size_t points = 0;
  for (std::size_t i = 0; i < 412; ++i) {
    // The CSV prints floats with 9 significant digits, which round-trip float32 exactly.
    const PointCloud& a = bag->scans[i];
    const PointCloud& b = csv->scans[i];
    ASSERT_EQ(a.size(), b.size()) << "scan " << i;
    ASSERT_EQ(std::to_string(bag->seqs[i]), csv->join_keys[i]) << "scan " << i;
    for (std::size_t k = 0; k < a.size(); ++k) {
      // The bag holds float32 coordinates; the CSV's text parses to the nearest double.
      ASSERT_EQ(a.points[k], a.points[k].cast<float>().cast<double>());
      ASSERT_EQ(a.points[k].cast<float>(), b.points[k].cast<float>())
          << "scan " << i << " point " << k;
      ASSERT_EQ(a.doppler[k], b.doppler[k]) << "scan " << i << " point " << k;
      ASSERT_EQ(a.intensity[k], b.intensity[k]) << "scan " << i << " point " << k;
    }
    EXPECT_NEAR(bag->times[i], triggers->at(csv->join_keys[i]), 1e-9) << "scan " << i;
    points += a.size();
  }
  EXPECT_EQ(points, 17872u);
  EXPECT_EQ(bag->dropped_non_finite, 0u);

  // Its clouds carry no stamps (README): the default says what to use instead.
  const Result<BagRecording> unstamped =
      read_bag_recording(test::shared_data(kTi + "ti_mmwave_rospkg_demo.bag"), {});
  ASSERT_FALSE(unstamped.ok());
  EXPECT_NE(unstamped.status().message().find("header stamp 0"), std::string::npos);
  EXPECT_NE(unstamped.status().message().find("--trigger-topic"), std::string::npos);
  // The receive times are the bag's clock (README: 1632233878.88 .. 1632233919.14).
  BagRecordingOptions record;
  record.stamps = BagStamps::kRecord;
  const Result<BagRecording> received =
      read_bag_recording(test::shared_data(kTi + "ti_mmwave_rospkg_demo.bag"), record);
  ASSERT_TRUE(received.ok()) << received.status().to_string();
  EXPECT_GE(received->times.front(), 1632233878.8);
  EXPECT_LE(received->times.back(), 1632233919.2);

  // The connections alone, from the index section: all four topics, no message.
  const Result<Bag> listing = read_rosbag(test::shared_data(kTi + "ti_mmwave_rospkg_demo.bag"));
  ASSERT_TRUE(listing.ok()) << listing.status().to_string();
  EXPECT_EQ(listing->connections.size(), 4u);
  EXPECT_TRUE(listing->messages.empty());
  // Its four types (Imu, Header, PointCloud2, FluidPressure) all begin with a header.
  for (const BagConnection& c : listing->connections) EXPECT_TRUE(starts_with_header(c)) << c.type;
  EXPECT_FALSE(starts_with_header({0, "/t", "geometry_msgs/Point", "", "float64 x\nfloat64 y\n"}));
  EXPECT_TRUE(starts_with_header({0, "/t", "my/Stamped", "", "# comment\n\n  Header header\n"}));
}

// The listing of the TI bag: its README's message counts, the clouds' 19..87 points and missing
// stamps, and the trigger topic found as the one that can time the clouds (not the IMU, whose
// sequence numbers also cover theirs but come 20 times as often).
TEST(RosBag, SummaryOfTheTiBag) {
  const Result<std::vector<BagTopicSummary>> topics =
      summarize_bag(test::shared_data(kTi + "ti_mmwave_rospkg_demo.bag"));
  ASSERT_TRUE(topics.ok()) << topics.status().to_string();
  ASSERT_EQ(topics->size(), 4u);
  std::map<std::string, BagTopicSummary> by_topic;
  for (const BagTopicSummary& t : *topics) by_topic[t.topic] = t;
  EXPECT_EQ(by_topic["/sensor_platform/imu"].messages, 8270u);
  EXPECT_EQ(by_topic["/sensor_platform/baro"].messages, 2057u);
  const BagTopicSummary& trigger = by_topic["/sensor_platform/radar_right/trigger"];
  const BagTopicSummary& clouds = by_topic["/ti_mmwave/radar_scan_pcl"];
  EXPECT_EQ(trigger.messages, 413u);
  EXPECT_EQ(trigger.zero_stamps, 0u);
  EXPECT_EQ(trigger.trigger_for, (std::vector<std::string>{"/ti_mmwave/radar_scan_pcl"}));
  EXPECT_TRUE(by_topic["/sensor_platform/imu"].trigger_for.empty());
  EXPECT_EQ(clouds.messages, 412u);
  EXPECT_TRUE(clouds.point_cloud);
  EXPECT_EQ(clouds.zero_stamps, 412u);
  EXPECT_EQ(clouds.min_points, 19u);
  EXPECT_EQ(clouds.max_points, 87u);
  EXPECT_TRUE(clouds.doppler);
  EXPECT_NEAR(clouds.last_record_s - clouds.first_record_s, 40.15, 0.01);
}

TEST(RosBag, ScansInTimeOrderWithTheirValues) {
  std::vector<TestMessage> messages = three_scans();
  std::swap(messages[0], messages[2]);  // recorded out of order: the header stamps decide
  const std::string path = temp_bag("order", test::make_bag({kRadar}, messages));
  const Result<BagRecording> r = read_bag_recording(path, {});
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  ASSERT_EQ(r->scans.size(), 3u);
  EXPECT_EQ(r->times, (std::vector<double>{10.0, 10.1, 10.2}));
  EXPECT_EQ(r->seqs, (std::vector<std::uint32_t>{7, 8, 9}));
  EXPECT_EQ(r->scans[1].points[0], Eigen::Vector3d(2.0, 2.0, 0.5));
  EXPECT_EQ(r->scans[2].points[1], Eigen::Vector3d(3.0, -3.0, 0.0));
  EXPECT_EQ(r->scans[0].doppler, (std::vector<float>{-0.25f, 1.5f}));
  EXPECT_FALSE(r->scans[0].has_intensity());
  EXPECT_EQ(r->time_source, "header stamps of /radar/points");

  // Receive times instead: the opposite order.
  BagRecordingOptions record;
  record.stamps = BagStamps::kRecord;
  const Result<BagRecording> received = read_bag_recording(path, record);
  ASSERT_TRUE(received.ok()) << received.status().to_string();
  EXPECT_EQ(received->seqs, (std::vector<std::uint32_t>{9, 8, 7}));

  // An interrupted recording (index_pos 0, no index section) reads the same.
  const std::string unindexed = temp_bag("unindexed", test::make_bag({kRadar}, messages, false));
  const Result<BagRecording> u = read_bag_recording(unindexed, {});
  ASSERT_TRUE(u.ok()) << u.status().to_string();
  EXPECT_EQ(u->times, r->times);
  fs::remove(path);
  fs::remove(unindexed);
}

TEST(RosBag, PointCloud2LayoutsTypesAndByteOrder) {
  // float64 coordinates, uint16 intensity, int8 Doppler, 3 padding bytes per point, 2 rows with
  // 5 padding bytes each; the second point of row 1 is a NaN hole.
  const std::vector<test::TestPointField> fields{{"x", 0, 8},        {"y", 8, 8},
                                                 {"z", 16, 8},       {"intensity", 24, 4},
                                                 {"doppler", 26, 1}, {"ring", 27, 2}};
  const auto point = [](double x, double y, double z, std::uint16_t i, std::int8_t d, bool big) {
    std::string p = test::f64(x) + test::f64(y) + test::f64(z);
    std::string ii = {static_cast<char>(i & 0xff), static_cast<char>(i >> 8)};
    if (big) {
      for (int k = 0; k < 3; ++k) std::reverse(p.begin() + 8 * k, p.begin() + 8 * k + 8);
      std::reverse(ii.begin(), ii.end());
    }
    return p + ii + std::string(1, static_cast<char>(d)) + std::string(5, '\x7f');
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const bool big : {false, true}) {
    const std::string row_pad(5, '\0');
    const std::string data = point(1.5, -2.25, 0.125, 300, -3, big) + point(4, 5, 6, 7, 8, big) +
                             row_pad + point(-7.5, 0, 1e3, 65535, -128, big) +
                             point(nan, 1, 1, 1, 1, big) + row_pad;
    const std::string message =
        test::point_cloud2(test::ros_header(1, 5, 0), 2, 2, fields, 32, 69, data, big);
    const Result<RosPointCloud> c =
        decode_point_cloud2(std::vector<std::uint8_t>(message.begin(), message.end()), "m");
    ASSERT_TRUE(c.ok()) << c.status().to_string();
    EXPECT_EQ(c->dropped_non_finite, 1u);
    ASSERT_EQ(c->cloud.size(), 3u) << (big ? "big-endian" : "little-endian");
    EXPECT_EQ(c->cloud.points[0], Eigen::Vector3d(1.5, -2.25, 0.125));
    EXPECT_EQ(c->cloud.points[2], Eigen::Vector3d(-7.5, 0, 1e3));
    EXPECT_EQ(c->cloud.intensity, (std::vector<float>{300, 7, 65535}));
    EXPECT_EQ(c->cloud.doppler, (std::vector<float>{-3, 8, -128}));
  }
}

// The layout of the x-RIO / ekf-rio radar datasets (the TI radar's scans as their recorder
// writes them): x y z snr_db noise_db v_doppler_mps range, float32; the Doppler is found.
TEST(RosBag, ReadsTheRadarInertialDatasetsLayout) {
  std::string data;
  for (const float v : {3.0f, -1.0f, 0.5f, 12.5f, 40.0f, -0.75f, 3.2f}) data += test::f32(v);
  const std::string message = test::point_cloud2(test::ros_header(1, 5, 0), 1, 1,
                                                 {{"x", 0, 7},
                                                  {"y", 4, 7},
                                                  {"z", 8, 7},
                                                  {"snr_db", 12, 7},
                                                  {"noise_db", 16, 7},
                                                  {"v_doppler_mps", 20, 7},
                                                  {"range", 24, 7}},
                                                 28, 28, data);
  const Result<RosPointCloud> c =
      decode_point_cloud2(std::vector<std::uint8_t>(message.begin(), message.end()), "m");
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  ASSERT_EQ(c->cloud.size(), 1u);
  EXPECT_EQ(c->cloud.points[0], Eigen::Vector3d(3.0, -1.0, 0.5));
  EXPECT_EQ(c->cloud.doppler, (std::vector<float>{-0.75f}));
  EXPECT_TRUE(c->cloud.intensity.empty());  // an SNR in dB is not an intensity
}

TEST(RosBag, MessagesOfAnotherShapeAreErrors) {
  const auto decode = [](const std::string& m) {
    return decode_point_cloud2(std::vector<std::uint8_t>(m.begin(), m.end()), "scan 3");
  };
  const std::string h = test::ros_header(1, 5, 0);
  const std::string four(16, '\0');
  // A trailing byte: another definition than PointCloud2's.
  Result<RosPointCloud> r = decode(
      test::point_cloud2(h, 1, 1, {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}}, 16, 16, four) + "x");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("bytes left"), std::string::npos) << r.status().message();
  // No z.
  r = decode(
      test::point_cloud2(h, 1, 1, {{"x", 0, 7}, {"y", 4, 7}, {"range", 8, 7}}, 16, 16, four));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("no x, y, z"), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find("range"), std::string::npos) << r.status().message();
  // A field past point_step; a datatype that does not exist; data shorter than the points.
  r = decode(test::point_cloud2(h, 1, 1, {{"x", 0, 7}, {"y", 4, 7}, {"z", 14, 7}}, 16, 16, four));
  EXPECT_FALSE(r.ok());
  r = decode(test::point_cloud2(h, 1, 1, {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 9}}, 16, 16, four));
  EXPECT_FALSE(r.ok());
  r = decode(test::point_cloud2(h, 2, 1, {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}}, 16, 16, four));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("need 32 data bytes"), std::string::npos)
      << r.status().message();
  // No points (an empty scan), even with a huge height: an empty cloud, at once.
  r = decode(
      test::point_cloud2(h, 4000000000u, 0, {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}}, 16, 0, ""));
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_TRUE(r->cloud.empty());
  // Cut short anywhere: an error naming the message, never a read past its end.
  const std::string whole =
      test::point_cloud2(h, 1, 1, {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}}, 16, 16, four);
  ASSERT_TRUE(decode(whole).ok());
  for (std::size_t n = 0; n < whole.size(); ++n) {
    r = decode(whole.substr(0, n));
    ASSERT_FALSE(r.ok()) << n;
    EXPECT_EQ(r.status().message().rfind("scan 3", 0), 0u) << r.status().message();
  }
}

TEST(RosBag, GroundTruthFromEachStampedPoseType) {
  const double s = std::sqrt(0.5);
  const std::string pose = test::ros_pose(1, 2, 3, 0, 0, s, s);  // 90 degrees about z
  const std::string cov(36 * 8, '\0');
  struct Case {
    std::string type, body;
  };
  const std::vector<Case> cases{
      {"geometry_msgs/PoseStamped", pose},
      {"geometry_msgs/PoseWithCovarianceStamped", pose + cov},
      {"geometry_msgs/TransformStamped", test::ros_string("base") + pose},
      {"nav_msgs/Odometry", test::ros_string("base") + pose + cov + std::string(42 * 8, '\0')},
  };
  for (const Case& c : cases) {
    const TestConnection gt{2, "/gt", c.type};
    std::vector<TestMessage> messages = three_scans();
    for (std::uint32_t k = 0; k < 4; ++k) {
      messages.push_back(
          {2, 50, 10 + k, test::ros_header(k, 9, 900000000u - 300000000u * k) + c.body});
    }
    // Stamps 9.9, 9.6, 9.3, 9.0 s, recorded in that order; read back in time order.
    BagRecordingOptions options;
    options.groundtruth_topic = "/gt";
    const std::string path = temp_bag("gt", test::make_bag({kRadar, gt}, messages));
    const Result<BagRecording> r = read_bag_recording(path, options);
    ASSERT_TRUE(r.ok()) << c.type << ": " << r.status().to_string();
    ASSERT_EQ(r->groundtruth.size(), 4u) << c.type;
    EXPECT_NEAR(r->groundtruth.front().time, 9.0, 1e-12);
    EXPECT_NEAR(r->groundtruth.back().time, 9.9, 1e-12);
    const Eigen::Isometry3d& T = r->groundtruth.back().T_world_sensor;
    EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(1, 2, 3))) << c.type;
    EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()))
        << c.type;
    fs::remove(path);
  }
  // A quaternion that is not a rotation, and a pose type cut short, are errors.
  const std::string bad = test::ros_header(0, 9, 0) + test::ros_pose(0, 0, 0, 0, 0, 0, 2);
  EXPECT_FALSE(decode_stamped_pose("geometry_msgs/PoseStamped",
                                   std::vector<std::uint8_t>(bad.begin(), bad.end()), "gt")
                   .ok());
  const std::string odometry_as_pose = test::ros_header(0, 9, 0) + pose;
  const Result<RosStampedPose> cut = decode_stamped_pose(
      "nav_msgs/Odometry",
      std::vector<std::uint8_t>(odometry_as_pose.begin(), odometry_as_pose.end()), "gt");
  EXPECT_FALSE(cut.ok());
}

TEST(RosBag, TopicsTimesAndDamageAreNamedErrors) {
  const auto message_of = [](const std::string& bytes, const BagRecordingOptions& options) {
    const std::string path = temp_bag("errors", bytes);
    const Result<BagRecording> r = read_bag_recording(path, options);
    fs::remove(path);
    EXPECT_FALSE(r.ok());
    return r.ok() ? std::string() : r.status().message();
  };
  const std::string good = test::make_bag({kRadar}, three_scans());
  BagRecordingOptions options;

  // Two cloud topics and no --topic: both are listed.
  const TestConnection other{2, "/lidar/points", "sensor_msgs/PointCloud2"};
  std::string m = message_of(test::make_bag({kRadar, other}, three_scans()), options);
  EXPECT_NE(m.find("2 sensor_msgs/PointCloud2 topics"), std::string::npos) << m;
  EXPECT_NE(m.find("/lidar/points"), std::string::npos) << m;
  // An unknown topic, and one of the wrong type.
  options.scan_topic = "/nope";
  m = message_of(good, options);
  EXPECT_NE(m.find("no topic /nope"), std::string::npos) << m;
  EXPECT_NE(m.find("/radar/points"), std::string::npos) << m;
  options.scan_topic = "";
  options.groundtruth_topic = "/radar/points";
  m = message_of(good, options);
  EXPECT_NE(m.find("is sensor_msgs/PointCloud2, not stamped poses"), std::string::npos) << m;
  options = {};

  // Two scans at one time name both messages.
  std::vector<TestMessage> same = three_scans();
  same[2].data = test::radar_cloud(test::ros_header(9, 10, 100000000u), {{1, 2, 3, 4}});
  m = message_of(test::make_bag({kRadar}, same), options);
  EXPECT_NE(m.find("message 1"), std::string::npos) << m;
  EXPECT_NE(m.find("message 2"), std::string::npos) << m;
  EXPECT_NE(m.find("same time"), std::string::npos) << m;

  // A trigger topic without the scan's seq.
  const TestConnection trigger{3, "/trigger", "std_msgs/Header"};
  std::vector<TestMessage> triggered = three_scans();
  triggered.push_back({3, 49, 0, test::ros_header(7, 20, 0)});
  triggered.push_back({3, 49, 1, test::ros_header(8, 20, 100)});
  options.trigger_topic = "/trigger";
  m = message_of(test::make_bag({kRadar, trigger}, triggered), options);
  EXPECT_NE(m.find("header.seq 9 has no message on /trigger (its seqs run 7..8)"),
            std::string::npos)
      << m;
  options = {};

  // A compression concord does not know, and a chunk whose data are not what it says.
  m = message_of(test::make_bag({kRadar}, three_scans(), true, "zstd"), options);
  EXPECT_NE(m.find("compressed with 'zstd'"), std::string::npos) << m;
  m = message_of(test::make_bag({kRadar}, three_scans(), true, "bz2"), options);
  EXPECT_NE(m.find("(bz2 chunk): bzip2 stream byte 3: not a bzip2 stream (no 'BZh')"),
            std::string::npos)
      << m;
  // Not a bag.
  m = message_of("#ROSBAG V1.2\n", options);
  EXPECT_NE(m.find("not a ROS bag of format 2.0"), std::string::npos) << m;

  // Cut anywhere: an error naming the file (the index section may go: then it is an interrupted
  // recording, and still reads).
  const std::size_t index_pos = good.size() - test::connection_record(kRadar).size();
  for (std::size_t n = 0; n < good.size(); ++n) {
    const std::string path = temp_bag("cut", good.substr(0, n));
    const Result<BagRecording> r = read_bag_recording(path, {});
    if (n == index_pos) {
      EXPECT_TRUE(r.ok()) << r.status().to_string();
    } else {
      ASSERT_FALSE(r.ok()) << "cut at " << n;
      EXPECT_NE(r.status().message().find(path), std::string::npos) << r.status().message();
    }
    fs::remove(path);
  }
}

void expect_same_recording(const BagRecording& a, const BagRecording& b, const std::string& what) {
  ASSERT_EQ(a.scans.size(), b.scans.size()) << what;
  EXPECT_EQ(a.times, b.times) << what;
  for (std::size_t i = 0; i < a.scans.size(); ++i) {
    ASSERT_EQ(a.scans[i].points, b.scans[i].points) << what << " scan " << i;
    ASSERT_EQ(a.scans[i].doppler, b.scans[i].doppler) << what << " scan " << i;
    ASSERT_EQ(a.scans[i].intensity, b.scans[i].intensity) << what << " scan " << i;
  }
}

// The TI bag with its five 768 KB chunks compressed by bzip2 and lz4 (several block sizes and
// frame options) reads as the bag itself.
TEST(RosBag, CompressedChunksReadAsTheUncompressedBag) {
  const std::string original =
      test::file_bytes(test::shared_data(kTi + "ti_mmwave_rospkg_demo.bag"));
  BagRecordingOptions options;
  options.trigger_topic = "/sensor_platform/radar_right/trigger";
  const std::string plain_path = temp_bag("plain_ti", original);
  const Result<BagRecording> plain = read_bag_recording(plain_path, options);
  ASSERT_TRUE(plain.ok()) << plain.status().to_string();
  fs::remove(plain_path);
  // bzip2 -1: 100 KB blocks, eight per chunk; -9: one. lz4 -B4 -BD -BX --content-size: 64 KB
  // linked blocks with block checksums and the content size; -B6: roslz4's 1 MB independent
  // blocks with the content checksum.
  for (const auto& [compression, command] :
       {std::pair{"bz2", "bzip2 -c -1"}, std::pair{"bz2", "bzip2 -c -9"},
        std::pair{"lz4", "lz4 -c -q -B4 -BD -BX --content-size"},
        std::pair{"lz4", "lz4 -c -q -B6"}}) {
    const std::string bag = test::recompress_bag(
        original, compression,
        [&](const std::string& chunk) { return test::encode_with(command, chunk); });
    ASSERT_LT(bag.size(), original.size()) << command;
    const std::string path = temp_bag("compressed", bag);
    const Result<BagRecording> r = read_bag_recording(path, options);
    ASSERT_TRUE(r.ok()) << command << ": " << r.status().to_string();
    expect_same_recording(*plain, *r, command);
    // A flipped byte in the middle of the compressed data is caught (a checksum, a CRC or a
    // code that does not exist), and named.
    std::string damaged = bag;
    damaged[damaged.size() / 2] = static_cast<char>(damaged[damaged.size() / 2] ^ 0x10);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << damaged;
    const Result<BagRecording> d = read_bag_recording(path, options);
    ASSERT_FALSE(d.ok()) << command;
    EXPECT_NE(d.status().message().find(compression + std::string(" chunk")), std::string::npos)
        << d.status().message();
    fs::remove(path);
  }
}

// Frames the lz4 command line wrote (`printf '' | lz4 -c`, `printf abc | lz4 -c -BX`): their XXH32
// checksums, a stored block, and an empty frame.
TEST(RosBag, Lz4FramesAndXxh32AgainstTheLz4Tool) {
  const std::vector<std::uint8_t> empty{0x04, 0x22, 0x4d, 0x18, 0x64, 0x40, 0xa7, 0x00,
                                        0x00, 0x00, 0x00, 0x05, 0x5d, 0xcc, 0x02};
  const std::vector<std::uint8_t> abc{0x04, 0x22, 0x4d, 0x18, 0x74, 0x40, 0xbd, 0x03, 0x00,
                                      0x00, 0x80, 0x61, 0x62, 0x63, 0xff, 0x53, 0xd1, 0x32,
                                      0x00, 0x00, 0x00, 0x00, 0xff, 0x53, 0xd1, 0x32};
  EXPECT_EQ(xxh32(nullptr, 0, 0), 0x02CC5D05u);
  const std::uint8_t text[] = {'a', 'b', 'c'};
  EXPECT_EQ(xxh32(text, 3, 0), 0x32D153FFu);
  Result<std::vector<std::uint8_t>> r = decompress_lz4_frames(empty.data(), empty.size(), 0, "e");
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_TRUE(r->empty());
  r = decompress_lz4_frames(abc.data(), abc.size(), 3, "abc");
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(*r, (std::vector<std::uint8_t>{'a', 'b', 'c'}));
  // The announced size is held to: more or less output is an error.
  EXPECT_FALSE(decompress_lz4_frames(abc.data(), abc.size(), 2, "abc").ok());
  EXPECT_FALSE(decompress_lz4_frames(abc.data(), abc.size(), 4, "abc").ok());
  // Every truncation and every single-bit flip: an error or the same bytes, never a crash.
  for (std::size_t n = 0; n < abc.size(); ++n) {
    EXPECT_FALSE(decompress_lz4_frames(abc.data(), n, 3, "abc").ok()) << n;
  }
  for (std::size_t bit = 0; bit < 8 * abc.size(); ++bit) {
    std::vector<std::uint8_t> flipped = abc;
    flipped[bit / 8] = static_cast<std::uint8_t>(flipped[bit / 8] ^ (1u << (bit % 8)));
    const auto f = decompress_lz4_frames(flipped.data(), flipped.size(), 3, "abc");
    if (f.ok()) {
      EXPECT_EQ(*f, *r) << bit;
    }
  }
}

// Texts with long runs (the first stage's run-length code, zero runs past RUNA / RUNB's first
// digits), every byte value, and many blocks, through the bzip2 and lz4 tools and back.
TEST(RosBag, DecodersAgainstTheCommandLineEncoders) {
  std::string text;
  std::uint32_t state = 12345;
  const auto next = [&state] { return state = state * 1103515245u + 12345u; };
  for (int part = 0; part < 60; ++part) {
    switch (part % 4) {
      case 0:
        text += std::string(1 + next() % 3000, static_cast<char>(next() >> 16));
        break;
      case 1:
        for (int k = 0; k < 2000; ++k) text += static_cast<char>(next() >> 24);
        break;
      case 2:
        for (int k = 0; k < 400; ++k) text += "radar scan " + std::to_string(next() % 50) + " ";
        break;
      default:
        for (int k = 0; k < 256; ++k) text += static_cast<char>(k);
        text += std::string(4, 'q') + std::string(5, 'r') + std::string(259, 's');
    }
  }
  const std::vector<std::uint8_t> plain(text.begin(), text.end());
  for (const char* command : {"bzip2 -c -1", "bzip2 -c -9"}) {
    const std::string encoded = test::encode_with(command, text);
    const auto* data = reinterpret_cast<const std::uint8_t*>(encoded.data());
    const auto r = decompress_bzip2(data, encoded.size(), plain.size(), command);
    ASSERT_TRUE(r.ok()) << command << ": " << r.status().to_string();
    EXPECT_TRUE(*r == plain) << command;
    // Two streams one after the other (pbzip2 writes such files).
    const std::string twice = encoded + encoded;
    const auto t = decompress_bzip2(reinterpret_cast<const std::uint8_t*>(twice.data()),
                                    twice.size(), 2 * plain.size(), command);
    ASSERT_TRUE(t.ok()) << t.status().to_string();
    EXPECT_TRUE(std::equal(plain.begin(), plain.end(), t->begin() + plain.size()));
    for (std::size_t n = 0; n < encoded.size(); n += 1 + encoded.size() / 97) {
      EXPECT_FALSE(decompress_bzip2(data, n, plain.size(), command).ok()) << n;
    }
  }
  for (const char* command : {"lz4 -c -q -B4", "lz4 -c -q -B4 -BD", "lz4 -c -q -9 -B5 -BX"}) {
    const std::string encoded = test::encode_with(command, text);
    const auto* data = reinterpret_cast<const std::uint8_t*>(encoded.data());
    const auto r = decompress_lz4_frames(data, encoded.size(), plain.size(), command);
    ASSERT_TRUE(r.ok()) << command << ": " << r.status().to_string();
    EXPECT_TRUE(*r == plain) << command;
    for (std::size_t n = 0; n < encoded.size(); n += 1 + encoded.size() / 97) {
      EXPECT_FALSE(decompress_lz4_frames(data, n, plain.size(), command).ok()) << n;
    }
  }
}

}  // namespace
}  // namespace concord::io
