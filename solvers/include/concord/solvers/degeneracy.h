// Degeneracy (smallest-last) ordering and core numbers of a ConsistencyGraph, with bucket queues
// over the bitset rows: O(V + E) over the degrees (Batagelj and Zaversnik), or
// O(V^2 / 64 + complement edges) over the complement's degrees (the default for near-complete
// graphs, average complement degree <= 32). The exact and greedy clique solvers order and prune by
// it; tests check it against boost::core_numbers.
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

// Two bucket queues that give valid smallest-last orders (and the same core numbers) but break
// ties between vertices of equal current degree differently: over the degrees, a vertex whose
// degree just dropped queues behind those already at its new degree; over the complement's
// degrees, a non-neighbour of the removed vertex (its degree kept while the others' dropped)
// queues in front of them. kAuto takes the complement's for near-complete graphs (where it is
// the cheaper one) and the degrees' elsewhere. The exact solver's colouring search is sensitive to
// the tie order, so it runs the other order beside its own (exact_clique.cpp).
enum class DegeneracyQueue { kAuto, kByDegree, kByComplementDegree };

Degeneracy compute_degeneracy(const ConsistencyGraph& graph,
                              DegeneracyQueue queue = DegeneracyQueue::kAuto);

// The queue kAuto picks for this graph.
DegeneracyQueue default_degeneracy_queue(const ConsistencyGraph& graph);

}  // namespace concord::solvers
