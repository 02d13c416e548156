// `concord import --csv FILE --scan-column COL --out DIR [--time-columns SEC[,NSEC]]
//  [--times-csv FILE --join COL] [--groundtruth TUM [--T-base-sensor 16 numbers]]
//  [sensor options] [--json]`: a recording exported as one CSV table (one row per detection)
// becomes a sequence folder that odometry and compare read.
// `concord import --bag FILE [--topic T] [--stamps header|record | --trigger-topic T]
//  [--groundtruth-topic T | --groundtruth TUM] --out DIR ...`: the same from a ROS 1 bag, and
//  `--scans-dir DIR [--times FILE | --times-from-names] [--bin-fields LIST]` from a folder of scan
//  files; `--bag FILE --list` lists a bag's topics.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli_common.h"
#include "concord/eval/trajectory_metrics.h"
#include "concord/io/bag_recording.h"
#include "concord/io/scan_io.h"
#include "concord/io/sequence.h"
#include "concord/io/time_order.h"
#include "concord/io/trajectory.h"
#include "concord/radar_gicp/doppler_sign.h"
#include "concord/radar_gicp/ego_velocity.h"
#include "odometry_runner.h"
#include "table.h"

namespace concord::cli {
namespace {

struct ImportArgs {
  std::string csv;
  std::string bag;
  std::string scan_column;
  std::vector<std::string> time_columns;
  std::string time_unit = "s";
  std::string times_csv;
  std::string join;
  std::string topic;              // bag: the PointCloud2 topic
  std::string stamps = "header";  // bag: header | record
  bool stamps_given = false;
  std::string trigger_topic;            // bag: scan times from its header stamps, joined on seq
  std::string groundtruth_topic;        // bag: stamped poses of the base
  std::string scans_dir;                // one scan per file
  std::string times_file;               // scans dir: one time per line (else from the file names)
  std::vector<std::string> bin_fields;  // scans dir: fields of .bin records (default KITTI's)
  bool times_from_names = false;        // scans dir: each file's stem is its time
  std::string out;
  io::SequenceMeta meta;
  std::vector<double> T_base_sensor;  // 16 numbers, row-major
  std::string groundtruth;            // TUM, poses of the base
  double groundtruth_max_gap_s = 0.2;
  bool trim_to_groundtruth = false;
  double doppler_scale = 1.0;  // every Doppler value times this (-1: the opposite sign)
  bool json = false;
  bool list = false;  // bag: list the topics instead of importing
};

// --T-base-sensor: 16 numbers (a row-major 4x4 whose last row is 0 0 0 1 and whose rotation is
// orthonormal within 1e-6), or 7 (x y z qx qy qz qw, TUM's order, as calibration files give it;
// the quaternion of norm 1 within 1%).
Result<Eigen::Isometry3d> base_sensor_transform(const std::vector<double>& v) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (const double x : v) {
    if (!std::isfinite(x)) return invalid_argument("--T-base-sensor: a non-finite number");
  }
  if (v.size() == 7) {
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (std::abs(q.norm() - 1.0) > 0.01) {
      return invalid_argument("--T-base-sensor: the quaternion qx qy qz qw has norm " +
                              fixed(q.norm(), 4) + ", not 1");
    }
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    return T;
  }
  if (v.size() != 16) {
    return invalid_argument(
        "--T-base-sensor needs 16 numbers (a row-major 4x4) or 7 (x y z qx qy qz qw), got " +
        std::to_string(v.size()));
  }
  const Eigen::Matrix4d m =
      Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(v.data());
  if (m.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    return invalid_argument("--T-base-sensor: the last row must be 0 0 0 1");
  }
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || R.determinant() < 0) {
    return invalid_argument("--T-base-sensor: the top-left 3x3 is not a rotation");
  }
  T.matrix() = m;
  return T;
}

