// The sequence folder (DESIGN.md §5): how every recording, simulated or real, reaches concord.
//
//   meta.yaml          sensor model and file layout (keys fixed; unknown keys are errors)
//   times.txt          one timestamp per scan, seconds, strictly increasing
//   scans/000000.bin   one file per scan in times.txt order (.bin float32 records, or .pcd)
//   groundtruth.txt    optional: TUM lines, T_world_sensor at the scan times
//   labels/000000.txt  optional: one label per detection (static, ghost, clutter, dynamic)
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "concord/core/result.h"
#include "concord/geometry/point_cloud.h"
#include "concord/io/trajectory.h"

namespace concord::io {

// meta.yaml, with the documented defaults for missing optional keys.
struct SequenceMeta {
  std::string sensor_type = "radar4d";  // radar4d | lidar
  double rate_hz = 10.0;
  double sigma_range_m = 0.10;
  double sigma_azimuth_deg = 0.5;
  double sigma_elevation_deg = 1.0;
  double max_range_m = 150.0;
  double fov_azimuth_deg = 120.0;
  double fov_elevation_deg = 30.0;
  Eigen::Isometry3d T_base_sensor = Eigen::Isometry3d::Identity();
  std::string scan_format = "bin";  // bin | pcd
  std::vector<std::string> scan_fields{"x", "y", "z", "doppler", "intensity"};

  Status validate(const std::string& where) const;
};

Result<SequenceMeta> parse_sequence_meta(const std::string& text, const std::string& name);
Result<SequenceMeta> read_sequence_meta(const std::string& path);
Status write_sequence_meta(const SequenceMeta& meta, const std::string& path);

enum class DetectionLabel { kStatic, kGhost, kClutter, kDynamic };
std::string_view to_string(DetectionLabel label);

class Sequence {
 public:
  // Reads meta.yaml, times.txt and groundtruth.txt (if present) and checks that one scan file
  // per timestamp exists (and labels, if the folder has any).
  static Result<Sequence> open(const std::string& directory);

  const std::string& directory() const { return directory_; }
  const SequenceMeta& meta() const { return meta_; }
  std::size_t size() const { return times_.size(); }
  const std::vector<double>& times() const { return times_; }
  const std::optional<Trajectory>& groundtruth() const { return groundtruth_; }
  bool has_labels() const { return has_labels_; }

  std::string scan_path(std::size_t index) const;
  Result<PointCloud> load_scan(std::size_t index) const;
  // Labels of scan `index`, one per detection of load_scan(index).
  Result<std::vector<DetectionLabel>> load_labels(std::size_t index) const;

 private:
  std::string directory_;
  SequenceMeta meta_;
  std::vector<double> times_;
  std::optional<Trajectory> groundtruth_;
  bool has_labels_ = false;
};

// A TUM file with one pose at each of the scan `times` (a sequence's groundtruth.txt, or an
// odometry trajectory of it); errors name the file and the first pose that disagrees.
Result<Trajectory> read_scan_poses(const std::string& path, const std::vector<double>& times);

// Writes a whole sequence folder (creating it); `labels` and `groundtruth` may be empty.
Status write_sequence(const std::string& directory, const SequenceMeta& meta,
                      const std::vector<double>& times, const std::vector<PointCloud>& scans,
                      const Trajectory& groundtruth,
                      const std::vector<std::vector<DetectionLabel>>& labels);

// "scans/000042.bin": the zero-padded file name of a scan.
std::string scan_file_name(std::size_t index, const std::string& format);

}  // namespace concord::io
