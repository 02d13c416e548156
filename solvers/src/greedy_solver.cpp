// The `greedy` solver: restarts from the highest-core vertices (greedy_clique.h).
#include "concord/solvers/clique_solvers.h"
#include "concord/solvers/degeneracy.h"
#include "greedy_clique.h"
#include "timed_solver.h"

namespace concord::solvers {
namespace {

class GreedyCliqueSolver final : public TimedCliqueSolver {
 public:
  std::string name() const override { return "greedy"; }
  bool is_exact() const override { return false; }

  void run(const ConsistencyGraph& graph, const CliqueOptions& options, const Stopwatch& /*clock*/,
           CliqueResult& result) const override {
    const Degeneracy degeneracy = compute_degeneracy(graph);
    result.vertices = start_clique(
        greedy_max_clique(graph, degeneracy, kGreedyRestarts, options.initial_clique.size()),
        options);
    result.upper_bound = graph.num_vertices() == 0 ? 0 : degeneracy.max_core + 1;
    result.proven_optimal = result.vertices.size() == result.upper_bound;
    result.nodes_explored = kGreedyRestarts;
  }
};

}  // namespace

std::unique_ptr<MaxCliqueSolver> make_greedy_clique_solver() {
  return std::make_unique<GreedyCliqueSolver>();
}

}  // namespace concord::solvers
