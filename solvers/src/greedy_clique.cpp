#include "greedy_clique.h"

#include <algorithm>
#include <bit>
#include <numeric>

namespace concord::solvers {

std::vector<std::size_t> greedy_max_clique(const ConsistencyGraph& graph,
                                           const Degeneracy& degeneracy, std::size_t restarts,
                                           std::size_t to_beat) {
  const std::size_t n = graph.num_vertices();
  if (n == 0) return {};
  const std::size_t words = graph.words_per_row();
  const std::vector<std::size_t>& core = degeneracy.core_number;
  std::vector<std::size_t> best(
      degeneracy.removal_order.begin() + static_cast<std::ptrdiff_t>(degeneracy.clique_tail_start),
      degeneracy.removal_order.end());
  if (degeneracy.max_core + 1 <= std::max(best.size(), to_beat)) {  // no seed can do better
    std::sort(best.begin(), best.end());
    return best;
  }

  // by_rank: the vertices sorted by (core desc, degree desc, index asc).
  std::vector<std::size_t> by_rank(n), degree(n);
  for (std::size_t v = 0; v < n; ++v) degree[v] = graph.degree(v);
  std::iota(by_rank.begin(), by_rank.end(), std::size_t{0});
  std::sort(by_rank.begin(), by_rank.end(), [&](std::size_t a, std::size_t b) {
    if (core[a] != core[b]) return core[a] > core[b];
    if (degree[a] != degree[b]) return degree[a] > degree[b];
    return a < b;
  });

  std::vector<bool> used_as_member(n, false);
  std::vector<std::uint64_t> candidates(words);
  std::vector<std::size_t> clique;
  std::size_t tried = 0;
  for (std::size_t r = 0; r < n && tried < restarts; ++r) {
    const std::size_t seed = by_rank[r];
    // Ranks are by core: no later seed can do better.
    if (core[seed] + 1 <= std::max(best.size(), to_beat)) break;
    if (used_as_member[seed]) continue;
    ++tried;
    clique.assign(1, seed);
    const std::uint64_t* seed_row = graph.row(seed);
    std::copy(seed_row, seed_row + words, candidates.begin());
    // Each step adds the best-ranked candidate. Candidates only ever leave the set, so one pass
    // down the rank order meets them in that order: O(n + |clique| words) per restart instead of
    // a scan of all candidates per added vertex (dense graphs: clique ~ n).
    for (std::size_t at = 0; at < n; ++at) {
      const std::size_t pick = by_rank[at];
      if ((candidates[pick >> 6] >> (pick & 63) & 1U) == 0) continue;
      clique.push_back(pick);
      const std::uint64_t* row = graph.row(pick);
      for (std::size_t k = 0; k < words; ++k) candidates[k] &= row[k];
    }
    for (const std::size_t v : clique) used_as_member[v] = true;
    if (clique.size() > best.size()) best = clique;
  }
  std::sort(best.begin(), best.end());
  return best;
}

}  // namespace concord::solvers
