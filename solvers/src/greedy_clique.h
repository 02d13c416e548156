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
// Returns the largest clique found, sorted ascending. Seeds whose core number admits no clique
// larger than `to_beat` are not tried: a caller holding a clique of that size (a warm start)
// keeps it unless greedy finds a larger one, which only the other seeds can give, so skipping
// them changes nothing it returns.
std::vector<std::size_t> greedy_max_clique(const ConsistencyGraph& graph,
                                           const Degeneracy& degeneracy, std::size_t restarts,
                                           std::size_t to_beat = 0);

// Number of seeds the `greedy` solver tries: enough to escape one bad seed in the
// registration graphs concord builds, few enough to stay well under a millisecond at N = 1000.
inline constexpr std::size_t kGreedyRestarts = 16;

}  // namespace concord::solvers
