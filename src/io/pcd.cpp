// concord's own PCD reader and writer. PCL's reader is the reference (tests compare both on
// every PCD in shared/data), but it is not used here: it crashes on some malformed files, and
// linking pcl_io pulls VTK, OpenNI and ~60 more shared libraries into every process, adding
// ~40 ms to each start of the CLI.
#include "concord/io/pcd.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "concord/io/scan_io.h"

namespace concord::io {
namespace {

struct PcdField {
  std::string name;
  std::size_t size = 4;
  char type = 'F';
  std::size_t count = 1;
  std::size_t offset = 0;  // byte offset inside a binary record
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::size_t width = 0, height = 0;
  std::string data;
  std::size_t point_bytes = 0;
  std::size_t data_bytes = 0;                            // points() x point_bytes, checked to fit
  std::size_t header_bytes = 0;                          // where the data start
  std::size_t data_line = 0;                             // line number of the DATA line
  std::size_t points() const { return width * height; }  // parse_header checks it fits
};

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

bool to_count(const std::string& text, std::size_t& out) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return false;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out);
  return error == std::errc() && end == text.data() + text.size();  // not out of range
}

// a * b, false when it does not fit (a hostile header's WIDTH x HEIGHT x record size).
bool multiply(std::size_t a, std::size_t b, std::size_t& out) {
  return !__builtin_mul_overflow(a, b, &out);
}

Result<PcdHeader> parse_header(const std::string& bytes, const std::string& path) {
  PcdHeader h;
  std::vector<std::size_t> sizes, counts;
  std::vector<std::string> names, types;
  bool have_width = false, have_height = false;
  std::size_t points = 0;
  bool have_points = false;
  std::size_t pos = 0, line_number = 0;
  auto error = [&](const std::string& what) {
    return invalid_input(path + ":" + std::to_string(line_number) + ": " + what);
  };
  while (pos < bytes.size() && h.data.empty()) {
    const std::size_t end = bytes.find('\n', pos);
    const std::string line =
        bytes.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    pos = end == std::string::npos ? bytes.size() : end + 1;
    ++line_number;
    const std::vector<std::string> w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::vector<std::string> rest(w.begin() + 1, w.end());
    if (w[0] == "VERSION" || w[0] == "VIEWPOINT") {
      continue;
    } else if (w[0] == "FIELDS" || w[0] == "COLUMNS") {
      names = rest;
    } else if (w[0] == "SIZE") {
      sizes.clear();
      for (const std::string& s : rest) {
        std::size_t v = 0;
        if (!to_count(s, v) || (v != 1 && v != 2 && v != 4 && v != 8)) {
          return error("SIZE must be 1, 2, 4 or 8");
        }
        sizes.push_back(v);
      }
    } else if (w[0] == "TYPE") {
      for (const std::string& t : rest) {
        if (t != "F" && t != "I" && t != "U") return error("TYPE must be F, I or U");
      }
      types = rest;
    } else if (w[0] == "COUNT") {
      counts.clear();
      for (const std::string& s : rest) {
        std::size_t v = 0;
        if (!to_count(s, v) || v == 0) return error("COUNT must be a positive integer");
        counts.push_back(v);
      }
    } else if (w[0] == "WIDTH" || w[0] == "HEIGHT" || w[0] == "POINTS") {
      std::size_t v = 0;
      if (rest.size() != 1 || !to_count(rest[0], v)) {
        return error(w[0] + " must be a non-negative integer");
      }
      if (w[0] == "WIDTH") h.width = v, have_width = true;
      if (w[0] == "HEIGHT") h.height = v, have_height = true;
      if (w[0] == "POINTS") points = v, have_points = true;
    } else if (w[0] == "DATA") {
      if (rest.size() != 1 ||
          (rest[0] != "ascii" && rest[0] != "binary" && rest[0] != "binary_compressed")) {
        return error("DATA must be ascii, binary or binary_compressed");
      }
      h.data = rest[0];
      h.data_line = line_number;
    } else {
      return error("not a PCD header line: '" + line.substr(0, 40) + "'");
    }
  }
  if (h.data.empty()) return invalid_input(path + ": PCD header has no DATA line");
  if (names.empty()) return invalid_input(path + ": PCD header has no FIELDS");
  if (counts.empty()) counts.assign(names.size(), 1);
  if (sizes.size() != names.size() || types.size() != names.size() ||
      counts.size() != names.size()) {
    return invalid_input(path + ": PCD header: FIELDS, SIZE, TYPE and COUNT lengths differ");
  }
  if (!have_height && have_width) h.height = 1, have_height = true;  // PCD v.5 files
  if (!have_width || !have_height) {
    return invalid_input(path + ": PCD header needs WIDTH and HEIGHT");
  }
  std::size_t declared = 0;
  if (!multiply(h.width, h.height, declared)) {
    return invalid_input(path + ": PCD header: WIDTH x HEIGHT does not fit in 64 bits");
  }
  if (have_points && points != h.points()) {
    return invalid_input(path + ": PCD header: POINTS " + std::to_string(points) +
                         " != WIDTH x HEIGHT " + std::to_string(h.points()));
  }
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (types[k] == "F" && sizes[k] != 4 && sizes[k] != 8) {
      return invalid_input(path + ": PCD field '" + names[k] + "': float fields have SIZE 4 or 8");
    }
    h.fields.push_back({names[k], sizes[k], types[k][0], counts[k], h.point_bytes});
    std::size_t field_bytes = 0;
    if (!multiply(sizes[k], counts[k], field_bytes) ||
        __builtin_add_overflow(h.point_bytes, field_bytes, &h.point_bytes)) {
      return invalid_input(path + ": PCD header: COUNT of field '" + names[k] + "' is too large");
    }
  }
  if (!multiply(h.points(), h.point_bytes, h.data_bytes)) {
    return invalid_input(path + ": PCD header: " + std::to_string(h.points()) + " points of " +
                         std::to_string(h.point_bytes) + " bytes do not fit in 64 bits");
  }
  h.header_bytes = pos;
  return h;
}

