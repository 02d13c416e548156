#include "concord/io/pcd.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

namespace concord::io {
namespace {

const pcl::PCLPointField* find_field(const pcl::PCLPointCloud2& cloud,
                                     std::initializer_list<const char*> names) {
  for (const char* name : names) {
    for (const pcl::PCLPointField& f : cloud.fields) {
      if (f.name == name) return &f;
    }
  }
  return nullptr;
}

// Reads a float32/float64 field of point `index`; nullopt for other datatypes.
std::optional<double> read_value(const pcl::PCLPointCloud2& cloud, const pcl::PCLPointField& f,
                                 std::size_t index) {
  const std::uint8_t* at = cloud.data.data() + index * cloud.point_step + f.offset;
  if (f.datatype == pcl::PCLPointField::FLOAT32) {
    float v;
    std::memcpy(&v, at, sizeof(v));
    return v;
  }
  if (f.datatype == pcl::PCLPointField::FLOAT64) {
    double v;
    std::memcpy(&v, at, sizeof(v));
    return v;
  }
  return std::nullopt;
}

// PCL's reader crashes on some malformed files (seen: a header without WIDTH/HEIGHT, text that is
// no PCD at all), so the header and the data size are checked here first, with messages that
// name the file and line.
Status check_pcd_header(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::string line;
  std::size_t line_number = 0, fields = 0, sizes = 0, types = 0, counts = 0;
  std::size_t width = 0, height = 0, points = 0, point_bytes = 0, value_columns = 0;
  bool have_width = false, have_height = false, have_points = false;
  std::string data;
  auto error = [&](const std::string& what) {
    return invalid_input(path + ":" + std::to_string(line_number) + ": " + what);
  };
  auto count_tokens = [](const std::string& rest) {
    std::istringstream in(rest);
    std::string token;
    std::size_t n = 0;
    while (in >> token) ++n;
    return n;
  };
  std::vector<std::size_t> size_values, count_values;
  while (data.empty() && std::getline(file, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::string key;
    in >> key;
    const std::string rest = line.substr(std::min(line.size(), key.size()));
    auto read_count = [&](std::size_t& out) {
      std::istringstream values(rest);
      long long v = -1;
      if (!(values >> v) || v < 0) return false;
      out = static_cast<std::size_t>(v);
      return true;
    };
    if (key == "VERSION" || key == "VIEWPOINT") {
      continue;
    } else if (key == "FIELDS") {
      fields = count_tokens(rest);
    } else if (key == "SIZE") {
      std::istringstream values(rest);
      std::size_t v;
      while (values >> v) {
        if (v != 1 && v != 2 && v != 4 && v != 8) return error("SIZE must be 1, 2, 4 or 8");
        size_values.push_back(v);
      }
      sizes = size_values.size();
    } else if (key == "TYPE") {
      types = count_tokens(rest);
    } else if (key == "COUNT") {
      std::istringstream values(rest);
      std::size_t v;
      while (values >> v) count_values.push_back(v);
      counts = count_values.size();
    } else if (key == "WIDTH") {
      if (!read_count(width)) return error("WIDTH must be a non-negative integer");
      have_width = true;
    } else if (key == "HEIGHT") {
      if (!read_count(height)) return error("HEIGHT must be a non-negative integer");
      have_height = true;
    } else if (key == "POINTS") {
      if (!read_count(points)) return error("POINTS must be a non-negative integer");
      have_points = true;
    } else if (key == "DATA") {
      std::istringstream values(rest);
      values >> data;
      if (data != "ascii" && data != "binary" && data != "binary_compressed") {
        return error("DATA must be ascii, binary or binary_compressed");
      }
    } else {
      return error("not a PCD header line: '" + line.substr(0, 40) + "'");
    }
  }
  if (data.empty()) return invalid_input(path + ": PCD header has no DATA line");
  if (fields == 0) return invalid_input(path + ": PCD header has no FIELDS");
  if (sizes != fields || types != fields || (counts != 0 && counts != fields)) {
    return invalid_input(path + ": PCD header: FIELDS, SIZE, TYPE and COUNT lengths differ");
  }
  if (!have_width || !have_height) return invalid_input(path + ": PCD header needs WIDTH and HEIGHT");
  if (have_points && points != width * height) {
    return invalid_input(path + ": PCD header: POINTS " + std::to_string(points) +
                         " != WIDTH x HEIGHT " + std::to_string(width * height));
  }
  for (std::size_t k = 0; k < fields; ++k) {
    const std::size_t c = counts == 0 ? 1 : count_values[k];
    point_bytes += size_values[k] * c;
    value_columns += c;
  }
  const std::size_t n = width * height;
  if (data == "binary") {
    const std::streampos start = file.tellg();
    file.seekg(0, std::ios::end);
    const auto available = static_cast<std::size_t>(file.tellg() - start);
    if (available < n * point_bytes) {
      return invalid_input(path + ": binary PCD data truncated: " + std::to_string(available) +
                           " bytes for " + std::to_string(n) + " points of " +
                           std::to_string(point_bytes) + " bytes");
    }
  } else if (data == "ascii") {
    std::size_t rows = 0;
    while (rows < n && std::getline(file, line)) {
      ++line_number;
      if (line.empty() || line == "\r") continue;
      if (count_tokens(line) != value_columns) {
        return error("expected " + std::to_string(value_columns) + " values per point");
      }
      ++rows;
    }
    if (rows < n) {
      return invalid_input(path + ": ASCII PCD has " + std::to_string(rows) + " points, header " +
                           "declares " + std::to_string(n));
    }
  }
  return ok_status();
}

}  // namespace

Result<PointCloud> read_pcd(const std::string& path, const PcdReadOptions& options) {
  if (!std::filesystem::is_regular_file(path)) return io_error(path + ": no such file");
  if (!std::ifstream(path)) return io_error(path + ": cannot open file");
  if (Status s = check_pcd_header(path); !s.ok()) return s;
  pcl::PCLPointCloud2 cloud;
  pcl::PCDReader reader;
  if (reader.read(path, cloud) < 0) return invalid_input(path + ": not a readable PCD file");
  const pcl::PCLPointField* fx = find_field(cloud, {"x"});
  const pcl::PCLPointField* fy = find_field(cloud, {"y"});
  const pcl::PCLPointField* fz = find_field(cloud, {"z"});
  if (!fx || !fy || !fz) return invalid_input(path + ": PCD has no x, y, z fields");
  const pcl::PCLPointField* fi = find_field(cloud, {"intensity"});
  const pcl::PCLPointField* fd = find_field(cloud, {"doppler", "velocity", "v_r"});
  const std::size_t n = static_cast<std::size_t>(cloud.width) * cloud.height;
  if (cloud.data.size() < n * cloud.point_step) {
    return invalid_input(path + ": PCD data shorter than its header declares");
  }
  PointCloud out;
  out.points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::optional<double> x = read_value(cloud, *fx, i), y = read_value(cloud, *fy, i),
                                z = read_value(cloud, *fz, i);
    if (!x || !y || !z) return invalid_input(path + ": x, y, z must be float32 or float64");
    const Eigen::Vector3d p(*x, *y, *z);
    if (!p.allFinite()) {
      if (options.drop_non_finite) continue;
      return invalid_input(path + ": point " + std::to_string(i) +
                           " has a non-finite coordinate (use drop_non_finite for organised "
                           "clouds)");
    }
    out.points.push_back(p);
    if (fi) out.intensity.push_back(static_cast<float>(read_value(cloud, *fi, i).value_or(0.0)));
    if (fd) out.doppler.push_back(static_cast<float>(read_value(cloud, *fd, i).value_or(0.0)));
  }
  if (Status s = out.validate(path); !s.ok()) return s;
  return out;
}

Status write_pcd(const PointCloud& cloud, const std::string& path) {
  if (Status s = cloud.validate(path); !s.ok()) return s;
  pcl::PCLPointCloud2 out;
  out.height = 1;
  out.width = static_cast<std::uint32_t>(cloud.size());
  out.is_dense = true;
  std::vector<std::string> names{"x", "y", "z"};
  if (cloud.has_intensity()) names.push_back("intensity");
  if (cloud.has_doppler()) names.push_back("doppler");
  for (std::size_t k = 0; k < names.size(); ++k) {
    pcl::PCLPointField f;
    f.name = names[k];
    f.offset = static_cast<std::uint32_t>(4 * k);
    f.datatype = pcl::PCLPointField::FLOAT32;
    f.count = 1;
    out.fields.push_back(f);
  }
  out.point_step = static_cast<std::uint32_t>(4 * names.size());
  out.row_step = out.point_step * out.width;
  out.data.resize(static_cast<std::size_t>(out.row_step));
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    float values[5];
    std::size_t k = 0;
    for (int c = 0; c < 3; ++c) values[k++] = static_cast<float>(cloud.points[i][c]);
    if (cloud.has_intensity()) values[k++] = cloud.intensity[i];
    if (cloud.has_doppler()) values[k++] = cloud.doppler[i];
    std::memcpy(out.data.data() + i * out.point_step, values, 4 * k);
  }
  pcl::PCDWriter writer;
  if (writer.writeBinary(path, out) < 0) return io_error(path + ": cannot write PCD file");
  return ok_status();
}

}  // namespace concord::io
