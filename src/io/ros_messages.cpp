#include "concord/io/ros_messages.h"

#include <cmath>
#include <cstring>
#include <sstream>

#include "concord/io/scan_io.h"
#include "little_endian.h"

namespace concord::io {
namespace {

// Reads a serialised message front to back; every read checks the bytes are there.
class MessageCursor {
 public:
  MessageCursor(const std::vector<std::uint8_t>& data, const std::string& where)
      : data_(data), where_(where) {}

  Status u8(std::uint8_t* out, const char* what) { return copy(out, 1, what); }
  Status u32(std::uint32_t* out, const char* what) {
    std::uint8_t b[4] = {};
    if (Status s = copy(b, 4, what); !s.ok()) return s;
    *out = load_le32(b);
    return ok_status();
  }
  Status f64(double* out, const char* what) {
    std::uint8_t b[8] = {};
    if (Status s = copy(b, 8, what); !s.ok()) return s;
    const std::uint64_t bits = load_le64(b);
    std::memcpy(out, &bits, 8);
    return ok_status();
  }
  Status string(std::string* out, const char* what) {
    std::uint32_t n = 0;
    if (Status s = u32(&n, what); !s.ok()) return s;
    if (n > remaining()) return cut_off(what);
    out->assign(reinterpret_cast<const char*>(data_.data() + pos_), n);
    pos_ += n;
    return ok_status();
  }
  // A uint8[] array: its bytes stay in the message; returns where they start.
  Status byte_array(std::size_t* start, std::size_t* size, const char* what) {
    std::uint32_t n = 0;
    if (Status s = u32(&n, what); !s.ok()) return s;
    if (n > remaining()) return cut_off(what);
    *start = pos_;
    *size = n;
    pos_ += n;
    return ok_status();
  }
  Status header(RosHeader* h) {
    if (Status s = u32(&h->seq, "header.seq"); !s.ok()) return s;
    if (Status s = u32(&h->sec, "header.stamp"); !s.ok()) return s;
    if (Status s = u32(&h->nsec, "header.stamp"); !s.ok()) return s;
    if (h->nsec >= 1000000000u) {
      return invalid_input(where_ + ": header.stamp has " + std::to_string(h->nsec) +
                           " nanoseconds (at most 999999999)");
    }
    return string(&h->frame_id, "header.frame_id");
  }
  // The message must end here: extra bytes mean another definition than the decoder's.
  Status at_end(const std::string& type) const {
    if (remaining() == 0) return ok_status();
    return invalid_input(where_ + ": " + std::to_string(remaining()) +
                         " bytes left after a whole " + type +
                         " (the message has another definition)");
  }
  std::size_t remaining() const { return data_.size() - pos_; }
  const std::string& where() const { return where_; }

 private:
  Status copy(void* out, std::size_t n, const char* what) {
    if (n > remaining()) return cut_off(what);
    std::memcpy(out, data_.data() + pos_, n);
    pos_ += n;
    return ok_status();
  }
  Status cut_off(const char* what) const {
    return invalid_input(where_ + ": the message ends inside " + std::string(what) + " (" +
                         std::to_string(data_.size()) + " bytes)");
  }

  const std::vector<std::uint8_t>& data_;
  const std::string& where_;
  std::size_t pos_ = 0;
};

// sensor_msgs/PointField datatypes.
std::size_t datatype_size(std::uint8_t datatype) {
  switch (datatype) {
    case 1:  // INT8
    case 2:  // UINT8
      return 1;
    case 3:  // INT16
    case 4:  // UINT16
      return 2;
    case 5:  // INT32
    case 6:  // UINT32
    case 7:  // FLOAT32
      return 4;
    case 8:  // FLOAT64
      return 8;
    default:
      return 0;
  }
}

double load_value(const std::uint8_t* p, std::uint8_t datatype, bool big_endian) {
  std::uint8_t b[8];
  const std::size_t n = datatype_size(datatype);
  for (std::size_t k = 0; k < n; ++k) b[k] = big_endian ? p[n - 1 - k] : p[k];
  std::uint64_t u = 0;
  for (std::size_t k = n; k-- > 0;) u = u << 8 | b[k];
  switch (datatype) {
    case 1:
      return static_cast<std::int8_t>(u);
    case 2:
      return static_cast<std::uint8_t>(u);
    case 3:
      return static_cast<std::int16_t>(u);
    case 4:
      return static_cast<std::uint16_t>(u);
    case 5:
      return static_cast<std::int32_t>(u);
    case 6:
      return static_cast<std::uint32_t>(u);
    case 7: {
      const auto bits = static_cast<std::uint32_t>(u);
      float f;
      std::memcpy(&f, &bits, 4);
      return f;
    }
    default: {
      double d;
      std::memcpy(&d, &u, 8);
      return d;
    }
  }
}

struct PointField {
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;
  std::uint32_t count = 0;
};

// The first meaningful line of a message definition (comments and blank lines skipped).
std::string first_field_line(const std::string& definition) {
  std::istringstream in(definition);
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    const auto begin = line.find_first_not_of(" \t\r");
    if (begin == std::string::npos) continue;
    const auto end = line.find_last_not_of(" \t\r");
    return line.substr(begin, end - begin + 1);
  }
  return "";
}

Status read_pose(MessageCursor& in, Eigen::Isometry3d* pose) {
  double v[7];
  for (double& x : v) {
    if (Status s = in.f64(&x, "the pose"); !s.ok()) return s;
  }
  for (const double x : v) {
    if (!std::isfinite(x)) return invalid_input(in.where() + ": the pose has a non-finite value");
  }
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);  // x y z w on the wire
  if (std::abs(q.norm() - 1.0) > 0.01) {
    return invalid_input(in.where() + ": the orientation quaternion has norm " +
                         std::to_string(q.norm()) + " (a rotation has norm 1)");
  }
  q.normalize();
  pose->setIdentity();
  pose->linear() = q.toRotationMatrix();
  pose->translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return ok_status();
}

