// LZ4 frames (lz4 doc/lz4_Frame_format.md): magic 0x184D2204, a descriptor (FLG, BD, optional
// content size and dictionary id, a one-byte header checksum), blocks (a 4-byte size whose high bit
// marks a stored block; 0 ends the frame; an optional XXH32 after each), an optional XXH32 of the
// whole content. Blocks (doc/lz4_Block_format.md) are sequences of a token (literal length in the
// high nibble, match length - 4 in the low one, 15 meaning "more bytes follow, each adding up to
// 255"), the literals, and a 2-byte back offset of the match; the last sequence has literals only.
// roslz4 (what rosbag writes) produces independent 64 KB-4 MB blocks with a content checksum.
#include <cstring>

#include "decompress.h"
#include "little_endian.h"

namespace concord::io {
namespace {

constexpr std::uint32_t kPrime1 = 2654435761u;
constexpr std::uint32_t kPrime2 = 2246822519u;
constexpr std::uint32_t kPrime3 = 3266489917u;
constexpr std::uint32_t kPrime4 = 668265263u;
constexpr std::uint32_t kPrime5 = 374761393u;

constexpr std::uint32_t kFrameMagic = 0x184D2204u;

std::uint32_t rotl(std::uint32_t x, int r) { return x << r | x >> (32 - r); }

std::string at(const std::string& where, std::size_t offset) {
  return where + ": LZ4 stream byte " + std::to_string(offset);
}

// One compressed block into `out` (which already holds the frame's earlier output: a linked block
// may copy from it; an independent one may not reach before `block_start`).
Status decode_block(const std::uint8_t* in, std::size_t size, std::vector<std::uint8_t>& out,
                    std::size_t limit, std::size_t block_start, const std::string& where) {
  std::size_t i = 0;
  const auto length_extension = [&](std::size_t* length) {
    std::uint8_t byte = 255;
    while (byte == 255) {
      if (i >= size) return false;
      byte = in[i++];
      *length += byte;
      if (*length > limit) return false;  // also stops a run of 255s from overflowing
    }
    return true;
  };
  while (true) {
    if (i >= size) return invalid_input(where + ": a block ends without its last literals");
    const std::uint8_t token = in[i++];
    std::size_t literals = token >> 4;
    if (literals == 15 && !length_extension(&literals)) {
      return invalid_input(where + ": a literal length runs past the block or the chunk size");
    }
    if (literals > size - i) return invalid_input(where + ": literals run past the block");
    if (literals > limit - out.size()) {
      return invalid_input(where + ": more output than the chunk's announced size");
    }
    out.insert(out.end(), in + i, in + i + literals);
    i += literals;
    if (i == size) return ok_status();  // the last sequence: literals only
    if (size - i < 2) return invalid_input(where + ": a match offset is cut off");
    const std::size_t offset = static_cast<std::size_t>(in[i]) | static_cast<std::size_t>(in[i + 1])
                                                                     << 8;
    i += 2;
    if (offset == 0 || offset > out.size() - block_start) {
      return invalid_input(where + ": a match offset of " + std::to_string(offset) +
                           " reaches before the output");
    }
    std::size_t match = (token & 15u) + 4;
    if ((token & 15u) == 15 && !length_extension(&match)) {
      return invalid_input(where + ": a match length runs past the block or the chunk size");
    }
    if (match > limit - out.size()) {
      return invalid_input(where + ": more output than the chunk's announced size");
    }
    // Byte by byte: the match may overlap the bytes it writes (offset < length repeats them).
    std::size_t from = out.size() - offset;
    for (std::size_t k = 0; k < match; ++k) out.push_back(out[from + k]);
  }
}

}  // namespace

std::uint32_t xxh32(const std::uint8_t* data, std::size_t size, std::uint32_t seed) {
  const std::uint8_t* p = data;
  const std::uint8_t* const end = data + size;
  std::uint32_t h;
  if (size >= 16) {
    std::uint32_t v[4] = {seed + kPrime1 + kPrime2, seed + kPrime2, seed, seed - kPrime1};
    for (; end - p >= 16; p += 16) {
      for (int k = 0; k < 4; ++k) v[k] = rotl(v[k] + load_le32(p + 4 * k) * kPrime2, 13) * kPrime1;
    }
    h = rotl(v[0], 1) + rotl(v[1], 7) + rotl(v[2], 12) + rotl(v[3], 18);
  } else {
    h = seed + kPrime5;
  }
  h += static_cast<std::uint32_t>(size);
  for (; end - p >= 4; p += 4) h = rotl(h + load_le32(p) * kPrime3, 17) * kPrime4;
  for (; p < end; ++p) h = rotl(h + *p * kPrime5, 11) * kPrime1;
  h ^= h >> 15;
  h *= kPrime2;
  h ^= h >> 13;
  h *= kPrime3;
  h ^= h >> 16;
  return h;
}

Result<std::vector<std::uint8_t>> decompress_lz4_frames(const std::uint8_t* data, std::size_t size,
                                                        std::size_t expected_size,
                                                        const std::string& where) {
  std::vector<std::uint8_t> out;
  out.reserve(expected_size < (std::size_t{64} << 20) ? expected_size : (std::size_t{64} << 20));
  std::size_t i = 0;
  while (i < size) {
    if (size - i < 4) return invalid_input(at(where, i) + ": a frame's magic number is cut off");
    const std::uint32_t magic = load_le32(data + i);
    if ((magic & 0xFFFFFFF0u) == 0x184D2A50u) {  // a skippable frame: its size, then skip it
      if (size - i < 8) return invalid_input(at(where, i) + ": a skippable frame is cut off");
      const std::size_t skip = load_le32(data + i + 4);
      if (skip > size - i - 8)
        return invalid_input(at(where, i) + ": a skippable frame runs past the end");
      i += 8 + skip;
      continue;
    }
    if (magic != kFrameMagic) {
      return invalid_input(at(where, i) + ": not an LZ4 frame (magic number " +
                           std::to_string(magic) + ")");
    }
    const std::size_t descriptor = i + 4;
    if (size - descriptor < 3)
      return invalid_input(at(where, i) + ": the frame descriptor is cut off");
    const std::uint8_t flags = data[descriptor];
    const std::uint8_t bd = data[descriptor + 1];
    if ((flags >> 6) != 1)
      return invalid_input(at(where, descriptor) + ": LZ4 frame version is not 1");
    if ((flags & 0x02) != 0 || (bd & 0x8F) != 0) {
      return invalid_input(at(where, descriptor) +
                           ": reserved bits of the frame descriptor are set");
    }
    if ((flags & 0x01) != 0) {
      return invalid_input(at(where, descriptor) + ": the frame needs a preset dictionary");
    }
    const int block_size_id = bd >> 4;
    if (block_size_id < 4) return invalid_input(at(where, descriptor) + ": unknown block size id");
    const std::size_t max_block = std::size_t{1} << (8 + 2 * block_size_id);
    const bool independent = (flags & 0x20) != 0;
    const bool block_checksum = (flags & 0x10) != 0;
    const bool content_size = (flags & 0x08) != 0;
    const bool content_checksum = (flags & 0x04) != 0;
    const std::size_t descriptor_size = 2 + (content_size ? 8 : 0);
    if (size - descriptor < descriptor_size + 1) {
      return invalid_input(at(where, i) + ": the frame descriptor is cut off");
    }
    const std::uint8_t header_checksum = data[descriptor + descriptor_size];
    if (((xxh32(data + descriptor, descriptor_size, 0) >> 8) & 0xFF) != header_checksum) {
      return invalid_input(at(where, descriptor) + ": the frame descriptor's checksum is wrong");
    }
    const std::size_t frame_start = out.size();
    i = descriptor + descriptor_size + 1;
    while (true) {
      if (size - i < 4) return invalid_input(at(where, i) + ": a block size is cut off");
      const std::uint32_t word = load_le32(data + i);
      const std::size_t block_at = i;
      i += 4;
      if (word == 0) break;  // end mark
      const bool stored = (word & 0x80000000u) != 0;
      const std::size_t block_size = word & 0x7FFFFFFFu;
      if (block_size > max_block) {
        return invalid_input(at(where, block_at) + ": a block of " + std::to_string(block_size) +
                             " bytes, more than the frame's maximum " + std::to_string(max_block));
      }
      if (block_size > size - i || (block_checksum && size - i - block_size < 4)) {
        return invalid_input(at(where, block_at) + ": a block runs past the end of the chunk");
      }
      if (block_checksum && xxh32(data + i, block_size, 0) != load_le32(data + i + block_size)) {
        return invalid_input(at(where, block_at) + ": a block's checksum is wrong");
      }
      if (stored) {
        if (block_size > expected_size - out.size()) {
          return invalid_input(at(where, block_at) +
                               ": more output than the chunk's announced size");
        }
        out.insert(out.end(), data + i, data + i + block_size);
      } else {
        const std::size_t block_start = independent ? out.size() : frame_start;
        if (Status s = decode_block(data + i, block_size, out, expected_size, block_start,
                                    at(where, block_at));
            !s.ok()) {
          return s;
        }
      }
      i += block_size + (block_checksum ? 4 : 0);
    }
    if (content_checksum) {
      if (size - i < 4) return invalid_input(at(where, i) + ": the content checksum is cut off");
      if (xxh32(out.data() + frame_start, out.size() - frame_start, 0) != load_le32(data + i)) {
        return invalid_input(at(where, i) + ": the content checksum is wrong (damaged data)");
      }
      i += 4;
    }
  }
  if (out.size() != expected_size) {
    return invalid_input(where + ": LZ4 data decompress to " + std::to_string(out.size()) +
                         " bytes, the chunk announces " + std::to_string(expected_size));
  }
  return out;
}

}  // namespace concord::io