// The ground truth at the scan times (interpolated), as poses of the sensor. With `trim`, scans
// outside the ground truth's span are dropped first (a motion-capture recording usually starts
// after the sensor and stops before it); the count dropped goes to `trimmed`.
// `gt` is named `name` in errors (the TUM file, or the bag's topic).
Result<io::Trajectory> groundtruth_at_scans(const ImportArgs& args, const io::Trajectory& gt,
                                            const std::string& name, std::vector<double>& times,
                                            std::vector<PointCloud>& scans, std::size_t* trimmed) {
  if (gt.empty()) return invalid_input(name + ": no pose");
  *trimmed = 0;
  if (args.trim_to_groundtruth) {
    std::vector<double> kept_times;
    std::vector<PointCloud> kept_scans;
    for (std::size_t i = 0; i < times.size(); ++i) {
      if (times[i] >= gt.front().time && times[i] <= gt.back().time) {
        kept_times.push_back(times[i]);
        kept_scans.push_back(std::move(scans[i]));
      }
    }
    *trimmed = times.size() - kept_times.size();
    if (kept_times.size() < 2) {
      return invalid_input(name +
                           ": its span holds fewer than 2 scans (are both on "
                           "the same clock?)");
    }
    times = std::move(kept_times);
    scans = std::move(kept_scans);
  }
  Result<io::Trajectory> at = eval::interpolate_poses(gt, times, args.groundtruth_max_gap_s);
  if (!at.ok()) {
    return Status(
        at.status().code(),
        name + ": " + at.status().message() +
            (args.trim_to_groundtruth ? "" : " (--trim-to-groundtruth drops such scans)"));
  }
  for (io::StampedPose& p : *at) p.T_world_sensor = p.T_world_sensor * args.meta.T_base_sensor;
  return at;
}

double time_unit_s(const ImportArgs& args) {
  if (args.time_unit == "ms") return 1e-3;
  if (args.time_unit == "us") return 1e-6;
  if (args.time_unit == "ns") return 1e-9;
  return 1.0;
}

// One time per scan: from the scan table's own columns, from a second table joined on a key
// column, or (neither given) i / rate_hz.
Result<std::vector<double>> scan_times(const ImportArgs& args, const io::CsvRecording& recording,
                                       std::string* source) {
  if (!args.times_csv.empty()) {
    Result<std::map<std::string, double>> table =
        io::read_csv_times(args.times_csv, args.join, args.time_columns, time_unit_s(args));
    if (!table.ok()) return table.status();
    std::vector<double> times;
    for (std::size_t i = 0; i < recording.scans.size(); ++i) {
      const auto it = table->find(recording.join_keys[i]);
      if (it == table->end()) {
        return invalid_input(args.times_csv + ": no row with " + args.join + " = '" +
                             recording.join_keys[i] + "' (scan " + std::to_string(i) + " of " +
                             args.csv + ")");
      }
      times.push_back(it->second);
    }
    *source = args.times_csv + " joined on " + args.join;
    return times;
  }
  if (!args.time_columns.empty()) {
    *source = args.csv + " columns";
    return recording.times;
  }
  std::vector<double> times;
  for (std::size_t i = 0; i < recording.scans.size(); ++i) {
    times.push_back(static_cast<double>(i) / args.meta.rate_hz);
  }
  *source = "the rate (" + fixed(args.meta.rate_hz, 1) + " Hz)";
  return times;
}

// What either source gives: the scans in time order, their times and (from a bag's topic) a
// ground truth of the base.
struct LoadedRecording {
  std::vector<PointCloud> scans;
  std::vector<double> times;
  std::string time_source;
  io::Trajectory groundtruth;  // empty unless --groundtruth-topic
  std::size_t dropped_non_finite = 0;
};

Result<LoadedRecording> load_csv(const ImportArgs& args) {
  if (args.scan_column.empty()) {
    return invalid_argument("--csv needs --scan-column (the column naming each row's scan)");
  }
  // With a times table the scan table's time columns are not read; its join column is.
  io::CsvRecordingColumns columns;
  columns.scan_column = args.scan_column;
  if (args.times_csv.empty()) columns.time_columns = args.time_columns;
  columns.join_column = args.join;
  columns.time_unit_s = time_unit_s(args);
  Result<io::CsvRecording> recording = io::read_csv_recording(args.csv, columns);
  if (!recording.ok()) return recording.status();
  if (recording->scans.empty()) {
    return invalid_input(args.csv + ": no detection rows after the header");
  }
  LoadedRecording out;
  Result<std::vector<double>> times = scan_times(args, *recording, &out.time_source);
  if (!times.ok()) return times.status();
  for (std::size_t i = 1; i < times->size(); ++i) {
    if (!((*times)[i] > (*times)[i - 1])) {
      return invalid_input(args.csv + ": scan " + std::to_string(i) + " ('" +
                           recording->scan_keys[i] + "') at " + fixed((*times)[i], 6) +
                           " s is not after scan " + std::to_string(i - 1) + " ('" +
                           recording->scan_keys[i - 1] + "') at " + fixed((*times)[i - 1], 6) +
                           " s (times must increase strictly; from " + out.time_source + ")");
    }
  }
  if (args.time_columns.empty() && args.times_csv.empty()) {
    report_warning("no --time-columns or --times-csv: scan i is given the time i / rate_hz");
  }
  out.scans = std::move(recording->scans);
  out.times = std::move(*times);
  return out;
}