double decode(const std::uint8_t* p, const PcdField& f) {
  switch (f.type) {
    case 'F':
      if (f.size == 4) {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      } else {
        double v;
        std::memcpy(&v, p, 8);
        return v;
      }
    case 'I': {
      std::int64_t v = 0;
      switch (f.size) {
        case 1: {
          std::int8_t x;
          std::memcpy(&x, p, 1);
          v = x;
          break;
        }
        case 2: {
          std::int16_t x;
          std::memcpy(&x, p, 2);
          v = x;
          break;
        }
        case 4: {
          std::int32_t x;
          std::memcpy(&x, p, 4);
          v = x;
          break;
        }
        default:
          std::memcpy(&v, p, 8);
      }
      return static_cast<double>(v);
    }
    default: {
      std::uint64_t v = 0;
      std::memcpy(&v, p, f.size);  // little-endian
      return static_cast<double>(v);
    }
  }
}

// LZF decompression (the format of PCD's binary_compressed data). False on corrupt input.
bool lzf_decompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out,
                    std::size_t out_size) {
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {  // literal run of ctrl + 1 bytes
      const std::size_t len = ctrl + 1;
      if (ip + len > in_size || op + len > out_size) return false;
      std::memcpy(out + op, in + ip, len);
      ip += len;
      op += len;
    } else {  // back reference
      std::size_t len = ctrl >> 5;
      std::size_t back = (ctrl & 0x1f) << 8;
      if (len == 7) {
        if (ip >= in_size) return false;
        len += in[ip++];
      }
      if (ip >= in_size) return false;
      back += in[ip++];
      len += 2;
      if (back + 1 > op || op + len > out_size) return false;
      const std::size_t ref = op - back - 1;
      for (std::size_t k = 0; k < len; ++k) out[op + k] = out[ref + k];
      op += len;
    }
  }
  return op == out_size;
}

const PcdField* find_field(const PcdHeader& h, bool (*named)(const std::string&)) {
  for (const PcdField& f : h.fields) {
    if (named(f.name)) return &f;
  }
  return nullptr;
}

bool is_x(const std::string& name) { return name == "x"; }
bool is_y(const std::string& name) { return name == "y"; }
bool is_z(const std::string& name) { return name == "z"; }

}  // namespace

