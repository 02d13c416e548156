// Greedy clique construction shared by the greedy solver and the exact solver's initial bound
// (internal header).
#pragma once

#include <cstddef>
#include <vector>

#include "concord/core/consistency_graph.h"
#include "concord/solvers/degeneracy.h"

namespace concord::solvers {

// Restarts from up to `restarts` seed vertices of highest core number (seeds already inside a
// found clique are skipped); each grows a clique by repeatedly adding the candidate of highest
// core number (ties: higher degree, then lower index). Also considers the degeneracy tail clique.
// Returns the largest clique found, sorted ascending.
std::vector<std::size_t> greedy_max_clique(const ConsistencyGraph& graph,
                                           const Degeneracy& degeneracy, std::size_t restarts);

// Number of seeds the `greedy` solver tries: enough to escape one bad seed in the
// registration graphs concord builds, few enough to stay well under a millisecond at N = 1000.
inline constexpr std::size_t kGreedyRestarts = 16;

}  // namespace concord::solvers