Result<LoadedRecording> load_bag(const ImportArgs& args) {
  io::BagRecordingOptions options;
  options.scan_topic = args.topic;
  options.stamps = args.stamps == "record" ? io::BagStamps::kRecord : io::BagStamps::kHeader;
  options.trigger_topic = args.trigger_topic;
  options.groundtruth_topic = args.groundtruth_topic;
  Result<io::BagRecording> bag = io::read_bag_recording(args.bag, options);
  if (!bag.ok()) return bag.status();
  LoadedRecording out;
  out.scans = std::move(bag->scans);
  out.times = std::move(bag->times);
  out.time_source = bag->time_source;
  out.groundtruth = std::move(bag->groundtruth);
  out.dropped_non_finite = bag->dropped_non_finite;
  return out;
}

// --scans-dir: one scan per file (.pcd, .bin or .csv, one kind), timed by --times (one line per
// file, in name order: zero-padded names as KITTI's), by the file names themselves
// (--times-from-names: each stem a number in --time-unit, "1632233878.936484.pcd"; not by default,
// since zero-padded frame numbers are numbers too), or else i / rate.
Result<LoadedRecording> load_scans_dir(const ImportArgs& args) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(args.scans_dir, ec)) {
    return io_error(args.scans_dir + ": not a directory");
  }
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(args.scans_dir, ec)) {
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || e.path().filename().string().front() == '.') continue;
    if (ext == ".pcd" || ext == ".bin" || ext == ".csv") files.push_back(e.path());
  }
  if (ec) return io_error(args.scans_dir + ": " + ec.message());
  if (files.empty()) return invalid_input(args.scans_dir + ": no .pcd, .bin or .csv file");
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    if (f.extension() != files.front().extension()) {
      return invalid_input(args.scans_dir + ": both " + files.front().extension().string() +
                           " and " + f.extension().string() + " scans (" +
                           files.front().filename().string() + ", " + f.filename().string() +
                           "; one kind per folder)");
    }
  }

  LoadedRecording out;
  std::vector<double> times;
  if (!args.times_file.empty()) {
    Result<std::vector<double>> read = io::read_times(args.times_file);
    if (!read.ok()) return read.status();
    if (read->size() != files.size()) {
      return invalid_input(args.times_file + ": " + std::to_string(read->size()) +
                           " times for the " + std::to_string(files.size()) + " scans of " +
                           args.scans_dir);
    }
    times = std::move(*read);
    out.time_source = args.times_file;
  } else if (args.times_from_names) {
    for (const fs::path& f : files) {
      double t = 0.0;
      if (!parse_number(f.stem().string(), &t) || !std::isfinite(t)) {
        return invalid_input(f.string() + ": the name is not a time (--times-from-names)");
      }
      times.push_back(t * time_unit_s(args));
    }
    // Names are times: their order is the times' ("9.5" sorts after "10.0" as text).
    const io::TimeOrder by_time = io::order_by_time(times);
    if (by_time.tie) {
      return invalid_input(args.scans_dir + ": " + files[by_time.tie->first].filename().string() +
                           " and " + files[by_time.tie->second].filename().string() +
                           " name the same time");
    }
    std::vector<fs::path> sorted_files;
    std::vector<double> sorted_times;
    for (const std::size_t i : by_time.order) {
      sorted_files.push_back(files[i]);
      sorted_times.push_back(times[i]);
    }
    files = std::move(sorted_files);
    times = std::move(sorted_times);
    out.time_source = "the file names (" + args.time_unit + ")";
  } else {
    for (std::size_t i = 0; i < files.size(); ++i) {
      times.push_back(static_cast<double>(i) / args.meta.rate_hz);
    }
    out.time_source = "the rate (" + fixed(args.meta.rate_hz, 1) + " Hz)";
    report_warning("no --times or --times-from-names: scan i is given the time i / rate_hz");
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    Result<PointCloud> cloud = read_cloud_file(files[i].string(), true, args.bin_fields);
    if (!cloud.ok()) return cloud.status();
    out.scans.push_back(std::move(*cloud));
  }
  out.times = std::move(times);
  return out;
}

