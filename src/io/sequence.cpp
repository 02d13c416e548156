#include "concord/io/sequence.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "concord/io/flat_yaml.h"
#include "concord/io/pcd.h"
#include "concord/io/scan_io.h"

namespace concord::io {
namespace {

namespace fs = std::filesystem;

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const std::size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

Result<double> to_number(const std::string& text, const std::string& where) {
  double v = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size() || !std::isfinite(v)) {
    return invalid_input(where + "'" + text + "' is not a finite number");
  }
  return v;
}

std::string format(double v) {
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return std::string(buffer, r.ptr);
}

}  // namespace

std::string_view to_string(DetectionLabel label) {
  switch (label) {
    case DetectionLabel::kStatic:
      return "static";
    case DetectionLabel::kGhost:
      return "ghost";
    case DetectionLabel::kClutter:
      return "clutter";
    case DetectionLabel::kDynamic:
      return "dynamic";
  }
  return "static";
}

Status SequenceMeta::validate(const std::string& where) const {
  if (sensor_type != "radar4d" && sensor_type != "lidar") {
    return invalid_input(where + "sensor.type must be radar4d or lidar, got '" + sensor_type + "'");
  }
  if (scan_format != "bin" && scan_format != "pcd") {
    return invalid_input(where + "scans.format must be bin or pcd, got '" + scan_format + "'");
  }
  for (const auto& [value, key] :
       {std::pair{rate_hz, "sensor.rate_hz"}, std::pair{max_range_m, "sensor.max_range_m"},
        std::pair{fov_azimuth_deg, "sensor.fov_azimuth_deg"},
        std::pair{fov_elevation_deg, "sensor.fov_elevation_deg"}}) {
    if (!(value > 0.0)) return invalid_input(where + std::string(key) + " must be > 0");
  }
  for (const auto& [value, key] : {std::pair{sigma_range_m, "sensor.sigma_range_m"},
                                   std::pair{sigma_azimuth_deg, "sensor.sigma_azimuth_deg"},
                                   std::pair{sigma_elevation_deg, "sensor.sigma_elevation_deg"}}) {
    if (!(value >= 0.0)) return invalid_input(where + std::string(key) + " must be >= 0");
  }
  bool x = false, y = false, z = false;
  for (const std::string& f : scan_fields) {
    x |= f == "x";
    y |= f == "y";
    z |= f == "z";
  }
  if (scan_format == "bin" && !(x && y && z)) {
    return invalid_input(where + "scans.fields must include x, y and z");
  }
  const Eigen::Matrix3d r = T_base_sensor.linear();
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      r.determinant() < 0.0) {
    return invalid_input(where + "T_base_sensor's rotation block is not a rotation");
  }
  return ok_status();
}

Result<SequenceMeta> parse_sequence_meta(const std::string& text, const std::string& name) {
  Result<std::map<std::string, FlatYamlValue>> flat = parse_flat_yaml(text, name);
  if (!flat.ok()) return flat.status();
  SequenceMeta meta;
  std::map<std::string, double*> numbers{{"sensor.rate_hz", &meta.rate_hz},
                                         {"sensor.sigma_range_m", &meta.sigma_range_m},
                                         {"sensor.sigma_azimuth_deg", &meta.sigma_azimuth_deg},
                                         {"sensor.sigma_elevation_deg", &meta.sigma_elevation_deg},
                                         {"sensor.max_range_m", &meta.max_range_m},
                                         {"sensor.fov_azimuth_deg", &meta.fov_azimuth_deg},
                                         {"sensor.fov_elevation_deg", &meta.fov_elevation_deg}};
  std::map<std::string, std::string*> strings{{"sensor.type", &meta.sensor_type},
                                              {"scans.format", &meta.scan_format}};
  for (const auto& [key, value] : *flat) {
    const std::string where = name + ":" + std::to_string(value.line) + ": ";
    if (auto it = numbers.find(key); it != numbers.end()) {
      if (value.is_list) return invalid_input(where + key + " must be a number");
      Result<double> v = to_number(value.items[0], where + key + ": ");
      if (!v.ok()) return v.status();
      *it->second = *v;
    } else if (auto its = strings.find(key); its != strings.end()) {
      if (value.is_list) return invalid_input(where + key + " must be a single word");
      *its->second = value.items[0];
    } else if (key == "scans.fields") {
      if (!value.is_list || value.items.empty()) {
        return invalid_input(where + "scans.fields must be a list like [x, y, z, doppler]");
      }
      meta.scan_fields = value.items;
    } else if (key == "T_base_sensor") {
      if (!value.is_list || value.items.size() != 16) {
        return invalid_input(where + "T_base_sensor must be a list of 16 numbers (row-major 4x4)");
      }
      Eigen::Matrix4d m;
      for (int k = 0; k < 16; ++k) {
        Result<double> v = to_number(value.items[k], where + "T_base_sensor: ");
        if (!v.ok()) return v.status();
        m(k / 4, k % 4) = *v;
      }
      if (!m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1))) {
        return invalid_input(where + "T_base_sensor's last row must be 0 0 0 1");
      }
      meta.T_base_sensor.matrix() = m;
    } else {
      return invalid_input(where + "unknown key '" + key +
                           "' (valid: sensor.{type, rate_hz, sigma_range_m, sigma_azimuth_deg, "
                           "sigma_elevation_deg, max_range_m, fov_azimuth_deg, "
                           "fov_elevation_deg}, T_base_sensor, scans.{format, fields})");
    }
  }
  if (Status s = meta.validate(name + ": "); !s.ok()) return s;
  return meta;
}

