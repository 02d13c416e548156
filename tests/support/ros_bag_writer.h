// Builds small ROS 1 bags (format 2.0) byte by byte for the bag reader's tests, from the format's
// description (wiki.ros.org/Bags/Format/2.0) and roscpp's serialisation, not from concord's
// reader: records of a header (length-prefixed "name=value" fields) and length-prefixed data; one
// chunk holding the connection records and then the messages; the index section after it (the
// connection records again), located by the bag header's index_pos. Also: a bag's chunks
// recompressed by a command-line encoder, for the decompressors' tests.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

namespace concord::test {

inline std::string le32(std::uint32_t v) {
  std::string s(4, '\0');
  for (int k = 0; k < 4; ++k) s[k] = static_cast<char>(v >> (8 * k) & 0xff);
  return s;
}
inline std::string le64(std::uint64_t v) {
  return le32(static_cast<std::uint32_t>(v)) + le32(v >> 32);
}
inline std::string f64(double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, 8);
  return le64(bits);
}
inline std::string f32(float v) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, 4);
  return le32(bits);
}
inline std::string ros_string(const std::string& s) {
  return le32(static_cast<std::uint32_t>(s.size())) + s;
}
inline std::string ros_header(std::uint32_t seq, std::uint32_t sec, std::uint32_t nsec,
                              const std::string& frame = "radar") {
  return le32(seq) + le32(sec) + le32(nsec) + ros_string(frame);
}

struct TestPointField {
  std::string name;
  std::uint32_t offset;
  std::uint8_t datatype;  // 7 float32, 8 float64, 4 uint16, ...
};
// sensor_msgs/PointCloud2 around already-packed point records (`data`).
inline std::string point_cloud2(const std::string& header, std::uint32_t height,
                                std::uint32_t width, const std::vector<TestPointField>& fields,
                                std::uint32_t point_step, std::uint32_t row_step,
                                const std::string& data, bool big_endian = false) {
  std::string m =
      header + le32(height) + le32(width) + le32(static_cast<std::uint32_t>(fields.size()));
  for (const TestPointField& f : fields) {
    m += ros_string(f.name) + le32(f.offset) + static_cast<char>(f.datatype) + le32(1);
  }
  m += static_cast<char>(big_endian ? 1 : 0) + le32(point_step) + le32(row_step);
  m += ros_string(data) + static_cast<char>(1);
  return m;
}
// x y z float32 at 0 / 4 / 8, velocity float32 at 12: the common radar layout.
inline std::string radar_cloud(const std::string& header,
                               const std::vector<std::vector<float>>& xyzv) {
  std::string data;
  for (const auto& p : xyzv) {
    for (const float v : p) data += f32(v);
  }
  return point_cloud2(header, 1, static_cast<std::uint32_t>(xyzv.size()),
                      {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}, {"velocity", 12, 7}}, 16,
                      16 * static_cast<std::uint32_t>(xyzv.size()), data);
}
// geometry_msgs/Pose: position then orientation x y z w.
inline std::string ros_pose(double x, double y, double z, double qx, double qy, double qz,
                            double qw) {
  return f64(x) + f64(y) + f64(z) + f64(qx) + f64(qy) + f64(qz) + f64(qw);
}

struct TestConnection {
  std::uint32_t id;
  std::string topic;
  std::string type;
  std::string definition = "";
};
struct TestMessage {
  std::uint32_t conn;
  std::uint32_t sec, nsec;  // receive time
  std::string data;
};

inline std::string bag_field(const std::string& name, const std::string& value) {
  return ros_string(name + "=" + value);
}
inline std::string bag_record(const std::string& header, const std::string& data) {
  return ros_string(header) + ros_string(data);
}
inline std::string connection_record(const TestConnection& c) {
  const std::string header =
      bag_field("op", "\x07") + bag_field("conn", le32(c.id)) + bag_field("topic", c.topic);
  const std::string body = bag_field("topic", c.topic) + bag_field("type", c.type) +
                           bag_field("md5sum", std::string(32, '0')) +
                           bag_field("message_definition", c.definition) +
                           bag_field("callerid", "/test");
  return bag_record(header, body);
}