// Options of another source are refused by name rather than ignored.
Status check_source_options(const ImportArgs& args) {
  const int sources = !args.csv.empty() + !args.bag.empty() + !args.scans_dir.empty();
  if (sources != 1) {
    return invalid_argument("give one recording: --csv FILE, --bag FILE or --scans-dir DIR");
  }
  const std::string source = !args.csv.empty()   ? "--csv"
                             : !args.bag.empty() ? "--bag"
                                                 : "--scans-dir";
  struct Use {
    bool given;
    const char* option;
    std::initializer_list<const char*> sources;
  };
  for (const Use& u : {Use{!args.scan_column.empty(), "--scan-column", {"--csv"}},
                       Use{!args.time_columns.empty(), "--time-columns", {"--csv"}},
                       Use{!args.times_csv.empty(), "--times-csv", {"--csv"}},
                       Use{!args.join.empty(), "--join", {"--csv"}},
                       Use{args.time_unit != "s", "--time-unit", {"--csv", "--scans-dir"}},
                       Use{!args.topic.empty(), "--topic", {"--bag"}},
                       Use{args.stamps_given, "--stamps", {"--bag"}},
                       Use{!args.trigger_topic.empty(), "--trigger-topic", {"--bag"}},
                       Use{!args.groundtruth_topic.empty(), "--groundtruth-topic", {"--bag"}},
                       Use{!args.times_file.empty(), "--times", {"--scans-dir"}},
                       Use{!args.bin_fields.empty(), "--bin-fields", {"--scans-dir"}},
                       Use{args.times_from_names, "--times-from-names", {"--scans-dir"}}}) {
    if (!u.given) continue;
    bool belongs = false;
    for (const char* s : u.sources) belongs = belongs || source == s;
    if (!belongs) {
      std::string owners;
      for (const char* s : u.sources) owners += std::string(owners.empty() ? "" : " or ") + s;
      return invalid_argument(std::string(u.option) + " is for " + owners + ", not " + source);
    }
  }
  if (!args.bag.empty()) {
    if (args.stamps_given && !args.trigger_topic.empty()) {
      return invalid_argument(
          "--stamps and --trigger-topic are two ways to time the scans: give one");
    }
    if (!args.groundtruth.empty() && !args.groundtruth_topic.empty()) {
      return invalid_argument("--groundtruth and --groundtruth-topic: give one ground truth");
    }
  }
  if (!args.csv.empty()) {
    if (args.times_csv.empty() != args.join.empty()) {
      return invalid_argument("--times-csv and --join go together (the column both tables share)");
    }
    if (!args.times_csv.empty() && args.time_columns.empty()) {
      return invalid_argument("--times-csv needs --time-columns (the time columns of that table)");
    }
    if (args.time_unit != "s" && args.time_columns.size() != 1) {
      return invalid_argument(
          "--time-unit applies to a single time column (two are seconds and "
          "nanoseconds)");
    }
  }
  if (!args.scans_dir.empty()) {
    if (!args.times_file.empty() && args.times_from_names) {
      return invalid_argument(
          "--times and --times-from-names are two ways to time the scans: give one");
    }
    if (args.time_unit != "s" && !args.times_from_names) {
      return invalid_argument(
          "--time-unit applies to times in the file names (--times-from-names)");
    }
  }
  return ok_status();
}

