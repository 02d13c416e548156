#include "concord/io/trajectory.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "concord/geometry/se3.h"

namespace concord::io {
namespace {

// Splits on spaces/tabs/commas-free whitespace and parses every token as a double.
bool parse_numbers(const std::string& line, std::vector<double>& out) {
  out.clear();
  const char* p = line.data();
  const char* end = line.data() + line.size();
  while (p < end) {
    while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
    if (p >= end) break;
    double v = 0.0;
    const auto r = std::from_chars(p, end, v);
    if (r.ec != std::errc()) return false;
    p = r.ptr;
    if (p < end && *p != ' ' && *p != '\t' && *p != '\r') return false;
    out.push_back(v);
  }
  return true;
}

bool is_blank_or_comment(const std::string& line) {
  for (const char c : line) {
    if (c == '#') return true;
    if (c != ' ' && c != '\t' && c != '\r') return false;
  }
  return true;
}

std::string format(double v) {
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return std::string(buffer, r.ptr);
}

template <class LineHandler>
Status for_each_line(const std::string& path, LineHandler&& handle) {
  std::ifstream file(path);
  if (!file) return io_error(path + ": cannot open file");
  std::string line;
  std::size_t number = 0;
  std::vector<double> values;
  while (std::getline(file, line)) {
    ++number;
    if (is_blank_or_comment(line)) continue;
    const std::string where = path + ":" + std::to_string(number) + ": ";
    if (!parse_numbers(line, values)) return invalid_input(where + "not a list of numbers");
    for (const double v : values) {
      if (!std::isfinite(v)) return invalid_input(where + "non-finite value");
    }
    if (Status s = handle(where, values); !s.ok()) return s;
  }
  if (file.bad()) return io_error(path + ": read error");
  return ok_status();
}

Status check_increasing(const std::string& where, double previous, double t, bool first) {
  if (!first && !(t > previous)) {
    return invalid_input(where + "timestamp " + format(t) + " is not after " + format(previous));
  }
  return ok_status();
}

}  // namespace

Result<Trajectory> read_tum(const std::string& path) {
  Trajectory out;
  const Status s = for_each_line(path, [&](const std::string& where, const std::vector<double>& v) {
    if (v.size() != 8) {
      return invalid_input(where + "expected 8 values 't tx ty tz qx qy qz qw', got " +
                           std::to_string(v.size()));
    }
    if (Status c = check_increasing(where, out.empty() ? 0.0 : out.back().time, v[0], out.empty());
        !c.ok()) {
      return c;
    }
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 0.01) {
      return invalid_input(where + "quaternion norm " + format(q.norm()) + " is not 1");
    }
    q.normalize();
    StampedPose pose;
    pose.time = v[0];
    pose.T_world_sensor.linear() = q.toRotationMatrix();
    pose.T_world_sensor.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    out.push_back(pose);
    return ok_status();
  });
  if (!s.ok()) return s;
  return out;
}

Status write_tum(const Trajectory& trajectory, const std::string& path) {
  std::ofstream file(path);
  if (!file) return io_error(path + ": cannot open for writing");
  file << "# timestamp tx ty tz qx qy qz qw (T_world_sensor)\n";
  for (const StampedPose& p : trajectory) {
    const Eigen::Quaterniond q(p.T_world_sensor.linear());
    const Eigen::Vector3d t = p.T_world_sensor.translation();
    file << format(p.time) << ' ' << format(t.x()) << ' ' << format(t.y()) << ' '
         << format(t.z()) << ' ' << format(q.x()) << ' ' << format(q.y()) << ' '
         << format(q.z()) << ' ' << format(q.w()) << '\n';
  }
  if (!file) return io_error(path + ": write error");
  return ok_status();
}

Result<Trajectory> read_kitti(const std::string& path, const std::vector<double>* times) {
  Trajectory out;
  const Status s = for_each_line(path, [&](const std::string& where, const std::vector<double>& v) {
    if (v.size() != 12) {
      return invalid_input(where + "expected 12 values (row-major 3x4 pose), got " +
                           std::to_string(v.size()));
    }
    Eigen::Matrix3d r;
    r << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
    if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3 ||
        r.determinant() < 0.0) {
      return invalid_input(where + "the 3x3 block is not a rotation");
    }
    StampedPose pose;
    const std::size_t index = out.size();
    if (times) {
      if (index >= times->size()) {
        return invalid_input(where + "more poses than timestamps (" +
                             std::to_string(times->size()) + ")");
      }
      pose.time = (*times)[index];
    } else {
      pose.time = static_cast<double>(index);
    }
    pose.T_world_sensor.linear() = geometry::project_to_rotation(r);
    pose.T_world_sensor.translation() = Eigen::Vector3d(v[3], v[7], v[11]);
    out.push_back(pose);
    return ok_status();
  });
  if (!s.ok()) return s;
  if (times && out.size() != times->size()) {
    return invalid_input(path + ": " + std::to_string(out.size()) + " poses but " +
                         std::to_string(times->size()) + " timestamps");
  }
  return out;
}

Status write_kitti(const Trajectory& trajectory, const std::string& path) {
  std::ofstream file(path);
  if (!file) return io_error(path + ": cannot open for writing");
  for (const StampedPose& p : trajectory) {
    const Eigen::Matrix4d m = p.T_world_sensor.matrix();
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 4; ++col) {
        file << format(m(row, col)) << (row == 2 && col == 3 ? '\n' : ' ');
      }
    }
  }
  if (!file) return io_error(path + ": write error");
  return ok_status();
}

Result<std::vector<double>> read_times(const std::string& path) {
  std::vector<double> out;
  const Status s = for_each_line(path, [&](const std::string& where, const std::vector<double>& v) {
    if (v.size() != 1) return invalid_input(where + "expected one timestamp per line");
    if (Status c = check_increasing(where, out.empty() ? 0.0 : out.back(), v[0], out.empty());
        !c.ok()) {
      return c;
    }
    out.push_back(v[0]);
    return ok_status();
  });
  if (!s.ok()) return s;
  return out;
}

Status write_times(const std::vector<double>& times, const std::string& path) {
  std::ofstream file(path);
  if (!file) return io_error(path + ": cannot open for writing");
  for (const double t : times) file << format(t) << '\n';
  if (!file) return io_error(path + ": write error");
  return ok_status();
}

}  // namespace concord::io
