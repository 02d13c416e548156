// Local search for a large clique: the exact solver's way to raise its incumbent on graphs
// where the first nodes of the exact search show it will be long (internal header).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "concord/core/consistency_graph.h"
#include "stopwatch.h"

namespace concord::solvers {

struct LocalSearchBudget {
  // Vertex visits: each move scans every vertex and updates the non-neighbours of the vertices
  // it moves. Counting work rather than moves keeps the cost proportional on sparse graphs,
  // whose moves touch many more non-neighbours. The result depends on it.
  std::uint64_t max_work = 0;
  double deadline_s = 0.0;  // on the solve's clock, in seconds; 0 = none
};

// Plateau search in the manner of Grosso, Locatelli & Pullan's iterated local search and
// DLS-MC (without vertex penalties). From `start` (a clique), each move adds a vertex adjacent
// to the whole clique when one exists, else swaps in a vertex adjacent to all members but one
// (the swapped-out member is tabu for a few moves, so the plateau is explored rather than
// cycled), and when neither exists or the plateau has gone on too long without a larger
// clique, perturbs: a random vertex enters and its non-neighbours leave. Random choices come
// from a fixed-seed generator, so the result depends only on the graph, `start` and
// max_work (and on the deadline, when it is hit first). Returns the largest clique seen,
// sorted ascending.
std::vector<std::size_t> local_search_clique(const ConsistencyGraph& graph,
                                             const std::vector<std::size_t>& start,
                                             const LocalSearchBudget& budget,
                                             const Stopwatch& clock);

}  // namespace concord::solvers
