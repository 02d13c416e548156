// Scan files other than PCD: binary float32 records (the sequence format's `.bin`, KITTI lidar
// `.bin`, View-of-Delft radar `.bin`) and CSV with a header naming the columns.
//
// Field names: x, y, z (required), doppler (aliases velocity, v_r, radial_velocity,
// v_doppler_mps), intensity
// (aliases rcs, power), the last two in any letter case; any other name is read and ignored.
// Errors name the file and the record (binary) or line (CSV): truncated records, NaN/Inf values,
// header/field mismatches.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "concord/core/result.h"
#include "concord/geometry/point_cloud.h"

namespace concord::io {

// The field names every scan reader (binary, CSV, PCD, ROS PointCloud2) takes Doppler and
// intensity from, in any letter case.
bool is_doppler_field(const std::string& name);    // doppler, velocity, v_r, radial_velocity,
                                                   // v_doppler_mps
bool is_intensity_field(const std::string& name);  // intensity, rcs, power

// Little-endian float32 records, one value per field, in this order.
Result<PointCloud> read_bin_scan(const std::string& path, const std::vector<std::string>& fields);
Status write_bin_scan(const PointCloud& cloud, const std::string& path,
                      const std::vector<std::string>& fields);

// KITTI Velodyne: x y z reflectance.
inline const std::vector<std::string>& kitti_bin_fields() {
  static const std::vector<std::string> fields{"x", "y", "z", "intensity"};
  return fields;
}
// View-of-Delft radar: x y z rcs v_r v_r_compensated time (rcs -> intensity, v_r -> doppler).
inline const std::vector<std::string>& vod_radar_bin_fields() {
  static const std::vector<std::string> fields{"x",   "y", "z", "rcs", "v_r", "v_r_compensated",
                                               "time"};
  return fields;
}

// CSV (comma-separated, first line a header). When `group_column` is set, rows are split into
// one cloud per distinct value of that column, in order of first appearance (a recording
// exported as one table); otherwise the whole file is one cloud.
Result<std::vector<PointCloud>> read_csv_scans(const std::string& path,
                                               const std::string& group_column = "");
Result<PointCloud> read_csv_scan(const std::string& path);

// A recording exported as one CSV table (a bag converted row by row, one row per detection):
// one scan per distinct value of `scan_column`, in order of first appearance (none for a file
// of only a header). With
// `time_columns`, each scan's time is read from its rows: one column (in units of `time_unit_s`
// seconds: 1 for seconds, 1e-9 for nanosecond stamps), or two, seconds and nanoseconds (ROS
// stamps); every row of a scan must carry the same time (else an error naming the line). Likewise
// `join_column`, a per-scan key to look the time up elsewhere (read_csv_times).
struct CsvRecordingColumns {
  std::string scan_column = {};
  std::vector<std::string> time_columns = {};  // empty, {seconds} or {seconds, nanoseconds}
  std::string join_column = {};                // optional
  double time_unit_s = 1.0;                    // of a single time column
};
struct CsvRecording {
  std::vector<PointCloud> scans;
  std::vector<std::string> scan_keys;  // the scan column's text, one per scan
  std::vector<double> times;           // one per scan when time_columns is set, else empty
  std::vector<std::string> join_keys;  // one per scan when join_column is set, else empty
};
Result<CsvRecording> read_csv_recording(const std::string& path,
                                        const CsvRecordingColumns& columns);

// A CSV table of times keyed by a column (e.g. a trigger topic: sequence number -> stamp): maps
// each key's text to its time from `time_columns` (as above). A key given twice with different
// times is an error naming both lines.
Result<std::map<std::string, double>> read_csv_times(const std::string& path,
                                                     const std::string& key_column,
                                                     const std::vector<std::string>& time_columns,
                                                     double time_unit_s = 1.0);

}  // namespace concord::io
