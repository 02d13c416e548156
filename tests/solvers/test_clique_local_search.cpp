// The local search that raises the exact solver's incumbent (solvers/src, internal): it only
// ever returns cliques, never one smaller than its start, the same one on every run, and it
// finds the planted 75-clique of gen400_p0.9_75 that the greedy construction misses (47).
#include <gtest/gtest.h>

#include "clique_local_search.h"
#include "concord/io/dimacs.h"
#include "concord/solvers/clique_solvers.h"
#include "support/test_support.h"

namespace concord::solvers {
namespace {

TEST(CliqueLocalSearch, ReturnsCliquesNoSmallerThanItsStartAndIsDeterministic) {
  const Stopwatch clock;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const std::size_t n = 20 + 5 * (seed % 12);  // small enough for the exact oracle
    const double density = 0.1 + 0.85 * static_cast<double>(seed % 10) / 9.0;
    const ConsistencyGraph g = test::random_graph(n, density, seed + 31000);
    const std::vector<std::size_t> start = solve_max_clique(g, "greedy").vertices;
    LocalSearchBudget budget;
    budget.max_work = 50 * n * n;
    const std::vector<std::size_t> a = local_search_clique(g, start, budget, clock);
    const std::vector<std::size_t> b = local_search_clique(g, start, budget, clock);
    ASSERT_TRUE(g.is_clique(a)) << "seed " << seed;
    ASSERT_GE(a.size(), start.size()) << "seed " << seed;
    ASSERT_EQ(a, b) << "seed " << seed;
    ASSERT_LE(a.size(), solve_max_clique(g, "exact").vertices.size()) << "seed " << seed;
  }
}

TEST(CliqueLocalSearch, WholeGraphCliqueEndsTheSearch) {
  const ConsistencyGraph g = test::random_graph(12, 1.0, 5);
  LocalSearchBudget budget;
  budget.max_work = 100000;
  EXPECT_EQ(local_search_clique(g, {0}, budget, Stopwatch()).size(), 12u);
}

TEST(CliqueLocalSearch, FindsThePlantedCliqueGreedyMisses) {
  Result<io::DimacsGraph> g = io::read_dimacs(test::shared_data("dimacs/gen400_p0.9_75.clq"));
  ASSERT_TRUE(g.ok()) << g.status().message();
  const std::vector<std::size_t> start = solve_max_clique(g->graph, "greedy").vertices;
  ASSERT_LT(start.size(), 75u);
  LocalSearchBudget budget;
  budget.max_work = incumbent_search_work(g->graph.num_vertices());  // the exact solver's
  const std::vector<std::size_t> found = local_search_clique(g->graph, start, budget, Stopwatch());
  EXPECT_TRUE(g->graph.is_clique(found));
  EXPECT_EQ(found.size(), 75u);  // omega (OMEGA.tsv)
}

}  // namespace
}  // namespace concord::solvers