// `--list`: the bag's topics, and for each what import can do with it.
int list_bag(const ImportArgs& args) {
  Result<std::vector<io::BagTopicSummary>> topics = io::summarize_bag(args.bag);
  if (!topics.ok()) return report_error(topics.status());
  const auto stamps = [](const io::BagTopicSummary& t) -> std::string {
    if (!t.has_header) return "-";
    if (t.zero_stamps == 0) return "set";
    if (t.zero_stamps == t.messages) return "all 0";
    return std::to_string(t.zero_stamps) + " are 0";
  };
  const auto use = [](const io::BagTopicSummary& t) -> std::string {
    if (t.point_cloud) return "--topic (scans)";
    if (t.stamped_pose) return "--groundtruth-topic";
    std::string out;
    for (const std::string& cloud : t.trigger_for) {
      out += (out.empty() ? "--trigger-topic (of " : ", ") + cloud;
    }
    return out.empty() ? out : out + ")";
  };
  if (args.json) {
    io::Json list = io::Json::array();
    for (const io::BagTopicSummary& t : *topics) {
      io::Json j = io::Json::object();
      j["topic"] = t.topic;
      j["type"] = t.type;
      j["messages"] = t.messages;
      j["first_record_s"] = t.first_record_s;
      j["last_record_s"] = t.last_record_s;
      j["has_header"] = t.has_header;
      j["zero_stamps"] = t.zero_stamps;
      if (t.point_cloud) {
        j["min_points"] = t.min_points;
        j["max_points"] = t.max_points;
        j["doppler"] = t.doppler;
        j["intensity"] = t.intensity;
      }
      io::Json triggers = io::Json::array();
      for (const std::string& cloud : t.trigger_for) triggers.push_back(cloud);
      j["trigger_for"] = std::move(triggers);
      j["use"] = use(t);
      list.push_back(std::move(j));
    }
    io::Json out = io::Json::object();
    out["bag"] = args.bag;
    out["topics"] = std::move(list);
    print_json(out);
    return kExitOk;
  }
  Table table({"topic", "type", "messages", "span s", "header stamps", "points", "Doppler", "use"});
  for (const io::BagTopicSummary& t : *topics) {
    table.add_row({t.topic, t.type, std::to_string(t.messages),
                   t.messages > 0 ? fixed(t.last_record_s - t.first_record_s, 2) : "-", stamps(t),
                   t.point_cloud && t.messages > 0
                       ? std::to_string(t.min_points) + ".." + std::to_string(t.max_points)
                       : "-",
                   t.point_cloud ? (t.doppler ? "yes" : "no") : "-", use(t)});
  }
  std::cout << args.bag << "\n" << table.to_string();
  return kExitOk;
}

