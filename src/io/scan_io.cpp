#include "concord/io/scan_io.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

namespace concord::io {
namespace {

enum class Role { kX, kY, kZ, kDoppler, kIntensity, kIgnored };

// Drivers spell these as they like ("Doppler", "Power"): compared without case.
bool named_one_of(const std::string& name, std::initializer_list<const char*> names) {
  for (const char* candidate : names) {
    if (name.size() != std::strlen(candidate)) continue;
    bool same = true;
    for (std::size_t k = 0; k < name.size() && same; ++k) {
      same = std::tolower(static_cast<unsigned char>(name[k])) == candidate[k];
    }
    if (same) return true;
  }
  return false;
}

Role role_of(const std::string& name) {
  if (name == "x") return Role::kX;
  if (name == "y") return Role::kY;
  if (name == "z") return Role::kZ;
  if (is_doppler_field(name)) return Role::kDoppler;
  if (is_intensity_field(name)) return Role::kIntensity;
  return Role::kIgnored;
}

// Column roles for a field list; fails when x, y or z is missing or a role repeats.
Result<std::vector<Role>> roles_for(const std::vector<std::string>& fields,
                                    const std::string& where) {
  std::vector<Role> roles;
  bool seen[5] = {false, false, false, false, false};
  for (const std::string& f : fields) {
    const Role r = role_of(f);
    if (r != Role::kIgnored) {
      if (seen[static_cast<int>(r)]) return invalid_input(where + ": field '" + f + "' repeats");
      seen[static_cast<int>(r)] = true;
    }
    roles.push_back(r);
  }
  if (!seen[0] || !seen[1] || !seen[2]) {
    return invalid_input(where + ": fields must include x, y and z");
  }
  return roles;
}

bool has_role(const std::vector<Role>& roles, Role r) {
  for (const Role x : roles) {
    if (x == r) return true;
  }
  return false;
}

// Appends one record's values to the cloud; `where` names the record in errors.
Status add_point(PointCloud& cloud, const std::vector<Role>& roles, const double* values,
                 const std::string& where) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  float doppler = 0.0f, intensity = 0.0f;
  for (std::size_t k = 0; k < roles.size(); ++k) {
    if (roles[k] == Role::kIgnored) continue;
    if (!std::isfinite(values[k])) return invalid_input(where + ": non-finite value");
    // Doppler and intensity are stored as float.
    const bool stored_as_float = roles[k] == Role::kDoppler || roles[k] == Role::kIntensity;
    if (stored_as_float && !std::isfinite(static_cast<float>(values[k]))) {
      return invalid_input(where + ": a Doppler or intensity value is out of float range");
    }
    switch (roles[k]) {
      case Role::kX:
        p.x() = values[k];
        break;
      case Role::kY:
        p.y() = values[k];
        break;
      case Role::kZ:
        p.z() = values[k];
        break;
      case Role::kDoppler:
        doppler = static_cast<float>(values[k]);
        break;
      case Role::kIntensity:
        intensity = static_cast<float>(values[k]);
        break;
      case Role::kIgnored:
        break;
    }
  }
  cloud.points.push_back(p);
  if (has_role(roles, Role::kDoppler)) cloud.doppler.push_back(doppler);
  if (has_role(roles, Role::kIntensity)) cloud.intensity.push_back(intensity);
  return ok_status();
}

// Splits one CSV line at commas (RFC 4180: a cell may be quoted, with "" for a quote and commas
// inside kept); blanks around a cell are trimmed. False for a quote left open.
bool split_csv(const std::string& line, std::vector<std::string>& out) {
  out.clear();
  std::string cell;
  bool quoted = false, was_quoted = false;
  const auto finish = [&] {
    if (!was_quoted) {
      while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\r')) cell.pop_back();
      std::size_t start = 0;
      while (start < cell.size() && cell[start] == ' ') ++start;
      cell.erase(0, start);
    }
    out.push_back(std::move(cell));
    cell.clear();
    was_quoted = false;
  };
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c != '"') {
        cell += c;
      } else if (i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else {
        quoted = false;
      }
    } else if (c == '"' && cell.find_first_not_of(' ') == std::string::npos) {
      quoted = was_quoted = true;  // an opening quote (after blanks only)
      cell.clear();
    } else if (c == ',') {
      finish();
    } else if (!(was_quoted && (c == ' ' || c == '\r'))) {
      cell += c;  // blanks after a closing quote are dropped
    }
  }
  if (quoted) return false;
  finish();
  return true;
}

}  // namespace