Result<PointCloud> read_pcd(const std::string& path, const PcdReadOptions& options) {
  if (!std::filesystem::is_regular_file(path)) return io_error(path + ": no such file");
  std::ifstream file(path, std::ios::binary);
  if (!file) return io_error(path + ": cannot open file");
  std::ostringstream buffer;
  buffer << file.rdbuf();
  const std::string bytes = buffer.str();
  Result<PcdHeader> parsed = parse_header(bytes, path);
  if (!parsed.ok()) return parsed.status();
  const PcdHeader& h = *parsed;
  const PcdField* fx = find_field(h, is_x);
  const PcdField* fy = find_field(h, is_y);
  const PcdField* fz = find_field(h, is_z);
  if (!fx || !fy || !fz) return invalid_input(path + ": PCD has no x, y, z fields");
  if (fx->type != 'F' || fy->type != 'F' || fz->type != 'F') {
    return invalid_input(path + ": x, y, z must be float fields (TYPE F)");
  }
  const PcdField* fi = find_field(h, is_intensity_field);
  const PcdField* fd = find_field(h, is_doppler_field);
  const std::size_t n = h.points();

  // Bring every layout to "value k of point i" access.
  std::vector<std::uint8_t> records;  // binary: row-major records
  std::vector<std::uint8_t> columns;  // binary_compressed: field-major
  std::vector<std::size_t> column_start;
  std::vector<double> ascii;  // ascii: all values, point-major
  std::size_t values_per_point = 0;
  for (const PcdField& f : h.fields) values_per_point += f.count;
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data()) + h.header_bytes;
  const std::size_t available = bytes.size() - h.header_bytes;
  if (h.data == "binary") {
    if (available < h.data_bytes) {
      return invalid_input(path + ": binary PCD data truncated: " + std::to_string(available) +
                           " bytes for " + std::to_string(n) + " points of " +
                           std::to_string(h.point_bytes) + " bytes");
    }
  } else if (h.data == "binary_compressed") {
    std::uint32_t compressed = 0, uncompressed = 0;
    if (available < 8) return invalid_input(path + ": binary_compressed PCD has no size words");
    std::memcpy(&compressed, data, 4);
    std::memcpy(&uncompressed, data + 4, 4);
    // LZF turns at most 3 input bytes into 264 output bytes: a larger claim is corrupt, and is
    // refused before it is allocated.
    if (compressed > available - 8 || uncompressed != h.data_bytes ||
        uncompressed > 88 * static_cast<std::size_t>(compressed) + 32) {
      return invalid_input(path + ": binary_compressed PCD sizes do not match the header");
    }
    columns.resize(uncompressed);
    if (n > 0 && !lzf_decompress(data + 8, compressed, columns.data(), uncompressed)) {
      return invalid_input(path + ": corrupt LZF data");
    }
    std::size_t start = 0;
    for (const PcdField& f : h.fields) {
      column_start.push_back(start);
      start += n * f.size * f.count;
    }
  } else {
    std::istringstream in(bytes.substr(h.header_bytes));
    std::string line;
    std::size_t line_number = h.data_line;
    // Every value takes at least two bytes of text: reserve no more than the file can hold.
    ascii.reserve(std::min(n * values_per_point, available / 2));
    std::size_t rows = 0;
    while (rows < n && std::getline(in, line)) {
      ++line_number;
      const std::vector<std::string> w = words(line);
      if (w.empty()) continue;
      if (w.size() != values_per_point) {
        return invalid_input(path + ":" + std::to_string(line_number) + ": expected " +
                             std::to_string(values_per_point) + " values per point");
      }
      for (const std::string& v : w) {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (end == v.c_str() || *end != '\0') {
          return invalid_input(path + ":" + std::to_string(line_number) + ": '" + v +
                               "' is not a number");
        }
        ascii.push_back(x);
      }
      ++rows;
    }
    if (rows < n) {
      return invalid_input(path + ": ASCII PCD has " + std::to_string(rows) +
                           " points, header declares " + std::to_string(n));
    }
  }
  std::vector<std::size_t> ascii_index(h.fields.size(), 0);
  for (std::size_t k = 1; k < h.fields.size(); ++k) {
    ascii_index[k] = ascii_index[k - 1] + h.fields[k - 1].count;
  }
  auto value = [&](std::size_t i, const PcdField& f) {
    const std::size_t k = static_cast<std::size_t>(&f - h.fields.data());
    if (h.data == "ascii") {
      // Text values take the declared type, as a binary file would store them.
      const double v = ascii[i * values_per_point + ascii_index[k]];
      return f.type == 'F' && f.size == 4 ? static_cast<double>(static_cast<float>(v)) : v;
    }
    if (h.data == "binary") return decode(data + i * h.point_bytes + f.offset, f);
    return decode(columns.data() + column_start[k] + i * f.size * f.count, f);
  };

  PointCloud out;
  out.points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p(value(i, *fx), value(i, *fy), value(i, *fz));
    if (!p.allFinite()) {
      if (options.drop_non_finite) continue;
      return invalid_input(path + ": point " + std::to_string(i) +
                           " has a non-finite coordinate (organised clouds mark missing returns "
                           "so: PcdReadOptions::drop_non_finite, or `concord register "
                           "--drop-non-finite`, drops them)");
    }
    out.points.push_back(p);
    if (fi) out.intensity.push_back(static_cast<float>(value(i, *fi)));
    if (fd) out.doppler.push_back(static_cast<float>(value(i, *fd)));
  }
  if (Status s = out.validate(path); !s.ok()) return s;
  return out;
}

Status write_pcd(const PointCloud& cloud, const std::string& path) {
  if (Status s = cloud.validate(path); !s.ok()) return s;
  std::ofstream file(path, std::ios::binary);
  if (!file) return io_error(path + ": cannot open for writing");
  std::string fields = "x y z", sizes = "4 4 4", types = "F F F", counts = "1 1 1";
  if (cloud.has_intensity()) fields += " intensity", sizes += " 4", types += " F", counts += " 1";
  if (cloud.has_doppler()) fields += " doppler", sizes += " 4", types += " F", counts += " 1";
  file << "# .PCD v0.7 - Point Cloud Data file format (written by concord)\nVERSION 0.7\n"
       << "FIELDS " << fields << "\nSIZE " << sizes << "\nTYPE " << types << "\nCOUNT " << counts
       << "\nWIDTH " << cloud.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
       << "POINTS " << cloud.size() << "\nDATA binary\n";
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    float record[5];
    std::size_t k = 0;
    for (int c = 0; c < 3; ++c) record[k++] = static_cast<float>(cloud.points[i][c]);
    if (cloud.has_intensity()) record[k++] = cloud.intensity[i];
    if (cloud.has_doppler()) record[k++] = cloud.doppler[i];
    file.write(reinterpret_cast<const char*>(record), static_cast<std::streamsize>(4 * k));
  }
  if (!file) return io_error(path + ": write error");
  return ok_status();
}

}  // namespace concord::io
