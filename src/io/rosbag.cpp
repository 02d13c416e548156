// ROS bag 2.0 reader. The format (wiki.ros.org/Bags/Format/2.0): the line "#ROSBAG V2.0\n", then
// records, each a header (uint32 length, then fields "name=value", each with its own uint32
// length; `op` says the record's kind) and data (uint32 length, then bytes). Kinds read here: the
// bag header (0x03: where the index section starts), chunks (0x05: data are more records,
// connections and messages), connections (0x07: data are fields again: topic, type, md5sum,
// message_definition) and messages (0x02: `conn` and `time` fields, data the serialised
// message). Index records (0x04) and chunk infos (0x06) are skipped: records are read in file
// order, which is the recorder's order.
#include "concord/io/rosbag.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "decompress.h"
#include "little_endian.h"

namespace concord::io {
namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::size_t kMagicSize = sizeof(kMagic) - 1;
// rosbag's chunks are 768 KB by default; a header announcing more than this is taken as damage.
constexpr std::uint64_t kMaxChunkBytes = std::uint64_t{1} << 30;

enum Op : std::uint8_t {
  kMessageData = 0x02,
  kBagHeader = 0x03,
  kIndexData = 0x04,
  kChunk = 0x05,
  kChunkInfo = 0x06,
  kConnection = 0x07,
};

// A record's header (or a connection record's data): field name -> raw value bytes.
using Fields = std::map<std::string, std::string>;

Result<Fields> parse_fields(const std::uint8_t* p, std::size_t size, const std::string& where) {
  Fields fields;
  std::size_t i = 0;
  while (i < size) {
    if (size - i < 4) return invalid_input(where + ": a header field's length is cut off");
    const std::uint32_t length = load_le32(p + i);
    i += 4;
    if (length > size - i) {
      return invalid_input(where + ": a header field of " + std::to_string(length) +
                           " bytes runs past its header (" + std::to_string(size - i) + " left)");
    }
    const char* text = reinterpret_cast<const char*>(p + i);
    const void* eq = std::memchr(text, '=', length);
    if (eq == nullptr) return invalid_input(where + ": a header field has no '='");
    const std::size_t name_size = static_cast<std::size_t>(static_cast<const char*>(eq) - text);
    fields[std::string(text, name_size)] =
        std::string(text + name_size + 1, length - name_size - 1);
    i += length;
  }
  return fields;
}

// The raw bytes of field `name`, which must be `size` bytes long (0: any length).
Result<std::string> field(const Fields& fields, const std::string& name, std::size_t size,
                          const std::string& where) {
  const auto it = fields.find(name);
  if (it == fields.end()) return invalid_input(where + ": no '" + name + "' field");
  if (size != 0 && it->second.size() != size) {
    return invalid_input(where + ": field '" + name + "' has " + std::to_string(it->second.size()) +
                         " bytes, expected " + std::to_string(size));
  }
  return it->second;
}

Result<std::uint32_t> field_u32(const Fields& fields, const std::string& name,
                                const std::string& where) {
  Result<std::string> raw = field(fields, name, 4, where);
  if (!raw.ok()) return raw.status();
  return load_le32(reinterpret_cast<const std::uint8_t*>(raw->data()));
}

std::string at_byte(const std::string& path, std::uint64_t offset) {
  return path + ": byte " + std::to_string(offset);
}

class BagReader {
 public:
  BagReader(std::string path, const std::function<bool(const BagConnection&)>& keep,
            const MessageVisitor* visit)
      : path_(std::move(path)), keep_(keep), visit_(visit) {}

  Result<Bag> read() {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path_, ec);
    if (ec) return io_error(path_ + ": cannot open (" + ec.message() + ")");
    file_size_ = size;
    in_.open(path_, std::ios::binary);
    if (!in_) return io_error(path_ + ": cannot open");
    char magic[kMagicSize] = {};
    if (file_size_ < kMagicSize || !in_.read(magic, kMagicSize) ||
        std::memcmp(magic, kMagic, kMagicSize) != 0) {
      return invalid_input(path_ +
                           ": not a ROS bag of format 2.0 (it must start with '#ROSBAG V2.0'; "
                           "a 1.2 bag can be migrated with `rosbag fix`)");
    }
    // Only the connections wanted: the index section at the end lists them all when the bag was
    // closed properly, so skip to it (an interrupted recording has index_pos 0: read it all).
    std::uint64_t position = kMagicSize;
    while (position < file_size_) {
      Result<std::uint64_t> next = read_top_record(position);
      if (!next.ok()) return next.status();
      const bool after_bag_header = position == kMagicSize;
      position = *next;
      if (after_bag_header && !keep_ && index_pos_ >= position && index_pos_ < file_size_) {
        position = index_pos_;
      }
    }
    return std::move(bag_);
  }

 private:
  // Reads the header and data lengths of the record at `offset` (in the file when `buffer` is
  // null, else in that chunk buffer of `limit` bytes), checking both fit.
  struct RecordSpan {
    std::uint64_t header_offset, header_size, data_offset, data_size;
  };

