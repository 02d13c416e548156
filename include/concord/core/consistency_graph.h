// ConsistencyGraph: the undirected graph over correspondences whose edges join mutually
// consistent pairs (PCM). A maximum clique of it is the largest mutually consistent subset.
//
// Stored as one bitset row per vertex (64-bit words), N^2/8 bytes in all, which is what the
// clique solvers scan with popcount. Boost.Graph algorithms run on it through the view in
// concord/solvers/boost_graph_view.h. Built from any PairwiseInvariant by
// build_consistency_graph(), multi-threaded with a result that never depends on thread count.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "concord/core/invariant.h"
#include "concord/core/result.h"

namespace concord {

class ConsistencyGraph {
 public:
  explicit ConsistencyGraph(std::size_t num_vertices = 0);

  std::size_t num_vertices() const { return n_; }
  std::size_t num_edges() const;
  // Number of 64-bit words in each row: ceil(N / 64).
  std::size_t words_per_row() const { return words_; }
  // Edges / (N (N-1) / 2); 0 for N < 2.
  double density() const;

  bool has_edge(std::size_t u, std::size_t v) const {
    return (bits_[u * words_ + (v >> 6)] >> (v & 63)) & 1u;
  }
  // Adds the undirected edge {u, v}; u != v (self-loops are ignored).
  void add_edge(std::size_t u, std::size_t v);
  // The bitset row of v: bit w of word k is set iff {v, 64k + w} is an edge.
  const std::uint64_t* row(std::size_t v) const { return bits_.data() + v * words_; }
  std::uint64_t* mutable_row(std::size_t v) { return bits_.data() + v * words_; }

  std::size_t degree(std::size_t v) const;
  std::vector<std::size_t> neighbors(std::size_t v) const;
  // Calls f(u) for every neighbour u of v, ascending, without allocating.
  template <class F>
  void for_each_neighbor(std::size_t v, F&& f) const {
    const std::uint64_t* r = row(v);
    for (std::size_t k = 0; k < words_; ++k) {
      for (std::uint64_t w = r[k]; w != 0; w &= w - 1) {
        f(64 * k + static_cast<std::size_t>(std::countr_zero(w)));
      }
    }
  }
  // True iff the vertices are distinct, in range and pairwise adjacent.
  bool is_clique(const std::vector<std::size_t>& vertices) const;
  std::size_t memory_bytes() const { return bits_.size() * sizeof(std::uint64_t); }

  // Makes the graph symmetric by OR-ing every row's bits into the transposed positions.
  // Used by builders that fill only the upper triangle.
  void symmetrize_from_upper();

 private:
  std::size_t n_ = 0;
  std::size_t words_ = 0;
  std::vector<std::uint64_t> bits_;
};

struct GraphBuildOptions {
  int threads = 0;  // 0 = all hardware threads; the graph is identical for any count
  Status validate() const;
};

// Tests every pair i < j with the invariant and returns the graph. O(N^2) tests.
Result<ConsistencyGraph> build_consistency_graph(const PairwiseInvariant& invariant,
                                                 const GraphBuildOptions& options = {});

// previous_vertex[i] when vertex i has no counterpart in the earlier graph.
inline constexpr std::size_t kNewVertex = SIZE_MAX;

// The same graph for a correspondence set that overlaps an earlier one (ICP iterations, where
// most matches persist): vertex i was vertex previous_vertex[i] of `previous` (kNewVertex when
// new), and the pairs of two persisting vertices copy the earlier edge instead of being tested.
// Valid when a pair's consistency depends only on its two correspondences and the threshold is
// unchanged, as for every built-in invariant. kInvalidArgument when previous_vertex has the
// wrong size, an index out of range or one used twice.
Result<ConsistencyGraph> update_consistency_graph(const PairwiseInvariant& invariant,
                                                  const ConsistencyGraph& previous,
                                                  const std::vector<std::size_t>& previous_vertex,
                                                  const GraphBuildOptions& options = {});

}  // namespace concord