Status skip_f64(MessageCursor& in, int n, const char* what) {
  double unused;
  for (int k = 0; k < n; ++k) {
    if (Status s = in.f64(&unused, what); !s.ok()) return s;
  }
  return ok_status();
}

}  // namespace

Result<RosPointCloud> decode_point_cloud2(const std::vector<std::uint8_t>& data,
                                          const std::string& where) {
  MessageCursor in(data, where);
  RosPointCloud out;
  if (Status s = in.header(&out.header); !s.ok()) return s;
  std::uint32_t height = 0, width = 0, field_count = 0;
  if (Status s = in.u32(&height, "height"); !s.ok()) return s;
  if (Status s = in.u32(&width, "width"); !s.ok()) return s;
  if (Status s = in.u32(&field_count, "fields"); !s.ok()) return s;
  if (field_count > in.remaining() / 13) {  // each field takes at least 13 bytes
    return invalid_input(where + ": " + std::to_string(field_count) +
                         " fields cannot fit in the message");
  }
  std::vector<PointField> fields(field_count);
  for (PointField& f : fields) {
    if (Status s = in.string(&f.name, "fields[].name"); !s.ok()) return s;
    if (Status s = in.u32(&f.offset, "fields[].offset"); !s.ok()) return s;
    if (Status s = in.u8(&f.datatype, "fields[].datatype"); !s.ok()) return s;
    if (Status s = in.u32(&f.count, "fields[].count"); !s.ok()) return s;
  }
  std::uint8_t big_endian = 0, dense = 0;
  std::uint32_t point_step = 0, row_step = 0;
  std::size_t data_start = 0, data_size = 0;
  if (Status s = in.u8(&big_endian, "is_bigendian"); !s.ok()) return s;
  if (Status s = in.u32(&point_step, "point_step"); !s.ok()) return s;
  if (Status s = in.u32(&row_step, "row_step"); !s.ok()) return s;
  if (Status s = in.byte_array(&data_start, &data_size, "data"); !s.ok()) return s;
  if (Status s = in.u8(&dense, "is_dense"); !s.ok()) return s;
  if (Status s = in.at_end("sensor_msgs/PointCloud2"); !s.ok()) return s;

  // Which field feeds what: x, y, z, Doppler, intensity.
  const PointField* used[5] = {nullptr, nullptr, nullptr, nullptr, nullptr};
  for (const PointField& f : fields) {
    int role = -1;
    if (f.name == "x") role = 0;
    if (f.name == "y") role = 1;
    if (f.name == "z") role = 2;
    if (is_doppler_field(f.name)) role = 3;
    if (is_intensity_field(f.name)) role = 4;
    if (role < 0) continue;
    if (used[role] != nullptr) {
      static const char* const kRoleNames[5] = {"x", "y", "z", "Doppler", "intensity"};
      return invalid_input(where + ": fields '" + used[role]->name + "' and '" + f.name +
                           "' both give the " + kRoleNames[role]);
    }
    const std::size_t size = datatype_size(f.datatype);
    if (size == 0) {
      return invalid_input(where + ": field '" + f.name + "' has unknown datatype " +
                           std::to_string(f.datatype));
    }
    if (f.count != 1) {
      return invalid_input(where + ": field '" + f.name + "' has count " + std::to_string(f.count) +
                           " (one value per point expected)");
    }
    if (static_cast<std::uint64_t>(f.offset) + size > point_step) {
      return invalid_input(where + ": field '" + f.name + "' at offset " +
                           std::to_string(f.offset) + " does not fit in point_step " +
                           std::to_string(point_step));
    }
    used[role] = &f;
  }
  if (used[0] == nullptr || used[1] == nullptr || used[2] == nullptr) {
    std::string names;
    for (const PointField& f : fields) names += (names.empty() ? "" : ", ") + f.name;
    return invalid_input(where + ": the cloud has no x, y, z fields (it has: " +
                         (names.empty() ? "none" : names) + ")");
  }
  const std::uint64_t points = static_cast<std::uint64_t>(height) * width;
  if (points > 0) {
    if (static_cast<std::uint64_t>(width) * point_step > row_step) {
      return invalid_input(where + ": row_step " + std::to_string(row_step) + " is less than " +
                           std::to_string(width) + " points of " + std::to_string(point_step) +
                           " bytes");
    }
    const std::uint64_t needed = static_cast<std::uint64_t>(height - 1) * row_step +
                                 static_cast<std::uint64_t>(width) * point_step;
    if (needed > data_size) {
      return invalid_input(where + ": " + std::to_string(height) + " x " + std::to_string(width) +
                           " points need " + std::to_string(needed) +
                           " data bytes, the message has " + std::to_string(data_size));
    }
  }

  if (points == 0) return out;  // (a height of 4e9 rows of width 0 is no loop to run)
  const bool swap = big_endian != 0;
  PointCloud& cloud = out.cloud;
  cloud.points.reserve(points);
  for (std::uint32_t r = 0; r < height; ++r) {
    for (std::uint32_t c = 0; c < width; ++c) {
      const std::uint8_t* p = data.data() + data_start + static_cast<std::size_t>(r) * row_step +
                              static_cast<std::size_t>(c) * point_step;
      double v[5] = {0, 0, 0, 0, 0};
      bool finite = true;
      for (int k = 0; k < 5; ++k) {
        if (used[k] == nullptr) continue;
        v[k] = load_value(p + used[k]->offset, used[k]->datatype, swap);
        // Doppler and intensity are stored as float: a double beyond its range is non-finite.
        finite = finite && std::isfinite(k < 3 ? v[k] : static_cast<float>(v[k]));
      }
      if (!finite) {
        ++out.dropped_non_finite;
        continue;
      }
      cloud.points.emplace_back(v[0], v[1], v[2]);
      if (used[3] != nullptr) cloud.doppler.push_back(static_cast<float>(v[3]));
      if (used[4] != nullptr) cloud.intensity.push_back(static_cast<float>(v[4]));
    }
  }
  return out;
}

