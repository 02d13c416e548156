#include "concord/solvers/degeneracy.h"

#include <algorithm>
#include <bit>

#include "complement_search.h"

namespace concord::solvers {

namespace {

// Batagelj-Zaversnik bin sort: vertices sit in an array sorted by current degree; removing the
// front vertex decrements each remaining neighbour's degree by moving it one bin down. O(V + E).
std::vector<std::size_t> removal_by_degree(const ConsistencyGraph& graph,
                                           std::vector<std::size_t>& core_number) {
  const std::size_t n = graph.num_vertices();
  std::vector<std::size_t> degree(n);
  std::size_t max_degree = 0;
  for (std::size_t v = 0; v < n; ++v) {
    degree[v] = graph.degree(v);
    max_degree = std::max(max_degree, degree[v]);
  }
  std::vector<std::size_t> bin_start(max_degree + 2, 0);
  for (std::size_t v = 0; v < n; ++v) ++bin_start[degree[v] + 1];
  for (std::size_t d = 1; d < bin_start.size(); ++d) bin_start[d] += bin_start[d - 1];
  std::vector<std::size_t> vert(n), pos(n);
  {
    std::vector<std::size_t> next(bin_start.begin(), bin_start.end() - 1);
    for (std::size_t v = 0; v < n; ++v) {
      pos[v] = next[degree[v]]++;
      vert[pos[v]] = v;
    }
  }
  std::vector<std::size_t>& bin = bin_start;  // bin[d] = first position holding degree d
  const std::size_t words = graph.words_per_row();
  // Vertices not yet removed: a removed neighbour needs no update, and masking the row skips
  // it by the word (on average half of each row is already removed).
  std::vector<std::uint64_t> present(words, ~std::uint64_t{0});
  if (n % 64 != 0) present[words - 1] = (std::uint64_t{1} << (n % 64)) - 1;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t v = vert[i];
    if (degree[v] + i + 1 == n) {
      // The minimum degree among the n - i vertices left is n - i - 1 (degrees above the
      // current core are exact, and none exceeds it): they form a clique, every later removal
      // decrements nothing, and each keeps its degree as core number. Stopping here gives the
      // same order and cores without visiting the clique's edges (PCM: most of the graph).
      for (std::size_t j = i; j < n; ++j) core_number[vert[j]] = degree[vert[j]];
      break;
    }
    core_number[v] = degree[v];
    present[v >> 6] &= ~(std::uint64_t{1} << (v & 63));
    const std::uint64_t* row = graph.row(v);
    for (std::size_t k = 0; k < words; ++k) {
      for (std::uint64_t w = row[k] & present[k]; w != 0; w &= w - 1) {
        const std::size_t u = 64 * k + static_cast<std::size_t>(std::countr_zero(w));
        if (degree[u] > degree[v]) {
          const std::size_t du = degree[u];
          const std::size_t pu = pos[u];
          const std::size_t pw = bin[du];
          const std::size_t w_vertex = vert[pw];
          if (u != w_vertex) {
            vert[pu] = w_vertex;
            pos[w_vertex] = pu;
            vert[pw] = u;
            pos[u] = pw;
          }
          ++bin[du];
          --degree[u];
        }
      }
    }
  }
  return vert;
}

// The same order for a dense graph from its sparse complement. Among the r vertices left, a
// vertex's degree is r - 1 - c with c its complement degree among them, so the minimum-degree
// vertex is the one of largest c; removing v lowers r for all and c only for v's complement
// neighbours. Vertices sit sorted by c, largest first; a decremented vertex moves to the back
// of its bin, which then belongs to the next bin down. O(V^2 / 64 + complement edges).
std::vector<std::size_t> removal_by_complement_degree(const ConsistencyGraph& graph,
                                                      std::vector<std::size_t>& core_number) {
  const std::size_t n = graph.num_vertices();
  const std::size_t words = graph.words_per_row();
  std::vector<std::size_t> cdeg(n);
  for (std::size_t v = 0; v < n; ++v) cdeg[v] = n - 1 - graph.degree(v);
  const std::size_t max_cdeg = *std::max_element(cdeg.begin(), cdeg.end());
  // bin_end[c]: one past the last position holding complement degree c (bins descend in c).
  std::vector<std::size_t> bin_end(max_cdeg + 1, 0);
  for (std::size_t v = 0; v < n; ++v) ++bin_end[cdeg[v]];
  for (std::size_t j = 0, total = 0; j <= max_cdeg; ++j) {
    const std::size_t c = max_cdeg - j;
    total += bin_end[c];
    bin_end[c] = total;
  }
  std::vector<std::size_t> vert(n), pos(n);
  {
    std::vector<std::size_t> next(max_cdeg + 1);
    for (std::size_t c = 0; c <= max_cdeg; ++c) {
      next[c] = c == max_cdeg ? 0 : bin_end[c + 1];
    }
    for (std::size_t v = 0; v < n; ++v) {
      pos[v] = next[cdeg[v]]++;
      vert[pos[v]] = v;
    }
  }
  std::vector<std::uint64_t> remaining(words, 0);
  for (std::size_t v = 0; v < n; ++v) remaining[v >> 6] |= std::uint64_t{1} << (v & 63);
  std::size_t core = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t v = vert[i];
    const std::size_t left = n - i;  // v included
    core = std::max(core, left - 1 - cdeg[v]);
    core_number[v] = core;
    remaining[v >> 6] &= ~(std::uint64_t{1} << (v & 63));
    const std::uint64_t* row = graph.row(v);
    for (std::size_t k = 0; k < words; ++k) {
      for (std::uint64_t w = ~row[k] & remaining[k]; w != 0; w &= w - 1) {
        const std::size_t u = 64 * k + static_cast<std::size_t>(std::countr_zero(w));
        const std::size_t cu = cdeg[u];
        const std::size_t last = --bin_end[cu];  // the back of u's bin joins bin cu - 1
        const std::size_t w_vertex = vert[last];
        if (u != w_vertex) {
          vert[pos[u]] = w_vertex;
          pos[w_vertex] = pos[u];
          vert[last] = u;
          pos[u] = last;
        }
        --cdeg[u];
      }
    }
  }
  return vert;
}

}  // namespace

