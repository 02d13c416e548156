#include "concord/solvers/boost_graph_view.h"

#include <boost/graph/core_numbers.hpp>
#include <boost/property_map/property_map.hpp>

namespace concord::solvers {

BoostGraph to_boost_graph(const ConsistencyGraph& graph) {
  const std::size_t n = graph.num_vertices();
  BoostGraph out(n);
  for (std::size_t u = 0; u < n; ++u) {
    for (const std::size_t v : graph.neighbors(u)) {
      if (v > u) boost::add_edge(u, v, out);
    }
  }
  return out;
}

std::vector<std::size_t> boost_core_numbers(const ConsistencyGraph& graph) {
  const BoostGraph g = to_boost_graph(graph);
  std::vector<std::size_t> core(graph.num_vertices(), 0);
  boost::core_numbers(
      g, boost::make_iterator_property_map(core.begin(), boost::get(boost::vertex_index, g)));
  return core;
}

}  // namespace concord::solvers
