// bzip2 streams: "BZh" and a block-size digit, then blocks, each a 48-bit magic (the digits of pi,
// 0x314159265359), the CRC of its output, a 24-bit origin pointer, the map of byte values used,
// 2-6 Huffman tables with the selector (which table codes each group of 50 symbols), and the
// symbols: move-to-front indices, zero runs in bijective base 2 (RUNA, RUNB) and an end of block.
// Decoding undoes the move-to-front, inverts the Burrows-Wheeler transform from the origin pointer,
// then expands the first stage's runs (four equal bytes and a count of more). The stream ends with
// 0x177245385090 (sqrt(pi)) and the CRC of all blocks; streams may follow one another.
#include <array>
#include <cstring>

#include "decompress.h"

namespace concord::io {
namespace {

constexpr int kMaxGroups = 6;
constexpr int kMaxAlphabet = 258;
constexpr int kMaxCodeLength = 20;
constexpr int kGroupSize = 50;
constexpr std::size_t kMaxSelectors = 18002;  // bzip2 1.0.8 ignores selectors beyond this

// MSB-first bits of the stream.
class BitReader {
 public:
  BitReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  // False when the stream ends first.
  bool bits(int n, std::uint32_t* out) {
    std::uint32_t v = 0;
    for (int k = 0; k < n; ++k) {
      if (bit_ >= 8 * size_) return false;
      v = v << 1 | ((data_[bit_ >> 3] >> (7 - (bit_ & 7))) & 1u);
      ++bit_;
    }
    *out = v;
    return true;
  }
  void align() { bit_ = (bit_ + 7) & ~std::size_t{7}; }
  std::size_t byte_offset() const { return bit_ >> 3; }
  bool at_end() const { return bit_ >= 8 * size_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t bit_ = 0;
};

// Canonical Huffman code from code lengths (codes assigned in order of length, then symbol).
struct HuffmanTable {
  std::array<int, kMaxCodeLength + 1> count{};
  std::array<std::uint32_t, kMaxCodeLength + 1> first_code{};
  std::array<int, kMaxCodeLength + 1> first_index{};
  std::array<std::uint16_t, kMaxAlphabet> symbols{};

