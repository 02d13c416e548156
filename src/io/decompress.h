// Decompressors for the chunk formats of ROS 1 bags (`rosbag record --lz4` and `--bz2`, or
// `rosbag compress`), written from the formats' specifications: the LZ4 frame format (lz4's
// doc/lz4_Frame_format.md and lz4_Block_format.md, with the XXH32 checksums it uses) and the
// bzip2 stream format (Huffman-coded move-to-front of a Burrows-Wheeler transform, with CRC32).
// Private to concord::io (the bag reader); tests include it directly.
//
// Each takes the size the bag's chunk header announces: output beyond it is an error (so a
// damaged or hostile stream cannot make it allocate more), as is output short of it. Checksums
// are verified; errors say what failed and where in the stream, after `where`.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "concord/core/result.h"

namespace concord::io {

// XXH32 of `size` bytes with `seed` (the LZ4 frame's header, block and content checksums).
std::uint32_t xxh32(const std::uint8_t* data, std::size_t size, std::uint32_t seed);

// One or more concatenated LZ4 frames (skippable frames skipped).
Result<std::vector<std::uint8_t>> decompress_lz4_frames(const std::uint8_t* data, std::size_t size,
                                                        std::size_t expected_size,
                                                        const std::string& where);

// One or more concatenated bzip2 streams ("BZh1" .. "BZh9").
Result<std::vector<std::uint8_t>> decompress_bzip2(const std::uint8_t* data, std::size_t size,
                                                   std::size_t expected_size,
                                                   const std::string& where);

}  // namespace concord::io
