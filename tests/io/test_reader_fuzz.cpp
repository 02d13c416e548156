// Every file reader against damaged input: seeded mutations of valid files (flipped bytes,
// truncation, dropped or repeated lines, numbers replaced by NaN, Inf, overflow, negative counts or
// junk, stray bytes). A reader must either accept the file and return only finite values, or
// return an error that names the file; never crash, hang or over-allocate (the sanitizer build
// runs these too). The seeds are small real files from ../shared/data and files written by
// concord's own writers. CONCORD_FUZZ_CASES=N sets the mutations per seed (300 in the suite).
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "concord/io/bag_recording.h"
#include "concord/io/dimacs.h"
#include "concord/io/flat_yaml.h"
#include "concord/io/g2o.h"
#include "concord/io/json.h"
#include "concord/io/pcd.h"
#include "concord/io/ply.h"
#include "concord/io/scan_io.h"
#include "concord/io/sequence.h"
#include "concord/io/trajectory.h"
#include "concord/pose_graph/loop_invariant.h"
#include "concord/pose_graph/pose_graph.h"
#include "concord/registration/correspondence_io.h"
#include "support/ros_bag_writer.h"
#include "support/test_support.h"

namespace concord::io {
namespace {

namespace fs = std::filesystem;

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

// Replacements for one number: each is something a real file has held or a hostile one could.
const std::vector<std::string>& nasty_tokens() {
  static const std::vector<std::string> tokens{
      "nan",   "NaN", "inf",  "-inf",       "1e309",       "-1e309", "-1",
      "0",     "-0",  "1e18", "abc",        "99999999999", "",       "0x1p3",
      "1.5.2", "+",   "--1",  "4294967296", "-2147483649", "1e-320", "18446744073709551617",
      "3,4",   "\"",  "#"};
  return tokens;
}

// Byte ranges of the whitespace/comma-separated tokens of the text.
std::vector<std::pair<std::size_t, std::size_t>> tokens_of(const std::string& text) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::size_t i = 0;
  const auto separator = [](char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ',';
  };
  while (i < text.size()) {
    while (i < text.size() && separator(text[i])) ++i;
    const std::size_t begin = i;
    while (i < text.size() && !separator(text[i])) ++i;
    if (i > begin) out.emplace_back(begin, i - begin);
  }
  return out;
}

// Line start offsets (each line up to and including its '\n').
std::vector<std::size_t> line_starts(const std::string& text) {
  std::vector<std::size_t> out{0};
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n' && i + 1 < text.size()) out.push_back(i + 1);
  }
  return out;
}