  void build(const std::uint8_t* lengths, int alphabet) {
    count.fill(0);
    for (int s = 0; s < alphabet; ++s) ++count[lengths[s]];
    std::uint32_t code = 0;
    int index = 0;
    for (int length = 1; length <= kMaxCodeLength; ++length) {
      first_code[length] = code;
      first_index[length] = index;
      for (int s = 0; s < alphabet; ++s) {
        if (lengths[s] == length) symbols[index++] = static_cast<std::uint16_t>(s);
      }
      code = (code + static_cast<std::uint32_t>(count[length])) << 1;
    }
  }
  // -1: no code matches (a damaged stream), -2: the stream ended.
  int decode(BitReader& in) const {
    std::uint32_t code = 0;
    for (int length = 1; length <= kMaxCodeLength; ++length) {
      std::uint32_t bit = 0;
      if (!in.bits(1, &bit)) return -2;
      code = code << 1 | bit;
      if (code >= first_code[length] &&
          code - first_code[length] < static_cast<std::uint32_t>(count[length])) {
        return symbols[first_index[length] + static_cast<int>(code - first_code[length])];
      }
    }
    return -1;
  }
};

const std::array<std::uint32_t, 256>& crc_table() {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i << 24;
      for (int k = 0; k < 8; ++k) c = (c & 0x80000000u) ? (c << 1) ^ 0x04C11DB7u : c << 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

class Bzip2Decoder {
 public:
  Bzip2Decoder(const std::uint8_t* data, std::size_t size, std::size_t limit,
               const std::string& where)
      : in_(data, size), limit_(limit), where_(where) {}

  Result<std::vector<std::uint8_t>> run() {
    out_.reserve(limit_ < (std::size_t{64} << 20) ? limit_ : (std::size_t{64} << 20));
    do {
      if (Status s = stream(); !s.ok()) return s;
      in_.align();
    } while (!in_.at_end());
    if (out_.size() != limit_) {
      return invalid_input(where_ + ": bzip2 data decompress to " + std::to_string(out_.size()) +
                           " bytes, the chunk announces " + std::to_string(limit_));
    }
    return std::move(out_);
  }

 private:
  Status error(const std::string& what) const {
    return invalid_input(where_ + ": bzip2 stream byte " + std::to_string(in_.byte_offset()) +
                         ": " + what);
  }
  Status read(int n, std::uint32_t* v) {
    return in_.bits(n, v) ? ok_status() : error("the stream is cut off");
  }

  Status stream() {
    std::uint32_t magic = 0, level = 0;
    if (Status s = read(24, &magic); !s.ok()) return s;
    if (magic != 0x425A68u) return error("not a bzip2 stream (no 'BZh')");  // "BZh"
    if (Status s = read(8, &level); !s.ok()) return s;
    if (level < '1' || level > '9') return error("block size digit is not 1-9");
    max_block_ = (level - '0') * 100000u;
    std::uint32_t combined = 0;
    while (true) {
      std::uint32_t hi = 0, lo = 0;
      if (Status s = read(24, &hi); !s.ok()) return s;
      if (Status s = read(24, &lo); !s.ok()) return s;
      if (hi == 0x177245u && lo == 0x385090u) {  // end of stream
        std::uint32_t stored = 0;
        if (Status s = read(32, &stored); !s.ok()) return s;
        if (stored != combined) return error("the stream's CRC is wrong (damaged data)");
        return ok_status();
      }
      if (hi != 0x314159u || lo != 0x265359u) return error("no block or end-of-stream magic");
      std::uint32_t crc = 0;
      if (Status s = block(&crc); !s.ok()) return s;
      combined = (combined << 1 | combined >> 31) ^ crc;
    }
  }

  Status block(std::uint32_t* block_crc) {
    std::uint32_t stored_crc = 0, randomised = 0, origin = 0;
    if (Status s = read(32, &stored_crc); !s.ok()) return s;
    if (Status s = read(1, &randomised); !s.ok()) return s;
    if (randomised != 0) return error("randomised blocks (bzip2 0.9.0 and earlier) are not read");
    if (Status s = read(24, &origin); !s.ok()) return s;

    // Byte values in use: 16 ranges of 16.
    std::uint32_t ranges = 0;
    if (Status s = read(16, &ranges); !s.ok()) return s;
    std::array<std::uint8_t, 256> byte_of{};
    int used = 0;
    for (int r = 0; r < 16; ++r) {
      if (!(ranges >> (15 - r) & 1u)) continue;
      std::uint32_t bits = 0;
      if (Status s = read(16, &bits); !s.ok()) return s;
      for (int k = 0; k < 16; ++k) {
        if (bits >> (15 - k) & 1u) byte_of[used++] = static_cast<std::uint8_t>(16 * r + k);
      }
    }
    if (used == 0) return error("a block uses no byte value");
    const int alphabet = used + 2;  // RUNA, RUNB, indices 1..used-1, end of block

    std::uint32_t groups = 0, selector_count = 0;
    if (Status s = read(3, &groups); !s.ok()) return s;
    if (groups < 2 || groups > kMaxGroups) return error("Huffman table count is not 2-6");
    if (Status s = read(15, &selector_count); !s.ok()) return s;
    if (selector_count == 0) return error("no selectors");
    std::array<std::uint8_t, kMaxGroups> order{};
    for (std::uint32_t g = 0; g < groups; ++g) order[g] = static_cast<std::uint8_t>(g);
    std::vector<std::uint8_t> selectors;
    selectors.reserve(selector_count < kMaxSelectors ? selector_count : kMaxSelectors);
    for (std::uint32_t k = 0; k < selector_count; ++k) {
      std::uint32_t j = 0, bit = 1;
      while (true) {
        if (Status s = read(1, &bit); !s.ok()) return s;
        if (bit == 0) break;
        if (++j >= groups) return error("a selector names a table that does not exist");
      }
      const std::uint8_t g = order[j];  // move to front
      for (std::uint32_t m = j; m > 0; --m) order[m] = order[m - 1];
      order[0] = g;
      if (selectors.size() < kMaxSelectors) selectors.push_back(g);
    }

    std::array<HuffmanTable, kMaxGroups> tables;
    for (std::uint32_t g = 0; g < groups; ++g) {
      std::array<std::uint8_t, kMaxAlphabet> lengths{};
      std::uint32_t length = 0;
      if (Status s = read(5, &length); !s.ok()) return s;
      for (int sym = 0; sym < alphabet; ++sym) {
        while (true) {
          if (length < 1 || length > kMaxCodeLength) return error("a code length is not 1-20");
          std::uint32_t more = 0, down = 0;
          if (Status s = read(1, &more); !s.ok()) return s;
          if (more == 0) break;
          if (Status s = read(1, &down); !s.ok()) return s;
          length = down ? length - 1 : length + 1;
        }
        lengths[sym] = static_cast<std::uint8_t>(length);
      }
      tables[g].build(lengths.data(), alphabet);
    }

    // The symbols: undo the zero runs and the move-to-front into the BWT's last column.
    std::vector<std::uint8_t> column;
    std::array<std::uint8_t, 256> mtf{};
    for (int k = 0; k < 256; ++k) mtf[k] = static_cast<std::uint8_t>(k);
    std::size_t run = 0, weight = 1;
    const auto flush_run = [&]() {
      if (run == 0) return true;
      if (run > max_block_ - column.size()) return false;
      column.insert(column.end(), run, byte_of[mtf[0]]);
      run = 0;
      weight = 1;
      return true;
    };
    for (std::size_t n = 0;; ++n) {
      const std::size_t group = n / kGroupSize;
      if (group >= selectors.size()) return error("more symbols than the selectors cover");
      const int sym = tables[selectors[group]].decode(in_);
      if (sym == -2) return error("the stream is cut off");
      if (sym < 0 || sym >= alphabet) return error("a bit pattern that no Huffman code has");
      if (sym <= 1) {  // RUNA adds the weight, RUNB twice it
        if (weight > max_block_) return error("a zero run longer than the block");
        run += weight << sym;
        weight <<= 1;
        continue;
      }
      if (!flush_run()) return error("more bytes than the block size");
      if (sym == alphabet - 1) break;  // end of block
      const int index = sym - 1;
      const std::uint8_t value = mtf[index];
      for (int m = index; m > 0; --m) mtf[m] = mtf[m - 1];
      mtf[0] = value;
      if (column.size() >= max_block_) return error("more bytes than the block size");
      column.push_back(byte_of[value]);
    }
    const std::size_t n = column.size();
    if (origin >= n) return error("the origin pointer is outside the block");

    // Inverse BWT: each entry holds its byte (low 8 bits) and the next position (the rest).
    std::vector<std::uint32_t> next(n);
    std::array<std::uint32_t, 256> start{};
    for (const std::uint8_t b : column) ++start[b];
    std::uint32_t sum = 0;
    for (std::uint32_t& c : start) {
      const std::uint32_t count = c;
      c = sum;
      sum += count;
    }
    for (std::size_t i = 0; i < n; ++i) next[i] = column[i];
    for (std::size_t i = 0; i < n; ++i)
      next[start[column[i]]++] |= static_cast<std::uint32_t>(i) << 8;

    // Walk it, expanding the first stage's runs (4 equal bytes, then a count of more), with CRC.
    const auto& table = crc_table();
    std::uint32_t crc = 0xFFFFFFFFu;
    const auto emit = [&](std::uint8_t b) {
      crc = (crc << 8) ^ table[(crc >> 24) ^ b];
      out_.push_back(b);
    };
    std::uint32_t position = next[origin] >> 8;
    int last = -1, repeats = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t entry = next[position];
      const auto b = static_cast<std::uint8_t>(entry & 0xFF);
      position = entry >> 8;
      if (repeats == 4) {
        if (b > limit_ - out_.size()) return error("more output than the chunk's announced size");
        for (int r = 0; r < b; ++r) emit(static_cast<std::uint8_t>(last));
        repeats = 0;
        continue;
      }
      if (out_.size() >= limit_) return error("more output than the chunk's announced size");
      emit(b);
      repeats = b == last ? repeats + 1 : 1;
      last = b;
    }
    *block_crc = ~crc;
    if (*block_crc != stored_crc) return error("a block's CRC is wrong (damaged data)");
    return ok_status();
  }

  BitReader in_;
  std::size_t limit_;
  const std::string& where_;
  std::uint32_t max_block_ = 0;
  std::vector<std::uint8_t> out_;
};

}  // namespace

Result<std::vector<std::uint8_t>> decompress_bzip2(const std::uint8_t* data, std::size_t size,
                                                   std::size_t expected_size,
                                                   const std::string& where) {
  return Bzip2Decoder(data, size, expected_size, where).run();
}

}  // namespace concord::io
