#include "greedy_clique.h"

#include <algorithm>
#include <bit>
#include <numeric>

namespace concord::solvers {

std::vector<std::size_t> greedy_max_clique(const ConsistencyGraph& graph,
                                           const Degeneracy& degeneracy, std::size_t restarts) {
  const std::size_t n = graph.num_vertices();
  if (n == 0) return {};
  const std::size_t words = graph.words_per_row();
  const std::vector<std::size_t>& core = degeneracy.core_number;

  // rank[v]: position of v when sorted by (core desc, degree desc, index asc).
  std::vector<std::size_t> by_rank(n), degree(n), rank(n);
  for (std::size_t v = 0; v < n; ++v) degree[v] = graph.degree(v);
  std::iota(by_rank.begin(), by_rank.end(), std::size_t{0});
  std::sort(by_rank.begin(), by_rank.end(), [&](std::size_t a, std::size_t b) {
    if (core[a] != core[b]) return core[a] > core[b];
    if (degree[a] != degree[b]) return degree[a] > degree[b];
    return a < b;
  });
  for (std::size_t r = 0; r < n; ++r) rank[by_rank[r]] = r;

  std::vector<std::size_t> best(degeneracy.removal_order.begin() +
                                    static_cast<std::ptrdiff_t>(degeneracy.clique_tail_start),
                                degeneracy.removal_order.end());
  std::vector<bool> used_as_member(n, false);
  std::vector<std::uint64_t> candidates(words);
  std::vector<std::size_t> clique;
  std::size_t tried = 0;
  for (std::size_t r = 0; r < n && tried < restarts; ++r) {
    const std::size_t seed = by_rank[r];
    if (core[seed] + 1 <= best.size()) break;  // ranks are by core: no later seed can do better
    if (used_as_member[seed]) continue;
    ++tried;
    clique.assign(1, seed);
    const std::uint64_t* seed_row = graph.row(seed);
    std::copy(seed_row, seed_row + words, candidates.begin());
    while (true) {
      std::size_t pick = n;
      for (std::size_t k = 0; k < words; ++k) {
        for (std::uint64_t w = candidates[k]; w != 0; w &= w - 1) {
          const std::size_t u = 64 * k + static_cast<std::size_t>(std::countr_zero(w));
          if (pick == n || rank[u] < rank[pick]) pick = u;
        }
      }
      if (pick == n) break;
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