int run_import(ImportArgs args) {
  if (args.list) {
    if (args.bag.empty()) return report_error("--list lists a bag's topics: it needs --bag");
    return list_bag(args);
  }
  if (args.out.empty()) return report_error("--out is required (the sequence folder to write)");
  if (Status s = check_source_options(args); !s.ok()) return report_error(s);
  if (!args.T_base_sensor.empty()) {
    Result<Eigen::Isometry3d> T = base_sensor_transform(args.T_base_sensor);
    if (!T.ok()) return report_error(T.status());
    args.meta.T_base_sensor = *T;
  }
  if (!(args.groundtruth_max_gap_s > 0.0)) {
    return report_error("--groundtruth-max-gap must be > 0");
  }
  if (!std::isfinite(args.doppler_scale) || args.doppler_scale == 0.0) {
    return report_error("--doppler-scale must be finite and not 0");
  }
  if (args.trim_to_groundtruth && args.groundtruth.empty() && args.groundtruth_topic.empty()) {
    return report_error("--trim-to-groundtruth needs --groundtruth or --groundtruth-topic");
  }
  if (Status s = args.meta.validate("import: "); !s.ok()) return report_error(s);

  Result<LoadedRecording> recording = !args.csv.empty()   ? load_csv(args)
                                      : !args.bag.empty() ? load_bag(args)
                                                          : load_scans_dir(args);
  if (!recording.ok()) return report_error(recording.status());
  if (recording->dropped_non_finite > 0) {
    report_warning(std::to_string(recording->dropped_non_finite) +
                   " points with a non-finite value dropped (NaN marks holes in organised clouds)");
  }
  std::vector<PointCloud>& scans = recording->scans;
  std::vector<double>* times = &recording->times;
  const std::string& time_source = recording->time_source;
  io::Trajectory groundtruth;
  std::size_t trimmed = 0;
  if (!args.groundtruth.empty() || !args.groundtruth_topic.empty()) {
    io::Trajectory base = std::move(recording->groundtruth);
    std::string name = args.bag + ": " + args.groundtruth_topic;
    if (!args.groundtruth.empty()) {
      Result<io::Trajectory> tum = io::read_tum(args.groundtruth);
      if (!tum.ok()) return report_error(tum.status());
      base = std::move(*tum);
      name = args.groundtruth;
    }
    Result<io::Trajectory> gt = groundtruth_at_scans(args, base, name, *times, scans, &trimmed);
    if (!gt.ok()) return report_error(gt.status());
    groundtruth = std::move(*gt);
    if (trimmed > 0) {
      report_warning(std::to_string(trimmed) + " scans outside the ground truth's time span " +
                     "dropped (--trim-to-groundtruth)");
    }
  }
  const bool doppler = scans.front().has_doppler();
  const bool intensity = scans.front().has_intensity();
  if (args.doppler_scale != 1.0) {
    if (!doppler) return report_error("--doppler-scale: the scans have no Doppler");
    for (PointCloud& scan : scans) {
      for (float& d : scan.doppler) d = static_cast<float>(d * args.doppler_scale);
    }
  }
  // What the Doppler alone says (no scan matching): how far the sensor went, and whether the
  // recording's sign is concord's (doppler_sign.h), told here where it can still be fixed.
  std::optional<radar_gicp::DopplerDistance> doppler_alone;
  if (doppler) {
    Result<radar_gicp::DopplerDistance> d =
        radar_gicp::doppler_distance(scans, *times, radar_gicp::EgoVelocityParams{});
    if (d.ok()) doppler_alone = std::move(*d);
  }
  std::ostringstream opposite_scale;
  opposite_scale << -args.doppler_scale;
  const std::optional<std::string> reversed_warning =
      doppler_alone ? doppler_sign_warning(doppler_alone->velocities,
                                           "import it with --doppler-scale " + opposite_scale.str())
                    : std::nullopt;
  if (reversed_warning) report_warning(*reversed_warning);
  args.meta.scan_format = "bin";
  args.meta.scan_fields = {"x", "y", "z"};
  if (doppler) args.meta.scan_fields.push_back("doppler");
  if (intensity) args.meta.scan_fields.push_back("intensity");
  if (Status s = io::write_sequence(args.out, args.meta, *times, scans, groundtruth, {}); !s.ok()) {
    return report_error(s);
  }

  std::size_t detections = 0, fewest = scans.front().size(), most = 0;
  for (const PointCloud& scan : scans) {
    detections += scan.size();
    fewest = std::min(fewest, scan.size());
    most = std::max(most, scan.size());
  }
  const double duration = times->back() - times->front();
  if (args.json) {
    io::Json out = io::Json::object();
    out["sequence"] = args.out;
    out["scans"] = scans.size();
    out["detections"] = detections;
    out["min_per_scan"] = fewest;
    out["max_per_scan"] = most;
    out["duration_s"] = duration;
    out["doppler"] = doppler;
    out["intensity"] = intensity;
    out["times"] = time_source;
    out["groundtruth"] = !groundtruth.empty();
    out["trimmed_scans"] = trimmed;
    out["dropped_non_finite"] = recording->dropped_non_finite;
    if (doppler_alone) out["doppler_distance_m"] = doppler_alone->distance_m;
    if (doppler) out["doppler_looks_reversed"] = reversed_warning.has_value();
    print_json(out);
    return kExitOk;
  }
  std::cout << "wrote " << args.out << ": " << scans.size() << " scans over " << fixed(duration, 2)
            << " s (times from " << time_source << "), " << detections << " detections, " << fewest
            << ".." << most << " per scan, " << (doppler ? "with" : "without") << " Doppler"
            << (groundtruth.empty() ? "" : ", with ground truth") << "\n";
  if (doppler_alone) std::cout << doppler_reference_line(*doppler_alone, scans.size()) << "\n";
  return kExitOk;
}

}  // namespace