  Result<RecordSpan> span_at(const std::uint8_t* buffer, std::uint64_t offset, std::uint64_t limit,
                             const std::string& where) {
    RecordSpan s{};
    if (limit - offset < 4) return invalid_input(where + ": record cut off (truncated bag?)");
    std::uint8_t length[4];
    if (!fetch(buffer, offset, 4, length)) return io_error(where + ": read failed");
    s.header_offset = offset + 4;
    s.header_size = load_le32(length);
    if (s.header_size > limit - s.header_offset || limit - s.header_offset - s.header_size < 4) {
      return invalid_input(where + ": a record header of " + std::to_string(s.header_size) +
                           " bytes runs past the end (truncated bag?)");
    }
    if (!fetch(buffer, s.header_offset + s.header_size, 4, length)) {
      return io_error(where + ": read failed");
    }
    s.data_offset = s.header_offset + s.header_size + 4;
    s.data_size = load_le32(length);
    if (s.data_size > limit - s.data_offset) {
      return invalid_input(where + ": record data of " + std::to_string(s.data_size) +
                           " bytes run past the end (" + std::to_string(limit - s.data_offset) +
                           " left; truncated bag?)");
    }
    return s;
  }

  // Copies `size` bytes at `offset` of the buffer (or of the file when buffer is null).
  bool fetch(const std::uint8_t* buffer, std::uint64_t offset, std::uint64_t size, void* out) {
    if (buffer != nullptr) {
      std::memcpy(out, buffer + offset, size);
      return true;
    }
    in_.seekg(static_cast<std::streamoff>(offset));
    return static_cast<bool>(in_.read(static_cast<char*>(out), static_cast<std::streamsize>(size)));
  }

  Result<std::vector<std::uint8_t>> read_bytes(std::uint64_t offset, std::uint64_t size,
                                               const std::string& where) {
    std::vector<std::uint8_t> bytes(size);
    if (size > 0 && !fetch(nullptr, offset, size, bytes.data())) {
      return io_error(where + ": read failed");
    }
    return bytes;
  }

  // A chunk's records: its data as stored, or decompressed to the size its header announces.
  Result<std::vector<std::uint8_t>> read_chunk(const Fields& fields, const RecordSpan& s,
                                               const std::string& where) {
    Result<std::string> compression = field(fields, "compression", 0, where);
    if (!compression.ok()) return compression.status();
    Result<std::uint32_t> size = field_u32(fields, "size", where);
    if (!size.ok()) return size.status();
    const bool lz4 = *compression == "lz4", bz2 = *compression == "bz2";
    if (*compression != "none" && !lz4 && !bz2) {
      return invalid_input(where + ": a chunk compressed with '" + *compression +
                           "' (concord reads none, lz4 and bz2)");
    }
    if (*compression == "none" && *size != s.data_size) {
      return invalid_input(where + ": an uncompressed chunk of " + std::to_string(s.data_size) +
                           " bytes whose header says " + std::to_string(*size));
    }
    if (*size > kMaxChunkBytes) {
      return invalid_input(where + ": a chunk announcing " + std::to_string(*size) +
                           " bytes (more than concord's limit of 1 GiB; a damaged header?)");
    }
    Result<std::vector<std::uint8_t>> stored = read_bytes(s.data_offset, s.data_size, where);
    if (!stored.ok() || *compression == "none") return stored;
    const std::string in_chunk = where + " (" + *compression + " chunk)";
    return lz4 ? decompress_lz4_frames(stored->data(), stored->size(), *size, in_chunk)
               : decompress_bzip2(stored->data(), stored->size(), *size, in_chunk);
  }

  // One top-level record at `offset`; returns the offset of the next.
  Result<std::uint64_t> read_top_record(std::uint64_t offset) {
    const std::string where = at_byte(path_, offset);
    Result<RecordSpan> s = span_at(nullptr, offset, file_size_, where);
    if (!s.ok()) return s.status();
    Result<std::vector<std::uint8_t>> header = read_bytes(s->header_offset, s->header_size, where);
    if (!header.ok()) return header.status();
    Result<Fields> fields = parse_fields(header->data(), header->size(), where);
    if (!fields.ok()) return fields.status();
    Result<std::string> op = field(*fields, "op", 1, where);
    if (!op.ok()) return op.status();
    const std::uint64_t next = s->data_offset + s->data_size;
    switch (static_cast<std::uint8_t>((*op)[0])) {
      case kBagHeader: {
        Result<std::string> index = field(*fields, "index_pos", 8, where);
        if (!index.ok()) return index.status();
        index_pos_ = load_le64(reinterpret_cast<const std::uint8_t*>(index->data()));
        return next;
      }
      case kChunk: {
        Result<std::vector<std::uint8_t>> chunk = read_chunk(*fields, *s, where);
        if (!chunk.ok()) return chunk.status();
        std::uint64_t inner = 0;
        while (inner < chunk->size()) {
          Result<std::uint64_t> after =
              read_inner_record(chunk->data(), inner, chunk->size(), offset, where);
          if (!after.ok()) return after.status();
          inner = *after;
        }
        return next;
      }
      case kConnection:
      case kMessageData: {
        Result<std::vector<std::uint8_t>> data = read_bytes(s->data_offset, s->data_size, where);
        if (!data.ok()) return data.status();
        Status st = take_record(static_cast<std::uint8_t>((*op)[0]), *fields, data->data(),
                                data->size(), offset, where);
        if (!st.ok()) return st;
        return next;
      }
      case kIndexData:
      case kChunkInfo:
        return next;
      default:
        return invalid_input(where + ": unknown record op " +
                             std::to_string(static_cast<int>(static_cast<std::uint8_t>((*op)[0]))));
    }
  }