DegeneracyQueue default_degeneracy_queue(const ConsistencyGraph& graph) {
  // Near-complete graphs (PCM's, mostly consistent matches) are ordered over the complement,
  // which has a few edges per vertex where the graph has hundreds: there `exact` searches the
  // complement, whose result does not depend on the order.
  const std::size_t n = graph.num_vertices();
  if (n == 0) return DegeneracyQueue::kByDegree;
  const std::size_t twice_complement_edges = n * (n - 1) - 2 * graph.num_edges();
  return twice_complement_edges <= kComplementProbeMaxDegree * n
             ? DegeneracyQueue::kByComplementDegree
             : DegeneracyQueue::kByDegree;
}

Degeneracy compute_degeneracy(const ConsistencyGraph& graph, DegeneracyQueue queue) {
  const std::size_t n = graph.num_vertices();
  Degeneracy out;
  out.core_number.assign(n, 0);
  if (n == 0) return out;
  if (queue == DegeneracyQueue::kAuto) queue = default_degeneracy_queue(graph);
  const std::vector<std::size_t> vert = queue == DegeneracyQueue::kByComplementDegree
                                            ? removal_by_complement_degree(graph, out.core_number)
                                            : removal_by_degree(graph, out.core_number);
  const std::size_t words = graph.words_per_row();
  out.removal_order = vert;
  out.max_core = *std::max_element(out.core_number.begin(), out.core_number.end());

  // Longest suffix of the removal order that is a clique: grow it from the end while the next
  // vertex is adjacent to every vertex already in it.
  std::vector<std::uint64_t> tail(words, 0);
  std::size_t start = n;
  while (start > 0) {
    const std::size_t v = vert[start - 1];
    const std::uint64_t* row = graph.row(v);
    bool adjacent_to_all = true;
    for (std::size_t k = 0; k < words && adjacent_to_all; ++k) {
      adjacent_to_all = (row[k] & tail[k]) == tail[k];
    }
    if (!adjacent_to_all) break;
    tail[v >> 6] |= std::uint64_t{1} << (v & 63);
    --start;
  }
  out.clique_tail_start = start;
  return out;
}

}  // namespace concord::solvers
