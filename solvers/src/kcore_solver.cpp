// The `kcore` solver (ROBIN-style): the max k-core found by boost::core_numbers, peeled by
// repeatedly removing a vertex of minimum degree inside it until what is left is a clique.
// The max k-core alone is not a clique; peeling keeps the result a valid clique while staying
// O(k-core size^2) and typically close to it on consistency graphs, whose inliers form the
// densest core.
#include <algorithm>

#include "concord/solvers/boost_graph_view.h"
#include "concord/solvers/clique_solvers.h"
#include "timed_solver.h"

namespace concord::solvers {
namespace {

class KCoreCliqueSolver final : public TimedCliqueSolver {
 public:
  std::string name() const override { return "kcore"; }
  bool is_exact() const override { return false; }

  void run(const ConsistencyGraph& graph, const CliqueOptions& /*options*/,
           const Stopwatch& /*clock*/, CliqueResult& result) const override {
    const std::size_t n = graph.num_vertices();
    if (n == 0) {
      result.proven_optimal = true;
      return;
    }
    const std::vector<std::size_t> core = boost_core_numbers(graph);
    const std::size_t k_max = *std::max_element(core.begin(), core.end());
    std::vector<std::size_t> members;
    for (std::size_t v = 0; v < n; ++v) {
      if (core[v] == k_max) members.push_back(v);
    }
    // Degrees inside the current member set; peel the minimum (lowest index on ties).
    std::vector<std::size_t> inner_degree(members.size(), 0);
    for (std::size_t a = 0; a < members.size(); ++a) {
      for (std::size_t b = a + 1; b < members.size(); ++b) {
        if (graph.has_edge(members[a], members[b])) {
          ++inner_degree[a];
          ++inner_degree[b];
        }
      }
    }
    std::vector<bool> alive(members.size(), true);
    std::size_t alive_count = members.size();
    while (alive_count > 1) {
      std::size_t worst = members.size();
      for (std::size_t a = 0; a < members.size(); ++a) {
        if (alive[a] && (worst == members.size() || inner_degree[a] < inner_degree[worst])) {
          worst = a;
        }
      }
      if (inner_degree[worst] == alive_count - 1) break;  // minimum degree = size - 1: a clique
      alive[worst] = false;
      --alive_count;
      for (std::size_t b = 0; b < members.size(); ++b) {
        if (alive[b] && graph.has_edge(members[worst], members[b])) --inner_degree[b];
      }
      ++result.nodes_explored;
    }
    for (std::size_t a = 0; a < members.size(); ++a) {
      if (alive[a]) result.vertices.push_back(members[a]);
    }
    result.upper_bound = k_max + 1;
    result.proven_optimal = result.vertices.size() == result.upper_bound;
  }
};

}  // namespace

std::unique_ptr<MaxCliqueSolver> make_kcore_clique_solver() {
  return std::make_unique<KCoreCliqueSolver>();
}

}  // namespace concord::solvers
