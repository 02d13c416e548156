#include "concord/core/consistency_graph.h"

#include <algorithm>
#include <bit>
#include <cstring>

#include "concord/core/parallel_for.h"
#include "concord/core/params.h"

namespace concord {

ConsistencyGraph::ConsistencyGraph(std::size_t num_vertices)
    : n_(num_vertices), words_((num_vertices + 63) / 64), bits_(n_ * words_, 0) {}

std::size_t ConsistencyGraph::num_edges() const {
  std::size_t twice = 0;
  for (const std::uint64_t w : bits_) twice += static_cast<std::size_t>(std::popcount(w));
  return twice / 2;
}

double ConsistencyGraph::density() const {
  if (n_ < 2) return 0.0;
  return static_cast<double>(num_edges()) / (0.5 * static_cast<double>(n_) * (n_ - 1));
}

void ConsistencyGraph::add_edge(std::size_t u, std::size_t v) {
  if (u == v) return;
  bits_[u * words_ + (v >> 6)] |= std::uint64_t{1} << (v & 63);
  bits_[v * words_ + (u >> 6)] |= std::uint64_t{1} << (u & 63);
}

std::size_t ConsistencyGraph::degree(std::size_t v) const {
  std::size_t d = 0;
  const std::uint64_t* r = row(v);
  for (std::size_t k = 0; k < words_; ++k) d += static_cast<std::size_t>(std::popcount(r[k]));
  return d;
}

std::vector<std::size_t> ConsistencyGraph::neighbors(std::size_t v) const {
  std::vector<std::size_t> out;
  out.reserve(degree(v));
  for_each_neighbor(v, [&out](std::size_t u) { out.push_back(u); });
  return out;
}

bool ConsistencyGraph::is_clique(const std::vector<std::size_t>& vertices) const {
  // As a bitset: every member's row must hold all the other members. O(k N / 64) rather than
  // k^2 / 2 edge lookups, since PCM checks its warm start (hundreds of vertices) every call.
  std::vector<std::uint64_t> members(words_, 0);
  for (const std::size_t v : vertices) {
    if (v >= n_) return false;
    const std::uint64_t bit = std::uint64_t{1} << (v & 63);
    if (members[v >> 6] & bit) return false;  // repeated vertex
    members[v >> 6] |= bit;
  }
  for (const std::size_t v : vertices) {
    const std::uint64_t* r = row(v);
    for (std::size_t k = 0; k < words_; ++k) {
      std::uint64_t need = members[k];
      if (k == (v >> 6)) need &= ~(std::uint64_t{1} << (v & 63));
      if ((r[k] & need) != need) return false;
    }
  }
  return true;
}

namespace {

// Transposes a 64 x 64 bit matrix in place (bit c of a[r] <-> bit r of a[c]) by swapping ever
// smaller off-diagonal blocks: 32 x 32, then 16 x 16 inside each, down to single bits; six
// rounds of 32 word operations instead of one scattered write per set bit.
void transpose_64x64(std::uint64_t a[64]) {
  std::uint64_t mask = 0x00000000FFFFFFFFull;  // the low half of each block's columns
  for (unsigned width = 32; width != 0; width >>= 1, mask ^= mask << width) {
    for (unsigned r = 0; r < 64; r = (r + width + 1) & ~width) {
      // Rows r (top) and r + width (bottom) of a block pair: the top row's high columns trade
      // places with the bottom row's low columns.
      const std::uint64_t swap = ((a[r] >> width) ^ a[r + width]) & mask;
      a[r + width] ^= swap;
      a[r] ^= swap << width;
    }
  }
}

}  // namespace

void ConsistencyGraph::symmetrize_from_upper() {
  // By 64 x 64 blocks: block (R, C) with R <= C holds the bits j > i of rows 64R.. in columns
  // 64C..; its transpose is OR-ed into block (C, R). Rows past n_ stay zero (no columns there).
  std::uint64_t block[64];
  const std::size_t blocks = words_;
  for (std::size_t br = 0; br < blocks; ++br) {
    for (std::size_t bc = br; bc < blocks; ++bc) {
      bool any = false;
      for (std::size_t r = 0; r < 64; ++r) {
        const std::size_t i = 64 * br + r;
        std::uint64_t w = i < n_ ? bits_[i * words_ + bc] : 0;
        if (bc == br) w &= ~((std::uint64_t{2} << r) - 1);  // bits j > i (none for r = 63)
        block[r] = w;
        any |= w != 0;
      }
      if (!any) continue;
      transpose_64x64(block);
      for (std::size_t c = 0; c < 64 && 64 * bc + c < n_; ++c) {
        bits_[(64 * bc + c) * words_ + br] |= block[c];
      }
    }
  }
}

Status GraphBuildOptions::validate() const {
  return validate_thread_count(threads, "graph build threads");
}

namespace {

// Packs 8 bytes, each 0 or 1, into one byte (byte k -> bit k): the multiply places each byte's
// low bit in a distinct bit of the top byte, with no carries.
inline std::uint64_t pack_eight(const std::uint8_t* bytes) {
  std::uint64_t x;
  std::memcpy(&x, bytes, sizeof(x));
  return (x * 0x0102040810204080ULL) >> 56;
}

// Fills the upper-triangle bits (j > i) of row i by testing every pair. The row is tested from
// the start of the 64-bit word holding i + 1, so the 0/1 bytes pack straight into whole words;
// the few tests of j <= i in that word are cleared before packing. `scratch` holds n + 8 bytes.
void test_upper_row(const PairwiseInvariant& invariant, ConsistencyGraph& graph, std::size_t i,
                    std::vector<std::uint8_t>& scratch) {
  const std::size_t n = graph.num_vertices();
  if (i + 1 >= n) return;
  const std::size_t base = (i + 1) & ~std::size_t{63};
  const std::size_t count = n - base;
  invariant.test_row(i, base, n, scratch.data());
  std::fill(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(i + 1 - base), 0);
  std::fill(scratch.begin() + static_cast<std::ptrdiff_t>(count),
            scratch.begin() + static_cast<std::ptrdiff_t>(count + 8), 0);
  std::uint64_t* row = graph.mutable_row(i);
  for (std::size_t k = 0; k < count; k += 8) {
    row[(base + k) >> 6] |= pack_eight(scratch.data() + k) << ((base + k) & 63);
  }
}

// Consecutive new vertices [begin, end) that persist as consecutive earlier vertices
// [earlier_begin, earlier_begin + end - begin).
struct PersistingRun {
  std::size_t begin, end, earlier_begin;
};

std::vector<PersistingRun> persisting_runs(const std::vector<std::size_t>& previous_vertex) {
  std::vector<PersistingRun> runs;
  for (std::size_t i = 0; i < previous_vertex.size(); ++i) {
    const std::size_t p = previous_vertex[i];
    if (p == kNewVertex) continue;
    if (!runs.empty() && runs.back().end == i &&
        runs.back().earlier_begin + (i - runs.back().begin) == p) {
      runs.back().end = i + 1;
    } else {
      runs.push_back({i, i + 1, p});
    }
  }
  return runs;
}

// dst bits [dst_pos, dst_pos + length) |= src bits [src_pos, src_pos + length), at most 64 at a
// time: each step fills dst up to its next word boundary.
void or_bit_range(const std::uint64_t* src, std::size_t src_pos, std::uint64_t* dst,
                  std::size_t dst_pos, std::size_t length) {
  while (length > 0) {
    const std::size_t take = std::min<std::size_t>(length, 64 - (dst_pos & 63));
    const std::size_t shift = src_pos & 63;
    std::uint64_t bits = src[src_pos >> 6] >> shift;
    if (shift + take > 64) bits |= src[(src_pos >> 6) + 1] << (64 - shift);
    if (take < 64) bits &= (std::uint64_t{1} << take) - 1;
    dst[dst_pos >> 6] |= bits << (dst_pos & 63);
    src_pos += take;
    dst_pos += take;
    length -= take;
  }
}

// Calls fill_row(i, scratch) for every row, over the threads; each row's bits depend only on
// the inputs, so the graph is the same for any thread count.
template <class FillRow>
void fill_upper_rows(ConsistencyGraph& graph, int requested_threads, FillRow fill_row) {
  const std::size_t n = graph.num_vertices();
  const int threads = static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(resolve_thread_count(requested_threads)),
                            std::max<std::size_t>(1, n / 64)));
  std::vector<std::vector<std::uint8_t>> scratch(parallel_workers(n, threads),
                                                 std::vector<std::uint8_t>(n + 8, 0));
  parallel_for(n, threads,
               [&](std::size_t i, std::size_t worker) { fill_row(i, scratch[worker]); });
}

}  // namespace