bool is_doppler_field(const std::string& name) {
  // v_doppler_mps: the radar-inertial datasets of Doer and Trommer (x-RIO, ekf-rio), whose TI
  // recording is shared/data's.
  return named_one_of(name, {"doppler", "velocity", "v_r", "radial_velocity", "v_doppler_mps"});
}

bool is_intensity_field(const std::string& name) {
  return named_one_of(name, {"intensity", "rcs", "power"});
}

Result<PointCloud> read_bin_scan(const std::string& path, const std::vector<std::string>& fields) {
  Result<std::vector<Role>> roles = roles_for(fields, path);
  if (!roles.ok()) return roles.status();
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file) return io_error(path + ": cannot open file");
  const auto bytes = static_cast<std::size_t>(file.tellg());
  const std::size_t record = 4 * fields.size();
  if (bytes % record != 0) {
    return invalid_input(path + ": truncated record " + std::to_string(bytes / record) + ": " +
                         std::to_string(bytes) + " bytes is not a multiple of the " +
                         std::to_string(record) + "-byte record (" + std::to_string(fields.size()) +
                         " float32 fields)");
  }
  std::vector<char> data(bytes);
  file.seekg(0);
  if (!file.read(data.data(), static_cast<std::streamsize>(bytes))) {
    return io_error(path + ": read error");
  }
  PointCloud cloud;
  const std::size_t n = bytes / record;
  cloud.points.reserve(n);
  std::vector<double> values(fields.size());
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < fields.size(); ++k) {
      float v;
      std::memcpy(&v, data.data() + i * record + 4 * k, 4);  // little-endian hosts only
      values[k] = v;
    }
    if (Status s = add_point(cloud, *roles, values.data(), path + ": record " + std::to_string(i));
        !s.ok()) {
      return s;
    }
  }
  return cloud;
}

Status write_bin_scan(const PointCloud& cloud, const std::string& path,
                      const std::vector<std::string>& fields) {
  Result<std::vector<Role>> roles = roles_for(fields, path);
  if (!roles.ok()) return roles.status();
  if (Status s = cloud.validate(path); !s.ok()) return s;
  std::ofstream file(path, std::ios::binary);
  if (!file) return io_error(path + ": cannot open for writing");
  std::vector<float> record(fields.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    for (std::size_t k = 0; k < fields.size(); ++k) {
      switch ((*roles)[k]) {
        case Role::kX:
          record[k] = static_cast<float>(cloud.points[i].x());
          break;
        case Role::kY:
          record[k] = static_cast<float>(cloud.points[i].y());
          break;
        case Role::kZ:
          record[k] = static_cast<float>(cloud.points[i].z());
          break;
        case Role::kDoppler:
          record[k] = cloud.has_doppler() ? cloud.doppler[i] : 0.0f;
          break;
        case Role::kIntensity:
          record[k] = cloud.has_intensity() ? cloud.intensity[i] : 0.0f;
          break;
        case Role::kIgnored:
          record[k] = 0.0f;
          break;
      }
    }
    file.write(reinterpret_cast<const char*>(record.data()),
               static_cast<std::streamsize>(4 * record.size()));
  }
  if (!file) return io_error(path + ": write error");
  return ok_status();
}