// One to three mutations of `bytes`. Token and line edits only look at the first `text_prefix`
// bytes (a binary file's header; the whole file for text).
std::string mutate(std::string bytes, std::size_t text_prefix, std::mt19937_64& rng) {
  const auto pick = [&rng](std::size_t n) {
    return static_cast<std::size_t>(std::uniform_int_distribution<std::size_t>(0, n - 1)(rng));
  };
  const std::size_t edits = 1 + pick(3);
  for (std::size_t e = 0; e < edits && !bytes.empty(); ++e) {
    const std::string text = bytes.substr(0, std::min(text_prefix, bytes.size()));
    switch (pick(7)) {
      case 0:  // a byte flipped
        bytes[pick(bytes.size())] = static_cast<char>(pick(256));
        break;
      case 1:  // truncated
        bytes.resize(pick(bytes.size()));
        break;
      case 2:
      case 3: {  // a number replaced (twice as likely: what most parsers must check)
        const auto tokens = tokens_of(text);
        if (tokens.empty()) break;
        const auto [begin, length] = tokens[pick(tokens.size())];
        bytes.replace(begin, length, nasty_tokens()[pick(nasty_tokens().size())]);
        break;
      }
      case 4: {  // a line dropped
        const auto starts = line_starts(text);
        const std::size_t l = pick(starts.size());
        const std::size_t end = l + 1 < starts.size() ? starts[l + 1] : text.size();
        bytes.erase(starts[l], end - starts[l]);
        break;
      }
      case 5: {  // a line repeated
        const auto starts = line_starts(text);
        const std::size_t l = pick(starts.size());
        const std::size_t end = l + 1 < starts.size() ? starts[l + 1] : text.size();
        bytes.insert(starts[l], bytes.substr(starts[l], end - starts[l]));
        break;
      }
      default: {  // stray bytes
        static const std::string stray("\0\n\r,\t#\xff\x80 -e.", 13);
        const std::size_t n = 1 + pick(4);
        std::string insert;
        for (std::size_t k = 0; k < n; ++k) insert += stray[pick(stray.size())];
        bytes.insert(pick(bytes.size() + 1), insert);
        break;
      }
    }
  }
  return bytes;
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

bool finite(const std::vector<Eigen::Vector3d>& points) {
  for (const Eigen::Vector3d& p : points) {
    if (!finite(p)) return false;
  }
  return true;
}

bool finite(const PointCloud& cloud) {
  if (!finite(cloud.points)) return false;
  for (const double v : cloud.intensity) {
    if (!std::isfinite(v)) return false;
  }
  for (const double v : cloud.doppler) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

bool finite(const Trajectory& trajectory) {
  for (const StampedPose& p : trajectory) {
    if (!std::isfinite(p.time) || !p.T_world_sensor.matrix().allFinite()) return false;
  }
  return true;
}

struct Outcome {
  bool ok = false;
  bool values_finite = true;
  std::string message;
};

// Mutates `seed` `cases` times, writes each to `path` and checks what `read` makes of it.
void fuzz(const std::string& seed, std::size_t text_prefix, const std::string& path, int cases,
          std::uint64_t rng_seed, const std::function<Outcome()>& read) {
  ASSERT_FALSE(seed.empty());
  write_bytes(path, seed);
  const Outcome original = read();
  ASSERT_TRUE(original.ok) << "the unmutated seed must read: " << original.message;
  ASSERT_TRUE(original.values_finite);
  std::mt19937_64 rng(rng_seed);
  int accepted = 0;
  for (int c = 0; c < cases; ++c) {
    const std::string bytes = mutate(seed, text_prefix, rng);
    write_bytes(path, bytes);
    const Outcome outcome = read();
    // A failing case is kept next to the seed, to be read again by hand.
    const std::string kept = path + ".case" + std::to_string(c);
    if (outcome.ok) {
      ++accepted;
      if (!outcome.values_finite) write_bytes(kept, bytes);
      EXPECT_TRUE(outcome.values_finite) << kept << ": accepted with non-finite values";
    } else if (outcome.message.find(fs::path(path).filename().string()) == std::string::npos) {
      write_bytes(kept, bytes);
      ADD_FAILURE() << kept << ": the error does not name the file: " << outcome.message;
    }
  }
  // A reader that accepts every mutation is not checking anything.
  EXPECT_LT(accepted, cases) << "every mutation was accepted";
  fs::remove(path);
}

template <class T>
Outcome outcome_of(const Result<T>& result, bool values_finite) {
  return {result.ok(), values_finite, result.ok() ? "" : result.status().message()};
}

// Per process, so that two runs of the suite on one machine do not share files.
std::string temp(const std::string& name) {
  return (fs::temp_directory_path() / ("concord_fuzz_" + std::to_string(getpid()) + "_" + name))
      .string();
}

// 300 mutations per seed in the suite; CONCORD_FUZZ_CASES=N runs a deeper search by hand.
const int kCases = [] {
  const char* env = std::getenv("CONCORD_FUZZ_CASES");
  return env && std::atoi(env) > 0 ? std::atoi(env) : 300;
}();

std::size_t header_end(const std::string& bytes, const std::string& marker) {
  const std::size_t at = bytes.find(marker);
  return at == std::string::npos ? bytes.size() : bytes.find('\n', at) + 1;
}

TEST(ReaderFuzz, PcdAscii) {
  const std::string path = temp("ascii.pcd");
  fuzz(read_bytes(test::shared_data("pcl_clouds/bun4.pcd")), SIZE_MAX, path, kCases, 1, [&] {
    const Result<PointCloud> r = read_pcd(path);
    return outcome_of(r, !r.ok() || finite(*r));
  });
}

TEST(ReaderFuzz, PcdBinary) {
  PointCloud cloud;
  for (int i = 0; i < 40; ++i) {
    cloud.points.emplace_back(0.1 * i, 2.0 - 0.05 * i, 0.3);
    cloud.intensity.push_back(i);
    cloud.doppler.push_back(-0.5 * i);
  }
  const std::string path = temp("binary.pcd");
  ASSERT_TRUE(write_pcd(cloud, path).ok());
  const std::string seed = read_bytes(path);
  fuzz(seed, header_end(seed, "DATA"), path, kCases, 2, [&] {
    const Result<PointCloud> r = read_pcd(path);
    return outcome_of(r, !r.ok() || finite(*r));
  });
}

TEST(ReaderFuzz, PcdBinaryCompressed) {
  const std::string seed = read_bytes(test::shared_data("pcl_clouds/milk.pcd"));
  const std::string path = temp("compressed.pcd");
  PcdReadOptions options;
  options.drop_non_finite = true;  // the seed is an organised cloud with NaN points
  fuzz(seed, header_end(seed, "DATA"), path, kCases, 3, [&] {
    const Result<PointCloud> r = read_pcd(path, options);
    return outcome_of(r, !r.ok() || finite(*r));
  });
}

TEST(ReaderFuzz, Ply) {
  const std::string path = temp("cube.ply");
  const std::string seed =
      read_bytes(test::shared_data("bunny_registration/test/teaser/data/cube.ply"));
  fuzz(seed, header_end(seed, "end_header"), path, kCases, 4, [&] {
    const Result<std::vector<Eigen::Vector3d>> r = read_ply_vertices(path);
    return outcome_of(r, !r.ok() || finite(*r));
  });
  // binary_little_endian, float32 x y z and a double the reader skips.
  std::string binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 20\nproperty float x\n"
      "property float y\nproperty float z\nproperty double quality\nend_header\n";
  const std::size_t header = binary.size();
  for (int i = 0; i < 20; ++i) {
    const float xyz[3] = {0.5f * static_cast<float>(i), 1.0f, -0.25f * static_cast<float>(i)};
    const double quality = i;
    binary.append(reinterpret_cast<const char*>(xyz), sizeof(xyz));
    binary.append(reinterpret_cast<const char*>(&quality), sizeof(quality));
  }
  const std::string binary_path = temp("binary.ply");
  fuzz(binary, header, binary_path, kCases, 40, [&] {
    const Result<std::vector<Eigen::Vector3d>> r = read_ply_vertices(binary_path);
    return outcome_of(r, !r.ok() || finite(*r));
  });
}

TEST(ReaderFuzz, BinScan) {
  PointCloud cloud;
  for (int i = 0; i < 30; ++i) {
    cloud.points.emplace_back(1.0 + i, 0.5 * i, -0.2);
    cloud.doppler.push_back(0.1 * i);
    cloud.intensity.push_back(2.0 * i);
  }
  const std::vector<std::string> fields{"x", "y", "z", "doppler", "intensity"};
  const std::string path = temp("scan.bin");
  ASSERT_TRUE(write_bin_scan(cloud, path, fields).ok());
  fuzz(read_bytes(path), 0, path, kCases, 5, [&] {
    const Result<PointCloud> r = read_bin_scan(path, fields);
    return outcome_of(r, !r.ok() || finite(*r));
  });
}

// A bag of four radar scans, their trigger topic and a ground-truth topic, read as a recording:
// uncompressed, and with its chunk in bz2 and in lz4.
TEST(ReaderFuzz, RosBag) {
  std::vector<test::TestMessage> messages;
  for (std::uint32_t i = 0; i < 4; ++i) {
    const float s = static_cast<float>(i);
    messages.push_back(
        {1, 60, i,
         test::radar_cloud(test::ros_header(20 + i, 0, 0),
                           {{5.0f + s, 1.0f, 0.2f, -1.0f}, {7.0f, s, -0.5f, 0.3f}})});
    messages.push_back({2, 60, i, test::ros_header(20 + i, 100, 100000000u * i)});
    messages.push_back(
        {3, 60, i, test::ros_header(i, 100, 100000000u * i) + test::ros_pose(s, 0, 0, 0, 0, 0, 1)});
  }
  const std::string bag = test::make_bag({{1, "/radar", "sensor_msgs/PointCloud2"},
                                          {2, "/trigger", "std_msgs/Header"},
                                          {3, "/gt", "geometry_msgs/PoseStamped"}},
                                         messages);
  BagRecordingOptions options;
  options.trigger_topic = "/trigger";
  options.groundtruth_topic = "/gt";
  const std::string path = temp("recording.bag");
  const auto read = [&] {
    const Result<BagRecording> r = read_bag_recording(path, options);
    bool ok = true;
    if (r.ok()) {
      for (const PointCloud& scan : r->scans) ok = ok && finite(scan);
      ok = ok && finite(r->groundtruth);
      for (const double t : r->times) ok = ok && std::isfinite(t);
    }
    return outcome_of(r, ok);
  };
  fuzz(bag, 0, path, kCases, 23, read);
  // The same with its chunk compressed (by the Debian tools): the decompressors' turn.
  std::uint64_t rng_seed = 24;
  for (const auto& [compression, command] :
       {std::pair{"bz2", "bzip2 -c -9"}, std::pair{"lz4", "lz4 -c -q -B4 -BD -BX"}}) {
    const std::string compressed = test::recompress_bag(
        bag, compression,
        [&](const std::string& chunk) { return test::encode_with(command, chunk); });
    fuzz(compressed, 0, path, kCases, rng_seed++, read);
  }
}

// The first lines of the real TI recording's table.
std::string recording_head(std::size_t lines) {
  std::istringstream in(read_bytes(test::shared_data("radar_real/rio_ti_mmwave/radar_scans.csv")));
  std::string out, line;
  for (std::size_t i = 0; i < lines && std::getline(in, line); ++i) out += line + "\n";
  return out;
}

TEST(ReaderFuzz, CsvRecording) {
  const std::string path = temp("recording.csv");
  CsvRecordingColumns columns;
  columns.scan_column = "scan_idx";
  columns.join_column = "header_seq";
  fuzz(recording_head(120), SIZE_MAX, path, kCases, 6, [&] {
    const Result<CsvRecording> r = read_csv_recording(path, columns);
    bool ok = true;
    if (r.ok()) {
      for (const PointCloud& scan : r->scans) ok = ok && finite(scan);
    }
    return outcome_of(r, ok);
  });
}

TEST(ReaderFuzz, CsvTimes) {
  const std::string path = temp("triggers.csv");
  std::istringstream in(
      read_bytes(test::shared_data("radar_real/rio_ti_mmwave/radar_triggers.csv")));
  std::string seed, line;
  for (int i = 0; i < 60 && std::getline(in, line); ++i) seed += line + "\n";
  fuzz(seed, SIZE_MAX, path, kCases, 7, [&] {
    const Result<std::map<std::string, double>> r =
        read_csv_times(path, "header_seq", {"header_stamp_sec", "header_stamp_nsec"});
    bool ok = true;
    if (r.ok()) {
      for (const auto& [key, time] : *r) ok = ok && std::isfinite(time);
    }
    return outcome_of(r, ok);
  });
}

Trajectory circle(std::size_t n) {
  Trajectory out;
  for (std::size_t i = 0; i < n; ++i) {
    StampedPose p;
    p.time = 0.1 * static_cast<double>(i);
    const double a = 0.05 * static_cast<double>(i);
    p.T_world_sensor.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    p.T_world_sensor.translation() = Eigen::Vector3d(10.0 * std::sin(a), 10.0 * std::cos(a), 0.1);
    out.push_back(p);
  }
  return out;
}

TEST(ReaderFuzz, TumKittiAndTimes) {
  const std::string tum = temp("trajectory.tum");
  const std::string kitti = temp("trajectory.kitti");
  const std::string times = temp("times.txt");
  ASSERT_TRUE(write_tum(circle(25), tum).ok());
  ASSERT_TRUE(write_kitti(circle(25), kitti).ok());
  std::vector<double> stamps;
  for (const StampedPose& p : circle(25)) stamps.push_back(p.time);
  ASSERT_TRUE(write_times(stamps, times).ok());
  fuzz(read_bytes(tum), SIZE_MAX, tum, kCases, 8, [&] {
    const Result<Trajectory> r = read_tum(tum);
    return outcome_of(r, !r.ok() || finite(*r));
  });
  fuzz(read_bytes(kitti), SIZE_MAX, kitti, kCases, 9, [&] {
    const Result<Trajectory> r = read_kitti(kitti);
    return outcome_of(r, !r.ok() || finite(*r));
  });
  fuzz(read_bytes(times), SIZE_MAX, times, kCases, 10, [&] {
    const Result<std::vector<double>> r = read_times(times);
    bool ok = true;
    if (r.ok()) {
      for (const double t : *r) ok = ok && std::isfinite(t);
    }
    return outcome_of(r, ok);
  });
}

bool finite(const PoseGraphData& graph) {
  for (const auto& [id, pose] : graph.vertices) {
    if (!pose.matrix().allFinite()) return false;
  }
  for (const PoseGraphEdge& e : graph.edges) {
    if (!e.measurement.matrix().allFinite() || !e.information.allFinite()) return false;
  }
  return true;
}

// What a graph that reads goes on to: the pose graph (ids, odometry chains, initial guess) and
// the loop invariant's scores. Damage must end in an error or finite-or-infinite scores, never
// a crash or NaN.
bool scores_well(const PoseGraphData& data) {
  const Result<pose_graph::PoseGraph> graph = pose_graph::make_pose_graph(data);
  if (!graph.ok()) return true;
  const Result<pose_graph::LoopClosureInvariant> invariant =
      pose_graph::LoopClosureInvariant::create(*graph, 16.0);
  if (!invariant.ok()) return true;
  const std::size_t n = std::min<std::size_t>(invariant->size(), 20);
  for (std::size_t a = 0; a < n; ++a) {
    if (std::isnan(invariant->closure_score(a))) return false;
    for (std::size_t b = a + 1; b < n; ++b) {
      if (std::isnan(invariant->score(a, b))) return false;
    }
  }
  return true;
}

TEST(ReaderFuzz, PoseGraphs) {
  // g2o 3D, g2o 2D, TORO 2D, and two robots keyed by GTSAM symbols with a FIX line.
  std::vector<std::pair<std::string, std::string>> seeds{
      {read_bytes(test::shared_data("pose_graphs/pose3example.txt")), "pose3.g2o"},
      {read_bytes(test::shared_data("pose_graphs/pose2example.txt")), "pose2.g2o"},
      {read_bytes(test::shared_data("pose_graphs/w100.graph")), "w100.graph"}};
  std::ostringstream robots;
  const long long a = 97LL << 56, b = 98LL << 56;
  for (const long long r : {a, b}) {
    for (int k = 0; k < 4; ++k) robots << "VERTEX_SE2 " << r + k << " " << k << " 0 0\n";
    for (int k = 0; k < 3; ++k) {
      robots << "EDGE_SE2 " << r + k << " " << r + k + 1 << " 1 0 0 1 0 0 1 0 1\n";
    }
  }
  robots << "EDGE_SE2 " << a << " " << b << " 0 0 0 1 0 0 1 0 1\n"
         << "EDGE_SE2 " << a + 3 << " " << b + 3 << " 0 0 0 1 0 0 1 0 1\n"
         << "EDGE_SE2 " << b + 2 << " " << a + 1 << " -1 0 0 1 0 0 1 0 1\nFIX " << a << "\n";
  seeds.emplace_back(robots.str(), "robots.g2o");
  std::uint64_t rng_seed = 11;
  for (const auto& [seed, name] : seeds) {
    SCOPED_TRACE(name);
    const std::string path = temp(name);
    fuzz(seed, SIZE_MAX, path, kCases, rng_seed++, [&] {
      const Result<PoseGraphData> r = read_pose_graph(path);
      return outcome_of(r, !r.ok() || (finite(*r) && scores_well(*r)));
    });
  }
}

TEST(ReaderFuzz, Dimacs) {
  const std::string path = temp("graph.clq");
  fuzz(read_bytes(test::shared_data("dimacs/johnson8-2-4.clq")), SIZE_MAX, path, kCases, 20,
       [&] { return outcome_of(read_dimacs(path), true); });
}

TEST(ReaderFuzz, SequenceMeta) {
  const std::string path = temp("meta.yaml");
  ASSERT_TRUE(write_sequence_meta(SequenceMeta{}, path).ok());
  fuzz(read_bytes(path), SIZE_MAX, path, kCases, 21, [&] {
    const Result<SequenceMeta> r = read_sequence_meta(path);
    bool ok = true;
    if (r.ok()) {
      ok = std::isfinite(r->rate_hz) && std::isfinite(r->sigma_range_m) &&
           std::isfinite(r->sigma_azimuth_deg) && std::isfinite(r->sigma_elevation_deg) &&
           std::isfinite(r->max_range_m) && r->T_base_sensor.matrix().allFinite();
    }
    return outcome_of(r, ok);
  });
}

TEST(ReaderFuzz, Correspondences) {
  // Rows of 8 numbers: source, target, isotropic standard deviations.
  std::string seed = "# xs ys zs xt yt zt sigma_s sigma_t\n";
  for (int i = 0; i < 30; ++i) {
    seed += std::to_string(0.1 * i) + " " + std::to_string(1.0 - 0.02 * i) + " 0.5 " +
            std::to_string(0.1 * i + 1.0) + " " + std::to_string(1.2 - 0.02 * i) +
            " 0.4 0.01 0.02\n";
  }
  const std::string path = temp("matches.txt");
  fuzz(seed, SIZE_MAX, path, kCases, 22, [&] {
    const Result<CorrespondenceSet> r = registration::read_correspondences(path);
    bool ok = true;
    if (r.ok()) {
      for (std::size_t i = 0; i < r->size(); ++i) {
        ok = ok && finite(r->source[i]) && finite(r->target[i]);
      }
      for (const Eigen::Matrix3d& c : r->source_covariance) ok = ok && c.allFinite();
      for (const Eigen::Matrix3d& c : r->target_covariance) ok = ok && c.allFinite();
    }
    return outcome_of(r, ok);
  });
}

bool finite_numbers(const Json& j) {
  if (j.is_number()) return std::isfinite(j.as_number());
  for (const Json& v : j.as_array()) {
    if (!finite_numbers(v)) return false;
  }
  for (const auto& [key, v] : j.as_object()) {
    if (!finite_numbers(v)) return false;
  }
  return true;
}

// The JSON parser (scenario files, every --json output read back by tests and scripts) has no
// file to name: it must parse to finite numbers and a document that dumps and re-parses to
// itself, or give an error.
TEST(ReaderFuzz, Json) {
  Json seed = Json::object();
  seed["sequence"] = "sim:open_pit";
  seed["radar"]["clutter_rate"] = 0.2;
  seed["radar"]["trucks"] = 6;
  seed["lengths"] = Json::array_of(std::vector<double>{1, 10, 50, 100});
  seed["label"] = "a \"quoted\" \u00e9 name";
  seed["nested"]["deeper"]["flag"] = true;
  seed["nothing"] = nullptr;
  const std::string text = seed.dump(2);
  std::mt19937_64 rng(30);
  int rejected = 0;
  for (int c = 0; c < kCases; ++c) {
    const std::string bytes = mutate(text, SIZE_MAX, rng);
    std::string error;
    const std::optional<Json> parsed = Json::parse(bytes, &error);
    if (!parsed) {
      ++rejected;
      EXPECT_FALSE(error.empty()) << "case " << c << ": rejected without a message";
      continue;
    }
    EXPECT_TRUE(finite_numbers(*parsed)) << "case " << c << ": " << bytes;
    const std::optional<Json> again = Json::parse(parsed->dump());
    ASSERT_TRUE(again.has_value()) << "case " << c << ": its own dump does not parse: " << bytes;
    EXPECT_EQ(again->dump(), parsed->dump()) << "case " << c;
  }
  EXPECT_GT(rejected, 0);
}

}  // namespace
}  // namespace concord::io
