#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "concord/io/sequence.h"

namespace concord::io {
namespace {

namespace fs = std::filesystem;

// The example of DESIGN.md §5, verbatim.
constexpr const char* kDesignExample = R"(sensor:
  type: radar4d            # radar4d | lidar
  rate_hz: 10
  sigma_range_m: 0.10      # per-detection noise, used by the measurement covariance
  sigma_azimuth_deg: 0.5
  sigma_elevation_deg: 1.0
  max_range_m: 150
  fov_azimuth_deg: 120
  fov_elevation_deg: 30
T_base_sensor: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]   # row-major; ground truth is of the sensor
scans:
  format: bin              # bin | pcd
  fields: [x, y, z, doppler, intensity]   # float32 little-endian records in this order (bin)
)";

TEST(SequenceMeta, ParsesTheDesignExample) {
  const Result<SequenceMeta> meta = parse_sequence_meta(kDesignExample, "meta.yaml");
  ASSERT_TRUE(meta.ok()) << meta.status().message();
  EXPECT_EQ(meta->sensor_type, "radar4d");
  EXPECT_EQ(meta->rate_hz, 10.0);
  EXPECT_EQ(meta->sigma_elevation_deg, 1.0);
  EXPECT_EQ(meta->scan_fields, (std::vector<std::string>{"x", "y", "z", "doppler", "intensity"}));
  EXPECT_TRUE(meta->T_base_sensor.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(SequenceMeta, MissingKeysTakeDefaults) {
  const Result<SequenceMeta> meta = parse_sequence_meta("sensor:\n  rate_hz: 20\n", "m");
  ASSERT_TRUE(meta.ok());
  EXPECT_EQ(meta->rate_hz, 20.0);
  EXPECT_EQ(meta->max_range_m, 150.0);
  EXPECT_EQ(meta->scan_format, "bin");
}

TEST(SequenceMeta, ErrorsNameTheLine) {
  struct Case {
    const char* text;
    const char* expected;
  };
  for (const Case& c :
       {Case{"sensor:\n  typo: 1\n", "m:2: unknown key 'sensor.typo'"},
        Case{"sensor:\n  rate_hz: fast\n", "m:2: sensor.rate_hz: 'fast' is not a finite number"},
        Case{"sensor:\n  type: sonar\n", "sensor.type must be radar4d or lidar"},
        Case{"sensor:\n  rate_hz: 10\n  rate_hz: 20\n", "m:3: duplicate key"},
        Case{"T_base_sensor: [1, 0]\n", "m:1: T_base_sensor must be a list of 16 numbers"},
        Case{"T_base_sensor: [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\n", "not a rotation"},
        Case{"scans:\n  fields: [a, b]\n", "scans.fields must include x, y and z"},
        Case{"  rate_hz: 10\n", "m:1: indented key outside a section"},
        Case{"sensor\n", "m:1: expected 'key: value'"},
        Case{"scans:\n  fields: [x, y\n", "m:2: unterminated list"}}) {
    const Result<SequenceMeta> meta = parse_sequence_meta(c.text, "m");
    ASSERT_FALSE(meta.ok()) << c.text;
    EXPECT_NE(meta.status().message().find(c.expected), std::string::npos)
        << meta.status().message();
  }
}

class SequenceFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() / ("concord_seq_" + std::to_string(::getpid()))).string();
    fs::remove_all(dir_);
    for (int i = 0; i < 3; ++i) {
      PointCloud scan;
      std::vector<DetectionLabel> labels;
      for (int k = 0; k <= i; ++k) {
        scan.points.emplace_back(10.0 + k, i, 0.5);
        scan.doppler.push_back(-1.0f * static_cast<float>(k));
        scan.intensity.push_back(5.0f);
        labels.push_back(k == 1 ? DetectionLabel::kGhost : DetectionLabel::kStatic);
      }
      scans_.push_back(scan);
      labels_.push_back(labels);
      times_.push_back(100.0 + 0.1 * i);
      StampedPose pose;
      pose.time = times_.back();
      pose.T_world_sensor.translation() = Eigen::Vector3d(i, 0, 0);
      groundtruth_.push_back(pose);
    }
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string dir_;
  std::vector<PointCloud> scans_;
  std::vector<std::vector<DetectionLabel>> labels_;
  std::vector<double> times_;
  Trajectory groundtruth_;
};

