// ROS 1 bags (format 2.0, what `rosbag record` writes): the connections (topic, message type,
// definition) and the serialised messages of chosen topics, read record by record in file order.
// Decoding a message's bytes is ros_messages.h's job.
//
// Chunks may be uncompressed, lz4 or bz2 (`rosbag record --lz4 / --bz2`, `rosbag compress`),
// decompressed by concord's own decoders (src/io/decompress.h). Every length is checked against the
// file before it is used, so a truncated or corrupt bag is an error naming the byte offset of the
// record, never a crash or an allocation the size of a garbage field.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "concord/core/result.h"

namespace concord::io {

struct BagConnection {
  std::uint32_t id = 0;
  std::string topic;
  std::string type;  // e.g. "sensor_msgs/PointCloud2"
  std::string md5sum;
  std::string message_definition;
};

struct BagMessage {
  std::uint32_t connection = 0;  // BagConnection::id
  std::uint32_t record_sec = 0;  // when the recorder received it (the bag's clock)
  std::uint32_t record_nsec = 0;
  std::uint64_t file_offset = 0;  // byte offset of its record (of its chunk's, in a chunk)
  std::vector<std::uint8_t> data;
};

struct Bag {
  std::vector<BagConnection> connections;  // in order of first appearance
  std::vector<BagMessage> messages;        // of the kept connections, in file order

  // The connection with this id, or nullptr.
  const BagConnection* connection(std::uint32_t id) const;
};

// Reads every connection, and the messages of the connections `keep` accepts (none when `keep`
// is empty). A connection a bag lists again (its index section repeats them) is kept once.
Result<Bag> read_rosbag(const std::string& path,
                        const std::function<bool(const BagConnection&)>& keep = {});

// The same, handing each kept message to `visit` (with its connection) as it is read instead of
// keeping them all: a recording's memory is then its decoded scans, not also its raw bytes. The
// first non-ok Status `visit` returns stops the reading and is returned.
using MessageVisitor = std::function<Status(const BagConnection&, const BagMessage&)>;
Status visit_rosbag_messages(const std::string& path,
                             const std::function<bool(const BagConnection&)>& keep,
                             const MessageVisitor& visit);

}  // namespace concord::io
