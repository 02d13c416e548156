// The `bron-kerbosch` solver: boost::bron_kerbosch_all_cliques enumerates every maximal clique
// of the Boost.Graph view; the largest (first found on ties) is the answer. Exponential in the
// worst case: it is the independent oracle the tests compare the exact solver against. A time
// limit stops the enumeration (by an exception thrown from the visitor, Boost's only exit).
#include <algorithm>
#include <boost/graph/bron_kerbosch_all_cliques.hpp>

#include "concord/solvers/boost_graph_view.h"
#include "concord/solvers/clique_solvers.h"
#include "timed_solver.h"

namespace concord::solvers {
namespace {

struct EnumerationStopped {};

struct LargestCliqueVisitor {
  std::vector<std::size_t>* best;
  std::uint64_t* visited;
  Deadline* deadline;

  template <class Clique, class Graph>
  void clique(const Clique& c, const Graph&) {
    ++*visited;
    if (c.size() > best->size()) best->assign(c.begin(), c.end());
    if (deadline->expired()) throw EnumerationStopped{};
  }
};

class BronKerboschCliqueSolver final : public TimedCliqueSolver {
 public:
  std::string name() const override { return "bron-kerbosch"; }
  bool is_exact() const override { return true; }

  void run(const ConsistencyGraph& graph, const CliqueOptions& options, const Stopwatch& clock,
           CliqueResult& result) const override {
    const BoostGraph g = to_boost_graph(graph);
    Deadline deadline(clock, options.time_limit_s);
    LargestCliqueVisitor visitor{&result.vertices, &result.nodes_explored, &deadline};
    bool finished = true;
    try {
      boost::bron_kerbosch_all_cliques(g, visitor, 1);
    } catch (const EnumerationStopped&) {
      finished = false;
    }
    std::sort(result.vertices.begin(), result.vertices.end());
    if (finished) {
      result.proven_optimal = true;
      result.upper_bound = result.vertices.size();
    } else {
      result.upper_bound = graph.num_vertices();
      result.status = Status(
          StatusCode::kTimeLimit,
          "bron-kerbosch enumeration stopped by the time limit; clique is the best found so far");
    }
  }
};

}  // namespace

std::unique_ptr<MaxCliqueSolver> make_bron_kerbosch_clique_solver() {
  return std::make_unique<BronKerboschCliqueSolver>();
}

}  // namespace concord::solvers