// The whole bag. `indexed` false leaves index_pos 0 and no index section (a recording that was
// interrupted before the bag was closed).
inline std::string make_bag(const std::vector<TestConnection>& connections,
                            const std::vector<TestMessage>& messages, bool indexed = true,
                            const std::string& compression = "none") {
  std::string chunk;
  for (const TestConnection& c : connections) chunk += connection_record(c);
  for (const TestMessage& m : messages) {
    chunk += bag_record(bag_field("op", "\x02") + bag_field("conn", le32(m.conn)) +
                            bag_field("time", le32(m.sec) + le32(m.nsec)),
                        m.data);
  }
  const std::string chunk_record =
      bag_record(bag_field("op", "\x05") + bag_field("compression", compression) +
                     bag_field("size", le32(static_cast<std::uint32_t>(chunk.size()))),
                 chunk);
  const std::string magic = "#ROSBAG V2.0\n";
  // The bag header's length does not depend on index_pos's value: build it once to measure.
  const auto bag_header = [&](std::uint64_t index_pos) {
    return bag_record(
        bag_field("op", "\x03") + bag_field("index_pos", le64(index_pos)) +
            bag_field("conn_count", le32(static_cast<std::uint32_t>(connections.size()))) +
            bag_field("chunk_count", le32(1)),
        std::string(16, ' '));
  };
  const std::uint64_t index_pos = magic.size() + bag_header(0).size() + chunk_record.size();
  std::string bag = magic + bag_header(indexed ? index_pos : 0) + chunk_record;
  if (indexed) {
    for (const TestConnection& c : connections) bag += connection_record(c);
  }
  return bag;
}

inline std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// `bytes` through a Debian command-line encoder (bzip2, lz4: installed by scripts/install-deps
// as the tests' independent oracle), e.g. "bzip2 -c -1".
inline std::string encode_with(const std::string& command, const std::string& bytes) {
  const std::filesystem::path in =
      std::filesystem::temp_directory_path() / ("concord_encode_" + std::to_string(getpid()));
  const std::filesystem::path out = in.string() + ".out";
  std::ofstream(in, std::ios::binary | std::ios::trunc) << bytes;
  const int rc = std::system((command + " < " + in.string() + " > " + out.string()).c_str());
  EXPECT_EQ(rc, 0) << command << " failed (scripts/install-deps installs it)";
  const std::string encoded = file_bytes(out.string());
  std::filesystem::remove(in);
  std::filesystem::remove(out);
  return encoded;
}

inline std::uint32_t u32_at(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = v << 8 | static_cast<std::uint8_t>(s[at + k]);
  return v;
}

// The bag with each chunk's records compressed by `encode` and its header saying so (compression
// and the uncompressed size), everything else copied, and the bag header's index_pos moved to
// where the index section now starts. A test-side walk of the records, not concord's reader.
inline std::string recompress_bag(const std::string& bag, const std::string& compression,
                                  const std::function<std::string(const std::string&)>& encode) {
  const std::size_t magic = 13;
  std::string out = bag.substr(0, magic);
  std::size_t index_pos_field = 0;  // where in `out` the bag header's index_pos value sits
  std::uint64_t old_index_pos = 0, new_index_pos = 0;
  for (std::size_t at = magic; at < bag.size();) {
    if (at == old_index_pos) new_index_pos = out.size();
    const std::uint32_t header_size = u32_at(bag, at);
    const std::string header = bag.substr(at + 4, header_size);
    const std::uint32_t data_size = u32_at(bag, at + 4 + header_size);
    const std::string data = bag.substr(at + 8 + header_size, data_size);
    const std::size_t op = header.find("op=");
    const char kind = header[op + 3];
    if (kind == '\x03') {
      const std::size_t field = header.find("index_pos=") + 10;
      old_index_pos = u32_at(header, field) | static_cast<std::uint64_t>(u32_at(header, field + 4))
                                                  << 32;
      index_pos_field = out.size() + 4 + field;
      out += bag.substr(at, 8 + header_size + data_size);
    } else if (kind == '\x05') {
      out += bag_record(bag_field("op", "\x05") + bag_field("compression", compression) +
                            bag_field("size", le32(data_size)),
                        encode(data));
    } else {
      out += bag.substr(at, 8 + header_size + data_size);
    }
    at += 8 + header_size + data_size;
  }
  out.replace(index_pos_field, 8, le64(new_index_pos));
  return out;
}

}  // namespace concord::test
