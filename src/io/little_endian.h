// Little-endian integers from a byte buffer, whatever the host's byte order: what the ROS bag
// format, ROS 1 serialisation and LZ4 frames store. Private to concord::io.
#pragma once

#include <cstdint>

namespace concord::io {

inline std::uint32_t load_le32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

inline std::uint64_t load_le64(const std::uint8_t* p) {
  return static_cast<std::uint64_t>(load_le32(p)) | static_cast<std::uint64_t>(load_le32(p + 4))
                                                        << 32;
}

}  // namespace concord::io