namespace {

Result<std::size_t> column_index(const std::vector<std::string>& header, const std::string& name,
                                 const std::string& path) {
  for (std::size_t k = 0; k < header.size(); ++k) {
    if (header[k] == name) return k;
  }
  return invalid_input(path + ":1: header has no column '" + name + "'");
}

Result<std::vector<std::size_t>> time_column_indices(const std::vector<std::string>& header,
                                                     const std::vector<std::string>& names,
                                                     double unit_s, const std::string& path) {
  if (names.size() > 2) {
    return invalid_argument("time columns: one (seconds) or two (seconds, nanoseconds), got " +
                            std::to_string(names.size()));
  }
  if (!(unit_s > 0.0) || (names.size() == 2 && unit_s != 1.0)) {
    return invalid_argument("time unit: > 0 s, and only for a single time column");
  }
  std::vector<std::size_t> indices;
  for (const std::string& name : names) {
    Result<std::size_t> k = column_index(header, name, path);
    if (!k.ok()) return k.status();
    indices.push_back(*k);
  }
  return indices;
}

Result<double> parse_number(const std::string& cell, const std::string& column,
                            const std::string& where) {
  double value = 0.0;
  const char* begin = cell.data();
  const char* end = begin + cell.size();
  const auto r = std::from_chars(begin, end, value);
  if (r.ec != std::errc() || r.ptr != end) {
    return invalid_input(where + ": column '" + column + "': '" + cell + "' is not a number");
  }
  return value;  // may be NaN or Inf ("nan", "inf"): the caller decides
}

// A row's time from its time columns: units of unit_s, or seconds + nanoseconds in [0, 1e9).
Result<double> row_time(const std::vector<std::string>& cells,
                        const std::vector<std::size_t>& time_index, double unit_s,
                        const std::vector<std::string>& header, const std::string& where) {
  double time = 0.0;
  for (std::size_t c = 0; c < time_index.size(); ++c) {
    const std::size_t k = time_index[c];
    Result<double> v = parse_number(cells[k], header[k], where);
    if (!v.ok()) return v.status();
    if (!std::isfinite(*v)) {
      return invalid_input(where + ": column '" + header[k] + "': non-finite");
    }
    if (c == 1 && (*v < 0.0 || *v >= 1e9)) {
      return invalid_input(where + ": column '" + header[k] + "': nanoseconds " + cells[k] +
                           " outside [0, 1e9)");
    }
    time += c == 0 ? *v * unit_s : *v * 1e-9;
  }
  return time;
}

// A CSV file with a header line: `on_header(header)` once, then `on_row(cells, where)` for every
// non-blank line, each with as many cells as the header (else an error naming the line).
Status read_csv_rows(
    const std::string& path,
    const std::function<Status(const std::vector<std::string>& header)>& on_header,
    const std::function<Status(const std::vector<std::string>& cells, std::size_t line,
                               const std::string& where)>& on_row) {
  std::ifstream file(path);
  if (!file) return io_error(path + ": cannot open file");
  std::string line;
  if (!std::getline(file, line)) return invalid_input(path + ": empty file (no header line)");
  std::vector<std::string> header, cells;
  if (!split_csv(line, header)) return invalid_input(path + ":1: a quote is not closed");
  if (header.size() == 1) {
    for (const char separator : {';', '\t', ' '}) {
      if (header[0].find(separator) == std::string::npos) continue;
      // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on chains of string '+'.
      std::string message = path;
      message += ":1: the header is one column, '";
      message += header[0].substr(0, 40);
      message += "': concord reads comma-separated values, and this file looks ";
      if (separator == '\t') {
        message += "tab";
      } else {
        message += '\'';
        message += separator;
        message += '\'';
      }
      message += "-separated";
      return invalid_input(message);
    }
  }
  if (Status s = on_header(header); !s.ok()) return s;
  std::size_t line_number = 1;
  while (std::getline(file, line)) {
    ++line_number;
    if (line.empty() || line == "\r") continue;
    const std::string where = path + ":" + std::to_string(line_number);
    if (!split_csv(line, cells)) return invalid_input(where + ": a quote is not closed");
    if (cells.size() != header.size()) {
      return invalid_input(where + ": " + std::to_string(cells.size()) + " values, header has " +
                           std::to_string(header.size()) + " columns");
    }
    if (Status s = on_row(cells, line_number, where); !s.ok()) return s;
  }
  return ok_status();
}

}  // namespace

