#include "concord/solvers/degeneracy.h"

#include <algorithm>
#include <bit>

namespace concord::solvers {

// Batagelj-Zaversnik bin sort: vertices sit in an array sorted by current degree; removing the
// front vertex decrements each remaining neighbour's degree by moving it one bin down. O(V + E).
Degeneracy compute_degeneracy(const ConsistencyGraph& graph) {
  const std::size_t n = graph.num_vertices();
  Degeneracy out;
  out.core_number.assign(n, 0);
  if (n == 0) return out;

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
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t v = vert[i];
    out.core_number[v] = degree[v];
    const std::uint64_t* row = graph.row(v);
    for (std::size_t k = 0; k < words; ++k) {
      for (std::uint64_t w = row[k]; w != 0; w &= w - 1) {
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
