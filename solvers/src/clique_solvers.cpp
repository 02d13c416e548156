#include "concord/solvers/clique_solvers.h"

namespace concord::solvers {

CliqueSolverRegistry& clique_solvers() {
  static CliqueSolverRegistry registry = [] {
    CliqueSolverRegistry r;
    r.add("exact", "bitset branch and bound with colouring bound; proven maximum, anytime",
          make_exact_clique_solver);
    r.add("greedy", "restarted greedy by core number; fast heuristic", make_greedy_clique_solver);
    r.add("kcore", "max k-core peeled to a clique (ROBIN-style)", make_kcore_clique_solver);
    r.add("bron-kerbosch", "Boost.Graph Bron-Kerbosch enumeration; exponential test oracle",
          make_bron_kerbosch_clique_solver);
    return r;
  }();
  return registry;
}

CliqueResult solve_max_clique(const ConsistencyGraph& graph, std::string_view solver,
                              const CliqueOptions& options) {
  Result<std::unique_ptr<MaxCliqueSolver>> made = clique_solvers().create(solver);
  if (!made.ok()) {
    CliqueResult result;
    result.status = made.status();
    return result;
  }
  return made.value()->solve(graph, options);
}

}  // namespace concord::solvers