  // A record inside a chunk (connections and messages only).
  Result<std::uint64_t> read_inner_record(const std::uint8_t* chunk, std::uint64_t offset,
                                          std::uint64_t size, std::uint64_t chunk_offset,
                                          const std::string& chunk_where) {
    const std::string where =
        chunk_where + " (chunk), record at chunk byte " + std::to_string(offset);
    Result<RecordSpan> s = span_at(chunk, offset, size, where);
    if (!s.ok()) return s.status();
    Result<Fields> fields = parse_fields(chunk + s->header_offset, s->header_size, where);
    if (!fields.ok()) return fields.status();
    Result<std::string> op = field(*fields, "op", 1, where);
    if (!op.ok()) return op.status();
    const auto kind = static_cast<std::uint8_t>((*op)[0]);
    if (kind != kConnection && kind != kMessageData) {
      return invalid_input(where + ": record op " + std::to_string(static_cast<int>(kind)) +
                           " inside a chunk (only connections and messages belong there)");
    }
    Status st =
        take_record(kind, *fields, chunk + s->data_offset, s->data_size, chunk_offset, where);
    if (!st.ok()) return st;
    return s->data_offset + s->data_size;
  }

  // A connection or message record, wherever it was found.
  // Only a kept message's bytes are copied out of the record.
  Status take_record(std::uint8_t kind, const Fields& fields, const std::uint8_t* data,
                     std::size_t size, std::uint64_t file_offset, const std::string& where) {
    Result<std::uint32_t> conn = field_u32(fields, "conn", where);
    if (!conn.ok()) return conn.status();
    if (kind == kConnection) {
      if (!seen_.insert(*conn).second) return ok_status();
      Result<Fields> body = parse_fields(data, size, where + " (connection)");
      if (!body.ok()) return body.status();
      BagConnection c;
      c.id = *conn;
      Result<std::string> topic = field(fields, "topic", 0, where);
      if (!topic.ok()) return topic.status();
      c.topic = *topic;
      for (auto [name, target] : {std::pair{"type", &c.type}, std::pair{"md5sum", &c.md5sum},
                                  std::pair{"message_definition", &c.message_definition}}) {
        Result<std::string> value = field(*body, name, 0, where + " (connection)");
        if (!value.ok()) return value.status();
        *target = *value;
      }
      if (keep_ && keep_(c)) kept_.insert(c.id);
      bag_.connections.push_back(std::move(c));
      return ok_status();
    }
    if (kept_.count(*conn) == 0) {
      if (seen_.count(*conn) == 0) {
        return invalid_input(where + ": a message on connection " + std::to_string(*conn) +
                             " before that connection's record");
      }
      return ok_status();
    }
    Result<std::string> time = field(fields, "time", 8, where);
    if (!time.ok()) return time.status();
    BagMessage m;
    m.connection = *conn;
    m.record_sec = load_le32(reinterpret_cast<const std::uint8_t*>(time->data()));
    m.record_nsec = load_le32(reinterpret_cast<const std::uint8_t*>(time->data()) + 4);
    m.file_offset = file_offset;
    m.data.assign(data, data + size);
    if (visit_ != nullptr) return (*visit_)(*bag_.connection(m.connection), m);
    bag_.messages.push_back(std::move(m));
    return ok_status();
  }

  std::string path_;
  const std::function<bool(const BagConnection&)>& keep_;
  const MessageVisitor* visit_;  // null: messages are kept in bag_
  std::ifstream in_;
  std::uint64_t file_size_ = 0;
  std::uint64_t index_pos_ = 0;
  std::set<std::uint32_t> seen_, kept_;
  Bag bag_;
};

}  // namespace

const BagConnection* Bag::connection(std::uint32_t id) const {
  for (const BagConnection& c : connections) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

Result<Bag> read_rosbag(const std::string& path,
                        const std::function<bool(const BagConnection&)>& keep) {
  return BagReader(path, keep, nullptr).read();
}

Status visit_rosbag_messages(const std::string& path,
                             const std::function<bool(const BagConnection&)>& keep,
                             const MessageVisitor& visit) {
  Result<Bag> bag = BagReader(path, keep, &visit).read();
  return bag.ok() ? ok_status() : bag.status();
}

}  // namespace concord::io