bool starts_with_header(const BagConnection& connection) {
  if (connection.type == "std_msgs/Header") return true;
  const std::string line = first_field_line(connection.message_definition);
  std::istringstream words(line);
  std::string type, name;
  words >> type >> name;
  return (type == "Header" || type == "std_msgs/Header") && name == "header";
}

Result<RosHeader> decode_leading_header(const std::vector<std::uint8_t>& data,
                                        const std::string& where) {
  MessageCursor in(data, where);
  RosHeader h;
  if (Status s = in.header(&h); !s.ok()) return s;
  return h;
}

bool is_stamped_pose_type(const std::string& type) {
  return type == "geometry_msgs/PoseStamped" || type == "geometry_msgs/PoseWithCovarianceStamped" ||
         type == "geometry_msgs/TransformStamped" || type == "nav_msgs/Odometry";
}

Result<RosStampedPose> decode_stamped_pose(const std::string& type,
                                           const std::vector<std::uint8_t>& data,
                                           const std::string& where) {
  if (!is_stamped_pose_type(type)) {
    return invalid_argument(where + ": " + type +
                            " is not a stamped pose (PoseStamped, PoseWithCovarianceStamped, "
                            "TransformStamped or Odometry)");
  }
  MessageCursor in(data, where);
  RosStampedPose out;
  if (Status s = in.header(&out.header); !s.ok()) return s;
  std::string child_frame;
  if (type == "geometry_msgs/TransformStamped" || type == "nav_msgs/Odometry") {
    if (Status s = in.string(&child_frame, "child_frame_id"); !s.ok()) return s;
  }
  if (Status s = read_pose(in, &out.pose); !s.ok()) return s;
  if (type == "geometry_msgs/PoseWithCovarianceStamped" || type == "nav_msgs/Odometry") {
    if (Status s = skip_f64(in, 36, "the pose covariance"); !s.ok()) return s;
  }
  if (type == "nav_msgs/Odometry") {
    if (Status s = skip_f64(in, 6 + 36, "the twist"); !s.ok()) return s;
  }
  if (Status s = in.at_end(type); !s.ok()) return s;
  return out;
}

}  // namespace concord::io
