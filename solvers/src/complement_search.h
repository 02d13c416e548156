// Maximum clique of a near-complete graph as the maximum independent set of its sparse
// complement (internal to the `exact` solver).
//
// Why: PCM graphs are often near-complete (few outliers, or long pose-graph chains whose wide
// covariance admits almost every pair: w20000 at 30% wrong closures gives 9671 vertices at
// density 0.9992). There a colouring bound is nearly useless, since every colour class of a
// near-complete graph holds one or two vertices, while the complement has a few edges per vertex
// and is the natural object: a clique of G is an independent set of its complement H.
//
// Branch and reduce on H, with undo trails instead of copies:
// - reductions, applied until none fires: a vertex whose neighbourhood is a clique (degree 0, 1,
//   or 2-3 with adjacent neighbours) is in some maximum independent set: take it; a vertex v with
//   a neighbour u such that N[u] is a subset of N[v] can be left out: delete v;
// - bound: taken + alive - |a maximal matching of the alive part| (an independent set holds at
//   most one end of each matched edge);
// - branch on a vertex of maximum degree: leave it out first (a hub is rarely in the maximum
//   set), then take it.
// Anytime like the rest of `exact`: the clock is read at every node (each costs O(vertices +
// edges)); on timeout the best set so far is returned with the root bound.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "concord/core/clique.h"
#include "concord/core/consistency_graph.h"
#include "stopwatch.h"

namespace concord::solvers {

struct ComplementSearchResult {
  std::vector<std::size_t> clique;  // empty when nothing beats the given lower bound
  std::size_t upper_bound = 0;
  bool timed_out = false;
  std::uint64_t nodes = 0;
};

// How `exact` uses this search on the subgraph induced by `vertices` (ascending), by the
// complement's average degree there: skip it (dense complement: colouring), probe it with a node
// budget of kComplementProbeNodes and fall back to colouring if the probe does not settle the
// graph, or search with it alone (sparse complement).
enum class ComplementPlan { kSkip, kProbe, kSearch };
ComplementPlan plan_complement_search(const ConsistencyGraph& graph,
                                      const std::vector<std::size_t>& vertices);
// The same for the whole graph.
ComplementPlan plan_complement_search(const ConsistencyGraph& graph);
inline constexpr std::uint64_t kComplementProbeNodes = 32;
// The plan's bands in average complement degree: search up to kComplementSearchMaxDegree,
// probe up to kComplementProbeMaxDegree.
inline constexpr std::size_t kComplementSearchMaxDegree = 8;
inline constexpr std::size_t kComplementProbeMaxDegree = 32;

// Searches the subgraph induced by `vertices` (ascending; a clique larger than lower_bound
// must lie inside it) for a clique larger than lower_bound until `clock` reaches
// options.time_limit_s or options.node_limit nodes are explored (0: no limit). The clique is
// in graph vertices, ascending.
ComplementSearchResult max_clique_by_complement(const ConsistencyGraph& graph,
                                                const std::vector<std::size_t>& vertices,
                                                std::size_t lower_bound,
                                                const CliqueOptions& options,
                                                const Stopwatch& clock);

}  // namespace concord::solvers