Result<ConsistencyGraph> build_consistency_graph(const PairwiseInvariant& invariant,
                                                 const GraphBuildOptions& options) {
  if (Status s = options.validate(); !s.ok()) return s;
  ConsistencyGraph graph(invariant.size());
  fill_upper_rows(graph, options.threads, [&](std::size_t i, std::vector<std::uint8_t>& scratch) {
    test_upper_row(invariant, graph, i, scratch);
  });
  graph.symmetrize_from_upper();
  return graph;
}

Result<ConsistencyGraph> update_consistency_graph(const PairwiseInvariant& invariant,
                                                  const ConsistencyGraph& previous,
                                                  const std::vector<std::size_t>& previous_vertex,
                                                  const GraphBuildOptions& options) {
  if (Status s = options.validate(); !s.ok()) return s;
  const std::size_t n = invariant.size();
  if (previous_vertex.size() != n) {
    return invalid_argument("update_consistency_graph: " + std::to_string(previous_vertex.size()) +
                            " previous indices for " + std::to_string(n) + " vertices");
  }
  std::vector<bool> used(previous.num_vertices(), false);
  std::vector<std::size_t> fresh;  // the new vertices, ascending
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t p = previous_vertex[i];
    if (p == kNewVertex) {
      fresh.push_back(i);
      continue;
    }
    if (p >= previous.num_vertices() || used[p]) {
      return invalid_argument("update_consistency_graph: vertex " + std::to_string(i) +
                              (p >= previous.num_vertices() ? " maps past the previous graph"
                                                            : " maps to a previous vertex twice"));
    }
    used[p] = true;
  }
  // Upper triangle: a new vertex's row is tested, a persisting one copies its pairs with the
  // other persisting vertices. The pairs (persisting i, new j > i) come from testing the new
  // vertices' rows below the diagonal afterwards, one vectorised row each instead of one test
  // per pair, written serially since they land in other rows.
  // Between ICP iterations a few matches change and the rest keep their order, so the persisting
  // vertices form a few runs that map to consecutive earlier vertices; a row copies each run as
  // a shifted bit range, a word at a time, instead of one bit lookup per pair (which took longer
  // than testing the pairs anew).
  const std::vector<PersistingRun> runs = persisting_runs(previous_vertex);
  ConsistencyGraph graph(n);
  fill_upper_rows(graph, options.threads, [&](std::size_t i, std::vector<std::uint8_t>& scratch) {
    const std::size_t pi = previous_vertex[i];
    if (pi == kNewVertex) {
      test_upper_row(invariant, graph, i, scratch);
      return;
    }
    std::uint64_t* row = graph.mutable_row(i);
    const std::uint64_t* earlier = previous.row(pi);
    // The runs ending after i, from the first one that does (runs ascend in the new indices).
    auto run = std::upper_bound(runs.begin(), runs.end(), i,
                                [](std::size_t v, const PersistingRun& r) { return v < r.end; });
    for (; run != runs.end(); ++run) {
      const std::size_t from = std::max(run->begin, i + 1);
      or_bit_range(earlier, run->earlier_begin + (from - run->begin), row, from, run->end - from);
    }
  });
  std::vector<std::uint8_t> consistent(n);
  for (const std::size_t j : fresh) {
    if (j == 0) continue;
    invariant.test_row(j, 0, j, consistent.data());
    for (std::size_t i = 0; i < j; ++i) {
      if (consistent[i] && previous_vertex[i] != kNewVertex) {
        graph.mutable_row(i)[j >> 6] |= std::uint64_t{1} << (j & 63);
      }
    }
  }
  graph.symmetrize_from_upper();
  return graph;
}

}  // namespace concord
