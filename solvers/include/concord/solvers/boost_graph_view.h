// The Boost.Graph view of a ConsistencyGraph: an undirected adjacency_list with the same vertex
// numbering, so Boost.Graph algorithms (core_numbers, connected_components,
// bron_kerbosch_all_cliques, ...) run on a consistency graph directly.
#pragma once

#include <boost/graph/adjacency_list.hpp>

#include "concord/core/consistency_graph.h"

namespace concord::solvers {

using BoostGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;

BoostGraph to_boost_graph(const ConsistencyGraph& graph);

// Core number of every vertex computed by boost::core_numbers.
std::vector<std::size_t> boost_core_numbers(const ConsistencyGraph& graph);

}  // namespace concord::solvers
