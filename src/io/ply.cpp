#include "concord/io/ply.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace concord::io {
namespace {

// Byte size of a PLY scalar type name (both the classic and the sized spellings), 0 if unknown.
int scalar_size(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "int32" || type == "uint32") return 4;
  if (type == "float" || type == "float32") return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

// Decodes one little-endian scalar of the given type to double.
double decode(const std::string& type, const unsigned char* bytes) {
  auto load = [bytes](auto value) {
    std::memcpy(&value, bytes, sizeof(value));
    return static_cast<double>(value);
  };
  if (type == "char" || type == "int8") return load(std::int8_t{});
  if (type == "uchar" || type == "uint8") return load(std::uint8_t{});
  if (type == "short" || type == "int16") return load(std::int16_t{});
  if (type == "ushort" || type == "uint16") return load(std::uint16_t{});
  if (type == "int" || type == "int32") return load(std::int32_t{});
  if (type == "uint" || type == "uint32") return load(std::uint32_t{});
  if (type == "float" || type == "float32") return load(float{});
  return load(double{});
}

struct Property {
  std::string name, type;
  bool is_list = false;
  std::string count_type;  // list properties: the type of the element count
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

}  // namespace

Result<std::vector<Eigen::Vector3d>> read_ply_vertices(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return io_error(path + ": cannot open");
  std::string line;
  std::size_t line_no = 0;
  auto header_error = [&](const std::string& what) {
    return invalid_input(path + ": line " + std::to_string(line_no) + ": " + what);
  };
  if (!std::getline(in, line) || (++line_no, line != "ply" && line != "ply\r")) {
    return header_error("not a PLY file (first line must be 'ply')");
  }
  std::string format;
  std::vector<Element> elements;
  bool ended = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      ended = true;
      break;
    }
    if (keyword == "format") {
      std::string version;
      words >> format >> version;
      if (format != "ascii" && format != "binary_little_endian") {
        return header_error("format '" + format +
                            "' is not supported (ascii and binary_little_endian are)");
      }
    } else if (keyword == "element") {
      Element e;
      long long count = -1;
      if (!(words >> e.name >> count) || count < 0) return header_error("bad element line");
      e.count = static_cast<std::size_t>(count);
      elements.push_back(e);
    } else if (keyword == "property") {
      if (elements.empty()) return header_error("property before any element");
      Property p;
      std::string type;
      words >> type;
      if (type == "list") {
        p.is_list = true;
        words >> p.count_type >> p.type >> p.name;
        if (scalar_size(p.count_type) == 0)
          return header_error("unknown type '" + p.count_type + "'");
      } else {
        p.type = type;
        words >> p.name;
      }
      if (scalar_size(p.type) == 0) return header_error("unknown type '" + p.type + "'");
      if (p.name.empty()) return header_error("property without a name");
      elements.back().properties.push_back(p);
    } else {
      return header_error("unknown header keyword '" + keyword + "'");
    }
  }
  if (!ended) return invalid_input(path + ": no end_header");
  if (format.empty()) return invalid_input(path + ": no format line");

  std::size_t vertex_index = elements.size();
  for (std::size_t e = 0; e < elements.size(); ++e) {
    if (elements[e].name == "vertex") vertex_index = e;
  }
  if (vertex_index == elements.size()) return invalid_input(path + ": no 'element vertex'");
  const Element& vertex = elements[vertex_index];
  int axis_of[3] = {-1, -1, -1};
  for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
    const Property& p = vertex.properties[k];
    for (int a = 0; a < 3; ++a) {
      if (p.name == std::string(1, static_cast<char>('x' + a))) {
        if (p.is_list) return invalid_input(path + ": vertex property " + p.name + " is a list");
        axis_of[a] = static_cast<int>(k);
      }
    }
  }
  for (int a = 0; a < 3; ++a) {
    if (axis_of[a] < 0) {
      return invalid_input(path + ": vertex element has no property " +
                           std::string(1, static_cast<char>('x' + a)));
    }
  }

  std::vector<Eigen::Vector3d> points;
  points.reserve(std::min<std::size_t>(vertex.count, 1u << 24));
  auto check_point = [&](const Eigen::Vector3d& p, std::size_t index) -> Status {
    if (!p.allFinite()) {
      return invalid_input(path + ": vertex " + std::to_string(index) + " is not finite");
    }
    return ok_status();
  };
  if (format == "ascii") {
    // Elements before the vertices: one line per item.
    for (std::size_t e = 0; e < vertex_index; ++e) {
      for (std::size_t i = 0; i < elements[e].count; ++i) {
        if (!std::getline(in, line))
          return invalid_input(path + ": file ends inside element " + elements[e].name);
        ++line_no;
      }
    }
    for (std::size_t i = 0; i < vertex.count; ++i) {
      if (!std::getline(in, line)) {
        return invalid_input(path + ": file ends after " + std::to_string(i) + " of " +
                             std::to_string(vertex.count) + " vertices");
      }
      ++line_no;
      std::istringstream values(line);
      Eigen::Vector3d p;
      for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
        std::string token;
        if (!(values >> token)) {
          return invalid_input(path + ": line " + std::to_string(line_no) + ": expected " +
                               std::to_string(vertex.properties.size()) + " values");
        }
        if (vertex.properties[k].is_list) {
          return invalid_input(path + ": list properties in vertices are not supported");
        }
        for (int a = 0; a < 3; ++a) {
          if (axis_of[a] != static_cast<int>(k)) continue;
          char* end = nullptr;
          p[a] = std::strtod(token.c_str(), &end);
          if (end == token.c_str() || *end != '\0') {
            return invalid_input(path + ": line " + std::to_string(line_no) + ": '" + token +
                                 "' is not a number");
          }
        }
      }
      if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) {
        return invalid_input(path + ": line " + std::to_string(line_no) + ": vertex is not finite");
      }
      points.push_back(p);
    }
    return points;
  }

  // binary_little_endian. Elements before the vertices must have fixed-size records (no lists).
  for (std::size_t e = 0; e < vertex_index; ++e) {
    std::size_t record = 0;
    for (const Property& p : elements[e].properties) {
      if (p.is_list) {
        return invalid_input(path + ": binary element '" + elements[e].name +
                             "' with list properties before the vertices is not supported");
      }
      record += static_cast<std::size_t>(scalar_size(p.type));
    }
    in.seekg(static_cast<std::streamoff>(record * elements[e].count), std::ios::cur);
  }
  std::size_t record = 0;
  std::vector<std::size_t> offset(vertex.properties.size());
  for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
    if (vertex.properties[k].is_list) {
      return invalid_input(path + ": list properties in vertices are not supported");
    }
    offset[k] = record;
    record += static_cast<std::size_t>(scalar_size(vertex.properties[k].type));
  }
  std::vector<unsigned char> buffer(record);
  for (std::size_t i = 0; i < vertex.count; ++i) {
    if (!in.read(reinterpret_cast<char*>(buffer.data()), static_cast<std::streamsize>(record))) {
      return invalid_input(path + ": file ends after " + std::to_string(i) + " of " +
                           std::to_string(vertex.count) + " vertices");
    }
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) {
      const auto k = static_cast<std::size_t>(axis_of[a]);
      p[a] = decode(vertex.properties[k].type, buffer.data() + offset[k]);
    }
    if (Status s = check_point(p, i); !s.ok()) return s;
    points.push_back(p);
  }
  return points;
}

Status write_ply_vertices(const std::vector<Eigen::Vector3d>& points, const std::string& path) {
  std::ofstream out(path);
  if (!out) return io_error(path + ": cannot open for writing");
  out << "ply\nformat ascii 1.0\ncomment written by concord\nelement vertex " << points.size()
      << "\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  for (const Eigen::Vector3d& p : points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  if (!out) return io_error(path + ": write failed");
  return ok_status();
}

}  // namespace concord::io