Result<CsvRecording> read_csv_recording(const std::string& path,
                                        const CsvRecordingColumns& columns) {
  std::vector<std::string> header;
  std::vector<Role> roles;
  std::size_t scan_index = 0, join_index = 0;
  std::vector<std::size_t> time_index;
  auto on_header = [&](const std::vector<std::string>& names) -> Status {
    header = names;
    Result<std::vector<Role>> r = roles_for(header, path + ":1: header");
    if (!r.ok()) return r.status();
    roles = std::move(*r);
    scan_index = join_index = header.size();  // "no such column"
    if (!columns.scan_column.empty()) {
      Result<std::size_t> k = column_index(header, columns.scan_column, path);
      if (!k.ok()) return k.status();
      scan_index = *k;
    }
    if (!columns.join_column.empty()) {
      Result<std::size_t> k = column_index(header, columns.join_column, path);
      if (!k.ok()) return k.status();
      join_index = *k;
    }
    Result<std::vector<std::size_t>> t =
        time_column_indices(header, columns.time_columns, columns.time_unit_s, path);
    if (!t.ok()) return t.status();
    time_index = std::move(*t);
    return ok_status();
  };

  CsvRecording out;
  std::map<std::string, std::size_t> scan_of_key;
  std::vector<std::size_t> first_line;  // per scan, for mismatch errors
  std::vector<double> values;
  auto on_row = [&](const std::vector<std::string>& cells, std::size_t line,
                    const std::string& where) -> Status {
    values.resize(header.size());
    for (std::size_t k = 0; k < cells.size(); ++k) {
      if (roles[k] == Role::kIgnored) continue;
      Result<double> v = parse_number(cells[k], header[k], where);
      if (!v.ok()) return v.status();
      values[k] = *v;  // add_point rejects non-finite values, as for binary scans
    }
    const std::string key = scan_index < cells.size() ? cells[scan_index] : "";
    auto [it, inserted] = scan_of_key.try_emplace(key, out.scans.size());
    if (inserted) {
      out.scans.emplace_back();
      out.scan_keys.push_back(key);
      first_line.push_back(line);
      if (join_index < header.size()) out.join_keys.push_back(cells[join_index]);
    }
    const std::size_t scan = it->second;
    auto differs = [&](const std::string& what) {
      return invalid_input(where + ": scan '" + key + "' has another " + what + " than on line " +
                           std::to_string(first_line[scan]) +
                           " (every row of a scan must carry the scan's " + what + ")");
    };
    if (join_index < header.size() && cells[join_index] != out.join_keys[scan]) {
      return differs(columns.join_column);
    }
    if (!time_index.empty()) {
      Result<double> time = row_time(cells, time_index, columns.time_unit_s, header, where);
      if (!time.ok()) return time.status();
      if (inserted) {
        out.times.push_back(*time);
      } else if (*time != out.times[scan]) {
        return differs("time");
      }
    }
    return add_point(out.scans[scan], roles, values.data(), where);
  };
  if (Status s = read_csv_rows(path, on_header, on_row); !s.ok()) return s;
  return out;
}

Result<std::vector<PointCloud>> read_csv_scans(const std::string& path,
                                               const std::string& group_column) {
  Result<CsvRecording> recording = read_csv_recording(path, {.scan_column = group_column});
  if (!recording.ok()) return recording.status();
  // A file of only a header is one empty cloud here (read_csv_scan's contract).
  if (recording->scans.empty()) recording->scans.emplace_back();
  return std::move(recording->scans);
}

Result<PointCloud> read_csv_scan(const std::string& path) {
  Result<std::vector<PointCloud>> clouds = read_csv_scans(path);
  if (!clouds.ok()) return clouds.status();
  return std::move(clouds->front());
}

Result<std::map<std::string, double>> read_csv_times(const std::string& path,
                                                     const std::string& key_column,
                                                     const std::vector<std::string>& time_columns,
                                                     double time_unit_s) {
  if (time_columns.empty()) return invalid_argument("read_csv_times: no time column named");
  std::vector<std::string> header;
  std::size_t key_index = 0;
  std::vector<std::size_t> time_index;
  auto on_header = [&](const std::vector<std::string>& names) -> Status {
    header = names;
    Result<std::size_t> k = column_index(header, key_column, path);
    if (!k.ok()) return k.status();
    key_index = *k;
    Result<std::vector<std::size_t>> t =
        time_column_indices(header, time_columns, time_unit_s, path);
    if (!t.ok()) return t.status();
    time_index = std::move(*t);
    return ok_status();
  };
  std::map<std::string, double> times;
  std::map<std::string, std::size_t> line_of_key;
  auto on_row = [&](const std::vector<std::string>& cells, std::size_t line,
                    const std::string& where) -> Status {
    Result<double> time = row_time(cells, time_index, time_unit_s, header, where);
    if (!time.ok()) return time.status();
    const std::string& key = cells[key_index];
    auto [it, inserted] = times.try_emplace(key, *time);
    if (inserted) {
      line_of_key[key] = line;
    } else if (it->second != *time) {
      return invalid_input(where + ": key '" + key + "' has another time than on line " +
                           std::to_string(line_of_key[key]));
    }
    return ok_status();
  };
  if (Status s = read_csv_rows(path, on_header, on_row); !s.ok()) return s;
  return times;
}

}  // namespace concord::io