TEST_F(SequenceFolder, WriteOpenLoad) {
  ASSERT_TRUE(write_sequence(dir_, SequenceMeta{}, times_, scans_, groundtruth_, labels_).ok());
  const Result<Sequence> seq = Sequence::open(dir_);
  ASSERT_TRUE(seq.ok()) << seq.status().message();
  EXPECT_EQ(seq->size(), 3u);
  ASSERT_TRUE(seq->groundtruth().has_value());
  EXPECT_EQ(seq->groundtruth()->at(2).T_world_sensor.translation().x(), 2.0);
  const Result<PointCloud> scan = seq->load_scan(2);
  ASSERT_TRUE(scan.ok());
  EXPECT_EQ(scan->size(), 3u);
  EXPECT_EQ(scan->doppler[2], -2.0f);
  const Result<std::vector<DetectionLabel>> labels = seq->load_labels(2);
  ASSERT_TRUE(labels.ok());
  EXPECT_EQ(labels->at(1), DetectionLabel::kGhost);
  EXPECT_TRUE(fs::exists(fs::path(dir_) / "scans" / "000002.bin"));
}

TEST_F(SequenceFolder, RewritingLeavesNoStaleFiles) {
  ASSERT_TRUE(write_sequence(dir_, SequenceMeta{}, times_, scans_, groundtruth_, labels_).ok());
  const std::vector<double> one_time{times_[0]};
  ASSERT_TRUE(write_sequence(dir_, SequenceMeta{}, one_time, {scans_[0]}, {}, {}).ok());
  EXPECT_FALSE(fs::exists(fs::path(dir_) / "scans" / "000002.bin"));
  EXPECT_FALSE(fs::exists(fs::path(dir_) / "labels"));
  EXPECT_FALSE(fs::exists(fs::path(dir_) / "groundtruth.txt"));
  EXPECT_EQ(Sequence::open(dir_)->size(), 1u);
}

TEST_F(SequenceFolder, PcdScansAndNoGroundTruth) {
  SequenceMeta meta;
  meta.scan_format = "pcd";
  ASSERT_TRUE(write_sequence(dir_, meta, times_, scans_, {}, {}).ok());
  const Result<Sequence> seq = Sequence::open(dir_);
  ASSERT_TRUE(seq.ok()) << seq.status().message();
  EXPECT_FALSE(seq->groundtruth().has_value());
  EXPECT_FALSE(seq->has_labels());
  EXPECT_EQ(seq->load_scan(1)->size(), 2u);
}

TEST_F(SequenceFolder, BrokenFoldersAreNamed) {
  EXPECT_EQ(Sequence::open(dir_ + "/nope").status().code(), StatusCode::kIoError);
  ASSERT_TRUE(write_sequence(dir_, SequenceMeta{}, times_, scans_, groundtruth_, labels_).ok());
  fs::remove(fs::path(dir_) / "scans" / "000001.bin");
  EXPECT_NE(Sequence::open(dir_).status().message().find("000001.bin: missing scan file"),
            std::string::npos);
  ASSERT_TRUE(write_sequence(dir_, SequenceMeta{}, times_, scans_, groundtruth_, labels_).ok());
  std::ofstream(fs::path(dir_) / "times.txt") << "100\n100.1\n100.15\n";
  EXPECT_NE(Sequence::open(dir_).status().message().find("pose 2 at t = 100.2 but scan 2"),
            std::string::npos);
  std::ofstream(fs::path(dir_) / "times.txt") << "100\n99\n100.2\n";
  EXPECT_NE(Sequence::open(dir_).status().message().find("times.txt:2: timestamp 99"),
            std::string::npos);
  ASSERT_TRUE(write_sequence(dir_, SequenceMeta{}, times_, scans_, groundtruth_, labels_).ok());
  std::ofstream(fs::path(dir_) / "labels" / "000000.txt") << "static\nbanana\n";
  const Result<Sequence> seq = Sequence::open(dir_);
  ASSERT_TRUE(seq.ok());
  EXPECT_NE(seq->load_labels(0).status().message().find("000000.txt:2: unknown label 'banana'"),
            std::string::npos);
  // A truncated scan file is reported when loaded, naming the record.
  std::ofstream(fs::path(dir_) / "scans" / "000002.bin", std::ios::binary) << "123456";
  EXPECT_NE(seq->load_scan(2).status().message().find("truncated record"), std::string::npos);
}

}  // namespace
}  // namespace concord::io