Result<SequenceMeta> read_sequence_meta(const std::string& path) {
  std::ifstream file(path);
  if (!file) return io_error(path + ": cannot open file");
  std::ostringstream text;
  text << file.rdbuf();
  return parse_sequence_meta(text.str(), path);
}

Status write_sequence_meta(const SequenceMeta& meta, const std::string& path) {
  if (Status s = meta.validate(path + ": "); !s.ok()) return s;
  std::ofstream file(path);
  if (!file) return io_error(path + ": cannot open for writing");
  file << "sensor:\n"
       << "  type: " << meta.sensor_type << "\n"
       << "  rate_hz: " << format(meta.rate_hz) << "\n"
       << "  sigma_range_m: " << format(meta.sigma_range_m) << "\n"
       << "  sigma_azimuth_deg: " << format(meta.sigma_azimuth_deg) << "\n"
       << "  sigma_elevation_deg: " << format(meta.sigma_elevation_deg) << "\n"
       << "  max_range_m: " << format(meta.max_range_m) << "\n"
       << "  fov_azimuth_deg: " << format(meta.fov_azimuth_deg) << "\n"
       << "  fov_elevation_deg: " << format(meta.fov_elevation_deg) << "\n"
       << "T_base_sensor: [";
  const Eigen::Matrix4d m = meta.T_base_sensor.matrix();
  for (int k = 0; k < 16; ++k) file << (k ? ", " : "") << format(m(k / 4, k % 4));
  file << "]\nscans:\n  format: " << meta.scan_format << "\n  fields: [";
  for (std::size_t k = 0; k < meta.scan_fields.size(); ++k) {
    file << (k ? ", " : "") << meta.scan_fields[k];
  }
  file << "]\n";
  if (!file) return io_error(path + ": write error");
  return ok_status();
}

std::string scan_file_name(std::size_t index, const std::string& format) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%06zu.", index);
  return std::string(buffer) + format;
}

Result<Trajectory> read_scan_poses(const std::string& path, const std::vector<double>& times) {
  Result<Trajectory> poses = read_tum(path);
  if (!poses.ok()) return poses.status();
  if (poses->size() != times.size()) {
    return invalid_input(path + ": " + std::to_string(poses->size()) + " poses for " +
                         std::to_string(times.size()) + " scans");
  }
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (std::abs((*poses)[i].time - times[i]) > 1e-6) {
      return invalid_input(path + ": pose " + std::to_string(i) +
                           " at t = " + format((*poses)[i].time) + " but scan " +
                           std::to_string(i) + " is at t = " + format(times[i]));
    }
  }
  return poses;
}

Result<Sequence> Sequence::open(const std::string& directory) {
  if (!fs::is_directory(directory)) return io_error(directory + ": not a sequence folder");
  Sequence seq;
  seq.directory_ = directory;
  const fs::path dir(directory);
  Result<SequenceMeta> meta = read_sequence_meta((dir / "meta.yaml").string());
  if (!meta.ok()) return meta.status();
  seq.meta_ = *meta;
  Result<std::vector<double>> times = read_times((dir / "times.txt").string());
  if (!times.ok()) return times.status();
  if (times->empty()) return invalid_input((dir / "times.txt").string() + ": no timestamps");
  seq.times_ = *times;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    if (!fs::is_regular_file(seq.scan_path(i))) {
      return invalid_input(seq.scan_path(i) + ": missing scan file (times.txt lists " +
                           std::to_string(seq.size()) + " scans)");
    }
  }
  const fs::path gt = dir / "groundtruth.txt";
  if (fs::exists(gt)) {
    Result<Trajectory> poses = read_scan_poses(gt.string(), seq.times_);
    if (!poses.ok()) return poses.status();
    seq.groundtruth_ = std::move(*poses);
  }
  const fs::path labels = dir / "labels";
  if (fs::is_directory(labels)) {
    seq.has_labels_ = true;
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const fs::path file = labels / scan_file_name(i, "txt");
      if (!fs::is_regular_file(file)) return invalid_input(file.string() + ": missing label file");
    }
  }
  return seq;
}

