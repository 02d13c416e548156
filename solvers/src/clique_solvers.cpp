#include "concord/solvers/clique_solvers.h"

namespace concord::solvers {

CliqueSolverRegistry& clique_solvers() {
  static CliqueSolverRegistry registry = [] {
    CliqueSolverRegistry r;
    r.add("exact",
          "proven maximum, anytime: exact-colour, or exact-mis on near-complete graphs "
          "(complement average degree <= 8; up to 32 a short exact-mis probe first)",
          [] { return make_exact_clique_solver(ExactMethod::kAuto); });
    r.add("exact-colour", "bitset branch and bound with a colouring bound (MCS/BBMC family)",
          [] { return make_exact_clique_solver(ExactMethod::kColouring); });
    r.add("exact-mis",
          "maximum independent set of the complement by branch and reduce (LP reduction)",
          [] { return make_exact_clique_solver(ExactMethod::kComplement); });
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
