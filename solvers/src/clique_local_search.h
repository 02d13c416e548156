// Local search for a large clique: the exact solver's way to raise its incumbent on graphs
// where the first nodes of the exact search show it will be long (internal header).
#pragma once

#include <algorithm>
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

// The work the exact solver grants the search for a better incumbent on an n-vertex graph:
// 25 n^2 visits, at most 5e6. gen400_p0.9_75's 75-clique takes about 1e6 visits (2000 moves of
// ~500), a quarter of this budget there; the cap keeps the search near 20 ms on any graph
// (about 4 ns a visit), small against the searches that get this far.
inline std::uint64_t incumbent_search_work(std::uint64_t n) {
  constexpr std::uint64_t kWorkPerSquaredVertex = 25;
  constexpr std::uint64_t kMaxWork = 5000000;
  return n > kMaxWork ? kMaxWork : std::min(kWorkPerSquaredVertex * n * n, kMaxWork);
}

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