std::string Sequence::scan_path(std::size_t index) const {
  return (fs::path(directory_) / "scans" / scan_file_name(index, meta_.scan_format)).string();
}

Result<PointCloud> Sequence::load_scan(std::size_t index) const {
  if (index >= size()) return invalid_argument("scan index out of range");
  if (meta_.scan_format == "pcd") return read_pcd(scan_path(index));
  return read_bin_scan(scan_path(index), meta_.scan_fields);
}

Result<std::vector<DetectionLabel>> Sequence::load_labels(std::size_t index) const {
  if (!has_labels_) return invalid_argument(directory_ + ": the sequence has no labels");
  const std::string path =
      (fs::path(directory_) / "labels" / scan_file_name(index, "txt")).string();
  std::ifstream file(path);
  if (!file) return io_error(path + ": cannot open file");
  std::vector<DetectionLabel> out;
  std::string line;
  std::size_t number = 0;
  while (std::getline(file, line)) {
    ++number;
    const std::string word = trim(line);
    if (word.empty()) continue;
    if (word == "static")
      out.push_back(DetectionLabel::kStatic);
    else if (word == "ghost")
      out.push_back(DetectionLabel::kGhost);
    else if (word == "clutter")
      out.push_back(DetectionLabel::kClutter);
    else if (word == "dynamic")
      out.push_back(DetectionLabel::kDynamic);
    else {
      return invalid_input(path + ":" + std::to_string(number) + ": unknown label '" + word +
                           "' (valid: static, ghost, clutter, dynamic)");
    }
  }
  return out;
}

Status write_sequence(const std::string& directory, const SequenceMeta& meta,
                      const std::vector<double>& times, const std::vector<PointCloud>& scans,
                      const Trajectory& groundtruth,
                      const std::vector<std::vector<DetectionLabel>>& labels) {
  if (times.size() != scans.size()) {
    return invalid_argument("write_sequence: " + std::to_string(times.size()) + " timestamps for " +
                            std::to_string(scans.size()) + " scans");
  }
  if (!groundtruth.empty() && groundtruth.size() != scans.size()) {
    return invalid_argument("write_sequence: ground truth must have one pose per scan");
  }
  if (!labels.empty() && labels.size() != scans.size()) {
    return invalid_argument("write_sequence: labels must have one list per scan");
  }
  std::error_code ec;
  const fs::path dir(directory);
  // Overwriting an existing sequence: drop its scans and labels, so no stale files of a longer
  // earlier run remain. Only folders that already hold a meta.yaml are touched.
  if (fs::exists(dir / "meta.yaml")) {
    fs::remove_all(dir / "scans", ec);
    fs::remove_all(dir / "labels", ec);
    fs::remove(dir / "groundtruth.txt", ec);
  }
  fs::create_directories(dir / "scans", ec);
  if (ec) return io_error(directory + ": cannot create folder: " + ec.message());
  if (Status s = write_sequence_meta(meta, (dir / "meta.yaml").string()); !s.ok()) return s;
  if (Status s = write_times(times, (dir / "times.txt").string()); !s.ok()) return s;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const std::string path = (dir / "scans" / scan_file_name(i, meta.scan_format)).string();
    const Status s = meta.scan_format == "pcd" ? write_pcd(scans[i], path)
                                               : write_bin_scan(scans[i], path, meta.scan_fields);
    if (!s.ok()) return s;
  }
  if (!groundtruth.empty()) {
    if (Status s = write_tum(groundtruth, (dir / "groundtruth.txt").string()); !s.ok()) return s;
  }
  if (!labels.empty()) {
    fs::create_directories(dir / "labels", ec);
    if (ec) return io_error(directory + "/labels: cannot create folder: " + ec.message());
    for (std::size_t i = 0; i < labels.size(); ++i) {
      if (labels[i].size() != scans[i].size()) {
        return invalid_argument("write_sequence: scan " + std::to_string(i) + " has " +
                                std::to_string(scans[i].size()) + " points but " +
                                std::to_string(labels[i].size()) + " labels");
      }
      std::ofstream file(dir / "labels" / scan_file_name(i, "txt"));
      for (const DetectionLabel l : labels[i]) file << to_string(l) << '\n';
      if (!file) return io_error(directory + ": cannot write labels of scan " + std::to_string(i));
    }
  }
  return ok_status();
}

}  // namespace concord::io
