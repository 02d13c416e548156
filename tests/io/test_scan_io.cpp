#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>

#include "concord/io/scan_io.h"
#include "support/test_support.h"

namespace concord::io {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

PointCloud small_cloud() {
  PointCloud c;
  for (int i = 0; i < 5; ++i) {
    c.points.emplace_back(i, 2.0 * i, -0.5 * i);
    c.doppler.push_back(-1.5f * static_cast<float>(i));
    c.intensity.push_back(10.0f + static_cast<float>(i));
  }
  return c;
}

TEST(BinScan, SequenceLayoutRoundTrip) {
  const std::vector<std::string> fields{"x", "y", "z", "doppler", "intensity"};
  const std::string path = temp_path("concord_scan.bin");
  ASSERT_TRUE(write_bin_scan(small_cloud(), path, fields).ok());
  EXPECT_EQ(std::filesystem::file_size(path), 5u * 5u * 4u);
  const Result<PointCloud> back = read_bin_scan(path, fields);
  std::filesystem::remove(path);
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->size(), 5u);
  EXPECT_EQ(back->points[3], Eigen::Vector3d(3, 6, -1.5));
  EXPECT_EQ(back->doppler[2], -3.0f);
  EXPECT_EQ(back->intensity[4], 14.0f);
}

TEST(BinScan, VodAndKittiLayouts) {
  const std::string path = temp_path("concord_vod.bin");
  {
    std::ofstream f(path, std::ios::binary);
    const float record[7] = {10.0f, -2.0f, 0.5f, 3.0f, -4.25f, 0.1f, 0.0f};
    f.write(reinterpret_cast<const char*>(record), sizeof(record));
  }
  const Result<PointCloud> vod = read_bin_scan(path, vod_radar_bin_fields());
  ASSERT_TRUE(vod.ok());
  EXPECT_EQ(vod->points[0], Eigen::Vector3d(10, -2, 0.5));
  EXPECT_EQ(vod->doppler[0], -4.25f);  // v_r
  EXPECT_EQ(vod->intensity[0], 3.0f);  // rcs
  // The same 28 bytes are not a whole number of 16-byte KITTI records.
  const Result<PointCloud> kitti = read_bin_scan(path, kitti_bin_fields());
  EXPECT_EQ(kitti.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(kitti.status().message().find("truncated record 1"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(BinScan, NonFiniteRecordIsNamed) {
  const std::string path = temp_path("concord_nan.bin");
  {
    std::ofstream f(path, std::ios::binary);
    const float records[6] = {1, 2, 3, 4, std::numeric_limits<float>::quiet_NaN(), 6};
    f.write(reinterpret_cast<const char*>(records), sizeof(records));
  }
  const Result<PointCloud> c = read_bin_scan(path, {"x", "y", "z"});
  std::filesystem::remove(path);
  EXPECT_NE(c.status().message().find("record 1: non-finite value"), std::string::npos);
  EXPECT_NE(read_bin_scan(path, {"x", "y"}).status().message().find("must include x, y and z"),
            std::string::npos);
  EXPECT_EQ(read_bin_scan("/nonexistent.bin", {"x", "y", "z"}).status().code(),
            StatusCode::kIoError);
}

// The real TI mmWave recording (shared/data/radar_real): 412 scans, 17872 detections, Doppler
// in -2.87..1.50 m/s and intensity 6.0..47.5 (its README).
TEST(CsvScan, RealRadarRecording) {
  const Result<std::vector<PointCloud>> scans =
      read_csv_scans(test::shared_data("radar_real/rio_ti_mmwave/radar_scans.csv"), "scan_idx");
  ASSERT_TRUE(scans.ok()) << scans.status().message();
  EXPECT_EQ(scans->size(), 412u);
  std::size_t total = 0, smallest = 1000, largest = 0;
  float dmin = 1e9f, dmax = -1e9f, imin = 1e9f, imax = -1e9f;
  double max_range = 0.0;
  for (const PointCloud& s : *scans) {
    ASSERT_TRUE(s.has_doppler() && s.has_intensity());
    total += s.size();
    smallest = std::min(smallest, s.size());
    largest = std::max(largest, s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
      dmin = std::min(dmin, s.doppler[i]);
      dmax = std::max(dmax, s.doppler[i]);
      imin = std::min(imin, s.intensity[i]);
      imax = std::max(imax, s.intensity[i]);
      max_range = std::max(max_range, s.points[i].norm());
    }
  }
  EXPECT_EQ(total, 17872u);
  EXPECT_EQ(smallest, 19u);  // README: width 19..87
  EXPECT_EQ(largest, 87u);
  EXPECT_NEAR(dmin, -2.87f, 0.01f);
  EXPECT_NEAR(dmax, 1.50f, 0.01f);
  EXPECT_NEAR(imin, 6.0f, 0.01f);
  EXPECT_NEAR(imax, 47.5f, 0.01f);
  EXPECT_LT(max_range, 60.0);  // an indoor/short-range mmWave radar
}

// Drivers' spellings of the Doppler and intensity fields, in any letter case; a second name for
// one of them is a repeat.
TEST(CsvScan, DopplerAndIntensityAliases) {
  EXPECT_TRUE(is_doppler_field("Doppler"));
  EXPECT_TRUE(is_doppler_field("radial_velocity"));
  EXPECT_TRUE(is_doppler_field("v_doppler_mps"));
  EXPECT_TRUE(is_doppler_field("V_R"));
  EXPECT_FALSE(is_doppler_field("v_r_compensated"));
  EXPECT_FALSE(is_doppler_field("doppler2"));
  EXPECT_TRUE(is_intensity_field("Power"));
  EXPECT_TRUE(is_intensity_field("RCS"));
  EXPECT_FALSE(is_intensity_field("snr"));
  const std::string path = temp_path("concord_aliases.csv");
  std::ofstream(path) << "x,y,z,Doppler,POWER\n1,2,3,-0.5,12\n";
  const Result<PointCloud> c = read_csv_scan(path);
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->doppler, (std::vector<float>{-0.5f}));
  EXPECT_EQ(c->intensity, (std::vector<float>{12.0f}));
  std::ofstream(path) << "x,y,z,doppler,velocity\n1,2,3,-0.5,1\n";
  const Result<PointCloud> twice = read_csv_scan(path);
  ASSERT_FALSE(twice.ok());
  EXPECT_NE(twice.status().message().find("repeats"), std::string::npos)
      << twice.status().message();
  std::filesystem::remove(path);
}

TEST(CsvScan, ErrorsNameTheLine) {
  const std::string path = temp_path("concord_bad.csv");
  struct Case {
    const char* text;
    const char* expected;
  };
  for (const Case& c :
       {Case{"", "empty file"}, Case{"a,b,c\n1,2,3\n", ":1: header: fields must include x"},
        Case{"x,y,z\n1,2\n", ":2: 2 values, header has 3 columns"},
        Case{"x,y,z\n1,2,3\n4,five,6\n", ":3: column 'y': 'five' is not a number"},
        Case{"x,y,z,doppler\n1,2,3,nan\n", ":2: non-finite value"},
        // Finite as a double, infinite as the float a cloud stores (found by the reader fuzz).
        Case{"x,y,z,intensity\n1,2,3,6.7e81\n", ":2: a Doppler or intensity value is out of"},
        Case{"x,x,y,z\n", "field 'x' repeats"},
        Case{"x,y,z\n1,\"2,3\n", ":2: a quote is not closed"},
        Case{"x;y;z\n1;2;3\n",
             ":1: the header is one column, 'x;y;z': concord reads "
             "comma-separated values, and this file looks ';'-separated"},
        Case{"x\ty\tz\n1\t2\t3\n", "this file looks tab-separated"}}) {
    std::ofstream(path) << c.text;
    const Result<PointCloud> r = read_csv_scan(path);
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_NE(r.status().message().find(c.expected), std::string::npos) << r.status().message();
  }
  // RFC 4180 quoting, as spreadsheet and pandas exports write it: quoted cells, "" inside, a
  // comma inside quotes, blanks around, CRLF line ends.
  std::ofstream(path) << "\"x\",\"y\", \"z\" ,\"note\"\r\n\"1.5\",2, \"3\" ,\"a \"\"b\"\", c\"\r\n";
  const Result<PointCloud> quoted = read_csv_scan(path);
  ASSERT_TRUE(quoted.ok()) << quoted.status().message();
  ASSERT_EQ(quoted->size(), 1u);
  EXPECT_EQ(quoted->points[0], Eigen::Vector3d(1.5, 2, 3));
  std::ofstream(path) << "x, y, z, velocity, extra\n1, 2, 3, -0.5, hello\n";
  const Result<PointCloud> ok = read_csv_scan(path);
  ASSERT_TRUE(ok.ok()) << ok.status().message();
  EXPECT_EQ(ok->doppler[0], -0.5f);
  EXPECT_FALSE(ok->has_intensity());
  EXPECT_NE(read_csv_scans(path, "scan").status().message().find("no column 'scan'"),
            std::string::npos);
  std::filesystem::remove(path);
}

// A recording as one table: scans by a column, times from seconds + nanoseconds columns, every
// row of a scan at the scan's time; a times table keyed by another column.
TEST(CsvRecording, ScansAndTimesFromColumns) {
  const std::string path = temp_path("concord_recording.csv");
  std::ofstream(path) << "scan,sec,nsec,x,y,z,velocity\n"
                         "7,100,500000000,1,2,3,-0.5\n"
                         "7,100,500000000,4,5,6,0.25\n"
                         "9,100,600000000,7,8,9,0\n"
                         "7,100,500000000,1,1,1,1\n";
  const Result<CsvRecording> r =
      read_csv_recording(path, {.scan_column = "scan", .time_columns = {"sec", "nsec"}});
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->scans.size(), 2u);
  EXPECT_EQ(r->scan_keys, (std::vector<std::string>{"7", "9"}));
  EXPECT_EQ(r->scans[0].size(), 3u);  // rows need not be contiguous
  EXPECT_EQ(r->scans[1].points[0], Eigen::Vector3d(7, 8, 9));
  ASSERT_EQ(r->times.size(), 2u);
  EXPECT_DOUBLE_EQ(r->times[0], 100.5);
  EXPECT_DOUBLE_EQ(r->times[1], 100.6);
  const Result<CsvRecording> seconds =
      read_csv_recording(path, {.scan_column = "scan", .time_columns = {"sec"}});
  ASSERT_TRUE(seconds.ok());
  EXPECT_EQ(seconds->times, (std::vector<double>{100.0, 100.0}));
  EXPECT_TRUE(read_csv_recording(path, {.scan_column = "scan"})->times.empty());
  // A single column in another unit (nanosecond stamps).
  std::ofstream(path) << "scan,stamp_ns,x,y,z\n1,1632233878936484083,0,0,0\n"
                         "2,1632233879036484083,0,0,0\n";
  const Result<CsvRecording> ns = read_csv_recording(
      path, {.scan_column = "scan", .time_columns = {"stamp_ns"}, .time_unit_s = 1e-9});
  ASSERT_TRUE(ns.ok()) << ns.status().message();
  EXPECT_NEAR(ns->times[0], 1632233878.936484083, 1e-6);
  EXPECT_NEAR(ns->times[1] - ns->times[0], 0.1, 1e-6);
  EXPECT_FALSE(
      read_csv_recording(
          path, {.scan_column = "scan", .time_columns = {"stamp_ns", "scan"}, .time_unit_s = 1e-9})
          .ok());

  struct Case {
    const char* text;
    std::vector<std::string> time_columns;
    const char* expected;
  };
  for (const Case& c :
       {Case{"scan,t,x,y,z\n1,0.1,0,0,0\n1,0.2,0,0,0\n",
             {"t"},
             ":3: scan '1' has another time than on line 2"},
        Case{"scan,t,x,y,z\n1,soon,0,0,0\n", {"t"}, ":2: column 't': 'soon' is not a number"},
        Case{"scan,t,x,y,z\n1,inf,0,0,0\n", {"t"}, ":2: column 't': non-finite"},
        Case{"scan,s,ns,x,y,z\n1,5,1000000000,0,0,0\n", {"s", "ns"}, "outside [0, 1e9)"},
        Case{"scan,x,y,z\n1,0,0,0\n", {"stamp"}, ":1: header has no column 'stamp'"},
        Case{"scan,t,x,y,z\n1,0,0,0,0\n", {"t", "t", "t"}, "one (seconds) or two"}}) {
    std::ofstream(path) << c.text;
    const Result<CsvRecording> bad =
        read_csv_recording(path, {.scan_column = "scan", .time_columns = c.time_columns});
    ASSERT_FALSE(bad.ok()) << c.text;
    EXPECT_NE(bad.status().message().find(c.expected), std::string::npos) << bad.status().message();
  }

  std::ofstream(path) << "seq,stamp_sec,stamp_nsec,other\n3,10,250000000,a\n4,10,350000000,b\n"
                         "3,10,250000000,c\n";
  const Result<std::map<std::string, double>> times =
      read_csv_times(path, "seq", {"stamp_sec", "stamp_nsec"});
  ASSERT_TRUE(times.ok()) << times.status().message();
  EXPECT_EQ(times->size(), 2u);
  EXPECT_DOUBLE_EQ(times->at("3"), 10.25);
  EXPECT_DOUBLE_EQ(times->at("4"), 10.35);
  std::ofstream(path) << "seq,t\n3,1.0\n4,2.0\n3,1.5\n";
  const Result<std::map<std::string, double>> clash = read_csv_times(path, "seq", {"t"});
  ASSERT_FALSE(clash.ok());
  EXPECT_NE(clash.status().message().find(":4: key '3' has another time than on line 2"),
            std::string::npos)
      << clash.status().message();
  EXPECT_FALSE(read_csv_times(path, "seq", {}).ok());
  EXPECT_EQ(read_csv_times("/nonexistent.csv", "seq", {"t"}).status().code(), StatusCode::kIoError);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace concord::io
