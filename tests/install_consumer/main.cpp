#include <iostream>

#include "concord/core/consistency_graph.h"
#include "concord/solvers/clique_solvers.h"

int main() {
  concord::ConsistencyGraph graph(4);
  graph.add_edge(0, 1);
  graph.add_edge(1, 2);
  graph.add_edge(0, 2);
  graph.add_edge(2, 3);
  const concord::CliqueResult result = concord::solvers::solve_max_clique(graph, "exact");
  std::cout << "clique of " << result.vertices.size() << "\n";
  return result.vertices.size() == 3 ? 0 : 1;
}
