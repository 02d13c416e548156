#include "clique_local_search.h"

#include <algorithm>
#include <bit>

namespace concord::solvers {
namespace {

// Moves a swapped-out or perturbed-out vertex may not re-enter: long enough to leave a
// plateau's two-cycles, short against the clique sizes searched (DLS-MC uses 7 for penalties).
constexpr std::uint64_t kTabuTenure = 7;
// Consecutive swaps without a larger clique before the search perturbs instead.
constexpr std::uint64_t kPlateauLimit = 100;

// SplitMix64: a fixed, portable sequence (std distributions differ between libraries).
class SplitMix {
 public:
  explicit SplitMix(std::uint64_t seed) : state_(seed) {}
  std::size_t below(std::size_t n) {
    state_ += 0x9e3779b97f4a7c15ULL;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return static_cast<std::size_t>(z % n);
  }

 private:
  std::uint64_t state_;
};

class PlateauSearch {
 public:
  explicit PlateauSearch(const ConsistencyGraph& graph)
      : graph_(graph),
        n_(graph.num_vertices()),
        words_(graph.words_per_row()),
        in_clique_(n_, 0),
        missing_(n_, 0),
        tabu_until_(n_, 0) {}

  void add(std::size_t v) {
    in_clique_[v] = 1;
    clique_.push_back(v);
    for_each_non_neighbour(v, [&](std::size_t w) { ++missing_[w]; });
  }

  std::uint64_t work() const { return work_; }

  void remove(std::size_t u, std::uint64_t step) {
    in_clique_[u] = 0;
    clique_.erase(std::find(clique_.begin(), clique_.end(), u));
    for_each_non_neighbour(u, [&](std::size_t w) { --missing_[w]; });
    tabu_until_[u] = step + kTabuTenure;
  }

  // One pass over the vertices outside the clique and not tabu: those adjacent to every member
  // (adds) and those adjacent to all members but one (swaps).
  void collect_moves(std::uint64_t step) {
    adds_.clear();
    swaps_.clear();
    work_ += n_;
    for (std::size_t v = 0; v < n_; ++v) {
      if (in_clique_[v] || missing_[v] > 1 || tabu_until_[v] > step) continue;
      (missing_[v] == 0 ? adds_ : swaps_).push_back(v);
    }
  }
  const std::vector<std::size_t>& adds() const { return adds_; }
  const std::vector<std::size_t>& swaps() const { return swaps_; }

  // The one clique member not adjacent to v (v misses exactly one).
  std::size_t blocking_member(std::size_t v) const {
    for (const std::size_t u : clique_) {
      if (!graph_.has_edge(u, v)) return u;
    }
    return v;  // unreachable when missing_[v] == 1
  }

  // v enters; every member not adjacent to it leaves (and is tabu).
  void perturb(std::size_t v, std::uint64_t step) {
    std::vector<std::size_t> leaving;
    for (const std::size_t u : clique_) {
      if (!graph_.has_edge(u, v)) leaving.push_back(u);
    }
    for (const std::size_t u : leaving) remove(u, step);
    add(v);
  }

  const std::vector<std::size_t>& clique() const { return clique_; }
  bool in_clique(std::size_t v) const { return in_clique_[v] != 0; }

 private:
  template <typename F>
  void for_each_non_neighbour(std::size_t v, F&& f) {
    const std::uint64_t* row = graph_.row(v);
    work_ += words_;
    for (std::size_t k = 0; k < words_; ++k) {
      std::uint64_t bits = ~row[k];
      if (k + 1 == words_ && (n_ & 63) != 0) bits &= (std::uint64_t{1} << (n_ & 63)) - 1;
      for (; bits != 0; bits &= bits - 1) {
        ++work_;
        const std::size_t w = 64 * k + static_cast<std::size_t>(std::countr_zero(bits));
        if (w != v) f(w);
      }
    }
  }

  const ConsistencyGraph& graph_;
  std::size_t n_;
  std::size_t words_;
  std::vector<unsigned char> in_clique_;
  std::vector<std::size_t> missing_;  // clique members not adjacent to the vertex
  std::vector<std::uint64_t> tabu_until_;
  std::vector<std::size_t> clique_, adds_, swaps_;
  std::uint64_t work_ = 0;
};

}  // namespace

std::vector<std::size_t> local_search_clique(const ConsistencyGraph& graph,
                                             const std::vector<std::size_t>& start,
                                             const LocalSearchBudget& budget,
                                             const Stopwatch& clock) {
  std::vector<std::size_t> best = start;
  const std::size_t n = graph.num_vertices();
  if (n == 0) return best;
  PlateauSearch search(graph);
  for (const std::size_t v : start) search.add(v);
  SplitMix rng(0x636f6e636f7264ULL);  // fixed: results must not depend on the run
  std::uint64_t plateau = 0;
  Deadline deadline(clock, budget.deadline_s);
  for (std::uint64_t step = 1; search.work() < budget.max_work; ++step) {
    if (deadline.expired()) break;
    search.collect_moves(step);
    const std::vector<std::size_t>& adds = search.adds();
    if (!adds.empty()) {
      search.add(adds[rng.below(adds.size())]);
      if (search.clique().size() > best.size()) {
        best = search.clique();
        plateau = 0;
      }
      continue;
    }
    const std::vector<std::size_t>& swaps = search.swaps();
    if (!swaps.empty() && plateau < kPlateauLimit) {
      const std::size_t v = swaps[rng.below(swaps.size())];
      search.remove(search.blocking_member(v), step);
      search.add(v);
      ++plateau;
      continue;
    }
    if (search.clique().size() == n) break;  // the whole graph is a clique
    std::size_t v = rng.below(n);
    while (search.in_clique(v)) v = (v + 1) % n;
    search.perturb(v, step);
    if (search.clique().size() > best.size()) best = search.clique();
    plateau = 0;
  }
  std::sort(best.begin(), best.end());
  return best;
}

}  // namespace concord::solvers
