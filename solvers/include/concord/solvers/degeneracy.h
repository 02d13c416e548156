// Degeneracy (smallest-last) ordering and core numbers of a ConsistencyGraph, with bucket queues
// over the bitset rows: O(V + E) over the degrees (Batagelj and Zaversnik), or for a
// near-complete graph (average complement degree <= 32) O(V^2 / 64 + complement edges) over the
// complement's degrees. The exact and greedy clique solvers order and prune by it; tests check
// it against boost::core_numbers.
#pragma once

#include <cstddef>
#include <vector>

#include "concord/core/consistency_graph.h"

namespace concord::solvers {

struct Degeneracy {
  // removal_order[k] is the k-th vertex removed: core numbers never decrease along it, and each
  // vertex has at most its core number of neighbours among those removed after it. The order
  // is deterministic (a function of the graph alone).
  std::vector<std::size_t> removal_order;
  std::vector<std::size_t> core_number;  // per vertex
  std::size_t max_core = 0;              // the graph's degeneracy; clique number <= max_core + 1
  // The first k at which the vertices not yet removed form a clique (every clique-size bound
  // argument stops here); those vertices, removal_order[k..], are a clique.
  std::size_t clique_tail_start = 0;
};

Degeneracy compute_degeneracy(const ConsistencyGraph& graph);

}  // namespace concord::solvers