void add_import_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "import",
      "Turn a recording (a ROS 1 bag, one CSV table, or a folder of scan files) into a sequence "
      "folder");
  auto args = std::make_shared<ImportArgs>();
  cmd->add_option("--csv", args->csv,
                  "CSV, header line naming the columns (x, y, z; doppler/velocity/v_r; "
                  "intensity/rcs), one row per detection");
  cmd->add_option("--scan-column", args->scan_column,
                  "CSV: column whose value names each row's scan (rows of one scan share it)");
  cmd->add_option("--bag", args->bag,
                  "ROS 1 bag (format 2.0; chunks none, lz4 or bz2): one scan per "
                  "sensor_msgs/PointCloud2 message");
  cmd->add_option("--scans-dir", args->scans_dir,
                  "Folder of one scan file each (.pcd, .bin or .csv), in name order");
  cmd->add_option("--times", args->times_file,
                  "Scans dir: one time per line (s), in the files' name order (without it: "
                  "--times-from-names, or i / rate)");
  cmd->add_option("--bin-fields", args->bin_fields,
                  "Scans dir: the fields of .bin records (default x,y,z,intensity: KITTI; "
                  "View-of-Delft radar: x,y,z,rcs,v_r,v_r_compensated,time)")
      ->delimiter(',');
  cmd->add_flag(
      "--times-from-names", args->times_from_names,
      "Scans dir: each file's name is its time (in --time-unit), e.g. 1632233878.9364.pcd");
  cmd->add_option("--topic", args->topic,
                  "Bag: the PointCloud2 topic (default: the bag's only one)");
  cmd->add_option("--stamps", args->stamps,
                  "Bag: scan times from the clouds' header stamps, or the bag's receive times")
      ->check(CLI::IsMember({"header", "record"}))
      ->each([args](const std::string&) { args->stamps_given = true; })
      ->capture_default_str();
  cmd->add_option("--trigger-topic", args->trigger_topic,
                  "Bag: scan times from this topic's header stamps, joined on header.seq");
  cmd->add_option("--groundtruth-topic", args->groundtruth_topic,
                  "Bag: ground truth of the base from this topic (PoseStamped, "
                  "PoseWithCovarianceStamped, TransformStamped or Odometry), interpolated to "
                  "the scan times");
  cmd->add_option("--out", args->out, "Sequence folder to write (required unless --list)");
  cmd->add_flag("--list", args->list,
                "Bag: list its topics (type, messages, header stamps, points per cloud, what "
                "import can use each for) and write nothing");
  cmd->add_option("--time-columns", args->time_columns,
                  "Time of each scan: one column of seconds, or seconds,nanoseconds (of the "
                  "--times-csv table when given)")
      ->delimiter(',')
      ->expected(1, 2);
  cmd->add_option("--time-unit", args->time_unit,
                  "Unit of a single time column, or of times in file names: s | ms | us | ns")
      ->check(CLI::IsMember({"s", "ms", "us", "ns"}))
      ->capture_default_str();
  cmd->add_option("--times-csv", args->times_csv,
                  "Second CSV holding the scan times (e.g. a trigger topic), joined on --join");
  cmd->add_option("--join", args->join, "Column both tables share, one value per scan");
  io::SequenceMeta& meta = args->meta;
  cmd->add_option("--sensor", meta.sensor_type, "radar4d | lidar")
      ->check(CLI::IsMember({"radar4d", "lidar"}))
      ->capture_default_str();
  cmd->add_option("--rate", meta.rate_hz, "Scan rate (Hz)")->capture_default_str();
  cmd->add_option("--sigma-range", meta.sigma_range_m, "Range noise (m)")->capture_default_str();
  cmd->add_option("--sigma-azimuth", meta.sigma_azimuth_deg, "Azimuth noise (deg)")
      ->capture_default_str();
  cmd->add_option("--sigma-elevation", meta.sigma_elevation_deg, "Elevation noise (deg)")
      ->capture_default_str();
  cmd->add_option("--max-range", meta.max_range_m, "Maximum range (m)")->capture_default_str();
  cmd->add_option("--fov-azimuth", meta.fov_azimuth_deg, "Azimuth field of view (deg)")
      ->capture_default_str();
  cmd->add_option("--fov-elevation", meta.fov_elevation_deg, "Elevation field of view (deg)")
      ->capture_default_str();
  cmd->add_option("--T-base-sensor", args->T_base_sensor,
                  "Sensor pose in the base frame the ground truth is of: 16 numbers (row-major "
                  "4x4) or 7 (x,y,z,qx,qy,qz,qw); default identity")
      ->delimiter(',');
  cmd->add_option("--groundtruth", args->groundtruth,
                  "TUM trajectory of the base, on the scans' clock: interpolated to the scan "
                  "times (position linear, rotation slerp)");
  cmd->add_option("--groundtruth-max-gap", args->groundtruth_max_gap_s,
                  "Interpolate only between ground-truth poses at most this far apart (s)")
      ->capture_default_str();
  cmd->add_flag("--trim-to-groundtruth", args->trim_to_groundtruth,
                "Drop the scans outside the ground truth's time span");
  cmd->add_option("--doppler-scale", args->doppler_scale,
                  "Multiply every Doppler value by this: -1 for a driver that reports approaching "
                  "targets as positive (concord: negative), or a unit conversion")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->callback([&action, args] { action = [args] { return run_import(*args); }; });
}

}  // namespace concord::cli
