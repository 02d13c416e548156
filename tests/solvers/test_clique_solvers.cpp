#include <gtest/gtest.h>

#include <bit>
#include <chrono>

#include "complement_search.h"
#include "concord/solvers/clique_solvers.h"
#include "support/test_support.h"

namespace concord::solvers {
namespace {

// Obviously-correct oracle: enumerate every clique (vertices added in increasing order).
std::size_t brute_force_omega(const std::vector<std::uint32_t>& adj, std::uint32_t candidates,
                              std::size_t size) {
  std::size_t best = size;
  while (candidates != 0) {
    const int v = std::countr_zero(candidates);
    candidates &= candidates - 1;
    best = std::max(best, brute_force_omega(adj, candidates & adj[v], size + 1));
  }
  return best;
}

std::size_t brute_force_omega(const ConsistencyGraph& g) {
  const std::size_t n = g.num_vertices();
  std::vector<std::uint32_t> adj(n, 0);
  for (std::size_t u = 0; u < n; ++u) {
    for (const std::size_t v : g.neighbors(u)) adj[u] |= 1u << v;
  }
  const std::uint32_t all = n == 32 ? ~0u : (1u << n) - 1u;
  return brute_force_omega(adj, all, 0);
}

TEST(CliqueSolvers, RegistryHasBuiltins) {
  const std::vector<std::string> names = clique_solvers().names();
  EXPECT_EQ(names, (std::vector<std::string>{"bron-kerbosch", "exact", "exact-colour", "exact-mis",
                                             "greedy", "kcore"}));
  const CliqueResult bad = solve_max_clique(ConsistencyGraph(3), "pmc");
  EXPECT_EQ(bad.status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(
      bad.status.message().find("valid: bron-kerbosch, exact, exact-colour, exact-mis, greedy"),
      std::string::npos);
}

TEST(CliqueSolvers, UserSolverCanBeRegistered) {
  class SingleVertex final : public MaxCliqueSolver {
   public:
    std::string name() const override { return "single"; }
    bool is_exact() const override { return false; }
    CliqueResult solve(const ConsistencyGraph& g, const CliqueOptions&) const override {
      CliqueResult r;
      if (g.num_vertices() > 0) r.vertices = {0};
      return r;
    }
  };
  CliqueSolverRegistry registry = clique_solvers();
  registry.add("single", "first vertex", [] { return std::make_unique<SingleVertex>(); });
  Result<std::unique_ptr<MaxCliqueSolver>> solver = registry.create("single");
  ASSERT_TRUE(solver.ok());
  EXPECT_EQ((*solver)->solve(ConsistencyGraph(4), {}).vertices.size(), 1u);
  EXPECT_FALSE(clique_solvers().contains("single"));  // the copy was extended, not the original
}

TEST(CliqueSolvers, EmptyAndTrivialGraphs) {
  for (const std::string& name : clique_solvers().names()) {
    const CliqueResult empty = solve_max_clique(ConsistencyGraph(0), name);
    EXPECT_TRUE(empty.status.ok()) << name;
    EXPECT_TRUE(empty.vertices.empty()) << name;
    const CliqueResult isolated = solve_max_clique(ConsistencyGraph(5), name);
    EXPECT_EQ(isolated.vertices.size(), 1u) << name;
  }
}

TEST(CliqueSolvers, RejectsBadOptions) {
  CliqueOptions options;
  options.time_limit_s = -1.0;
  for (const std::string& name : clique_solvers().names()) {
    EXPECT_EQ(solve_max_clique(ConsistencyGraph(3), name, options).status.code(),
              StatusCode::kInvalidArgument)
        << name;
  }
}

// Property test over thousands of random graphs (N <= 24, densities 0.1..0.95): exact and
// bron-kerbosch equal brute force and prove it; every answer is a clique; greedy and kcore
// never exceed the optimum; upper bounds are valid.
TEST(CliqueSolvers, MatchBruteForceOnRandomGraphs) {
  int graphs = 0;
  for (std::uint64_t seed = 0; seed < 3000; ++seed) {
    Rng rng(seed);
    const std::size_t n = 1 + rng.below(24);
    const double density = 0.1 + 0.85 * rng.uniform();
    const ConsistencyGraph g = test::random_graph(n, density, seed + 100000);
    const std::size_t omega = brute_force_omega(g);
    for (const std::string& name : clique_solvers().names()) {
      const CliqueResult r = solve_max_clique(g, name);
      ASSERT_TRUE(r.status.ok()) << name;
      ASSERT_TRUE(g.is_clique(r.vertices)) << name << " seed " << seed;
      ASSERT_TRUE(std::is_sorted(r.vertices.begin(), r.vertices.end()));
      ASSERT_LE(r.vertices.size(), omega) << name << " seed " << seed;
      ASSERT_GE(r.upper_bound, omega) << name << " seed " << seed;
      if (name.starts_with("exact") || name == "bron-kerbosch") {
        ASSERT_EQ(r.vertices.size(), omega) << name << " seed " << seed << " n " << n;
        ASSERT_TRUE(r.proven_optimal);
      }
      if (r.proven_optimal) {
        ASSERT_EQ(r.vertices.size(), omega) << name;
      }
    }
    ++graphs;
  }
  EXPECT_EQ(graphs, 3000);
}

// Second oracle for near-complete graphs (too many cliques to enumerate): omega(G) is the
// independence number of the complement H, found by include/exclude branching on the lowest
// candidate (a candidate without a neighbour in H is always included).
std::size_t brute_force_independence(const std::vector<std::uint64_t>& h, std::uint64_t candidates,
                                     std::size_t taken, std::size_t best) {
  if (candidates == 0) return std::max(best, taken);
  if (taken + static_cast<std::size_t>(std::popcount(candidates)) <= best) return best;
  const int v = std::countr_zero(candidates);
  const std::uint64_t bit = std::uint64_t{1} << v;
  const std::uint64_t rest = candidates & ~bit;
  best = brute_force_independence(h, rest & ~h[v], taken + 1, best);
  if ((rest & h[v]) != 0) best = brute_force_independence(h, rest, taken, best);
  return best;
}

// omega(g) for n <= 64: the independence number of its complement.
std::size_t omega_by_complement(const ConsistencyGraph& g) {
  const std::size_t n = g.num_vertices();
  std::vector<std::uint64_t> h(n, 0);
  for (std::size_t u = 0; u < n; ++u) {
    for (std::size_t v = 0; v < n; ++v) {
      if (u != v && !g.has_edge(u, v)) h[u] |= std::uint64_t{1} << v;
    }
  }
  const std::uint64_t all = n == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1;
  return brute_force_independence(h, all, 0, 0);
}

TEST(CliqueSolvers, ExactMatchesIndependenceOracleOnNearCompleteGraphs) {
  int complement_path = 0;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    Rng rng(seed);
    const std::size_t n = 25 + rng.below(40);
    const double density = 0.85 + 0.149 * rng.uniform();
    const ConsistencyGraph g = test::random_graph(n, density, seed + 500000);
    const std::size_t omega = omega_by_complement(g);
    for (const char* name : {"exact", "exact-colour", "exact-mis"}) {
      const CliqueResult r = solve_max_clique(g, name);
      ASSERT_TRUE(r.status.ok());
      ASSERT_TRUE(g.is_clique(r.vertices)) << name << " seed " << seed;
      ASSERT_EQ(r.vertices.size(), omega) << name << " seed " << seed << " n " << n;
      ASSERT_TRUE(r.proven_optimal);
    }
    const std::size_t missing = n * (n - 1) / 2 - g.num_edges();
    complement_path += 2 * missing <= 8 * n;
  }
  EXPECT_GT(complement_path, 200);  // most of these take the complement search
}

// A registration-like graph: a planted clique of `inliers` vertices among outliers that are
// each consistent with a random fraction `outlier_density` of the others.
ConsistencyGraph planted_clique(std::size_t n, std::size_t inliers, double outlier_density,
                                std::uint64_t seed) {
  Rng rng(seed);
  ConsistencyGraph g(n);
  for (std::size_t u = 0; u < n; ++u) {
    for (std::size_t v = u + 1; v < n; ++v) {
      if (v < inliers || rng.uniform() < outlier_density) g.add_edge(u, v);
    }
  }
  return g;
}

// Complement average degree between 8 and 32: `exact` first probes the complement search with a
// node budget and hands over to colouring when the probe does not settle the graph. Both
// outcomes against the independence oracle, on planted and on random graphs.
TEST(CliqueSolvers, ExactWithAComplementProbeMatchesIndependenceOracle) {
  int probed = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    Rng rng(seed + 31000);
    const std::size_t n = 40 + rng.below(25);
    const bool planted = seed % 2 == 0;
    const ConsistencyGraph g =
        planted ? planted_clique(n, n / 2 + rng.below(n / 4), 0.55 + 0.3 * rng.uniform(), seed)
                : test::random_graph(n, 0.5 + 0.35 * rng.uniform(), seed + 800000);
    probed += plan_complement_search(g) == ComplementPlan::kProbe;
    const CliqueResult r = solve_max_clique(g, "exact");
    ASSERT_TRUE(r.status.ok());
    ASSERT_TRUE(g.is_clique(r.vertices)) << "seed " << seed;
    ASSERT_EQ(r.vertices.size(), omega_by_complement(g)) << "seed " << seed << " n " << n;
    ASSERT_TRUE(r.proven_optimal);
  }
  EXPECT_GT(probed, 150);  // the band this test is about
}

// The reason for the probe: at PCM-graph sizes the reductions settle a planted clique in the
// probe's budget, where colouring explores hundreds of nodes.
TEST(CliqueSolvers, ComplementProbeSettlesPlantedCliques) {
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const ConsistencyGraph g = planted_clique(220, 140, 0.86, seed);
    ASSERT_EQ(plan_complement_search(g), ComplementPlan::kProbe) << "seed " << seed;
    const CliqueResult r = solve_max_clique(g, "exact");
    const CliqueResult colour = solve_max_clique(g, "exact-colour");
    ASSERT_TRUE(r.proven_optimal && colour.proven_optimal);
    EXPECT_EQ(r.vertices.size(), colour.vertices.size()) << "seed " << seed;
    EXPECT_LE(r.nodes_explored, kComplementProbeNodes) << "seed " << seed;
  }
}

// A registration graph with many outliers is sparse overall, but the vertices that can beat the
// greedy incumbent (core number >= its size) are the inliers' near-clique: `exact` plans the
// complement search for them alone. Planted clique of 300 among 800 vertices (outliers at density
// 0.08, so none is adjacent to hundreds of inliers) with j disjoint groups of five inliers whose
// consistency is a 5-cycle (omega 2, yet 3 colours): omega is 300 - 3j. A colouring bound
// (300 - 2j) proves it only by branching over the groups (tens of thousands of nodes at j = 10),
// and so would a complement search that branched across them (2^j nodes: the LP bound of a 5-cycle
// is 2.5); searched component by component it takes 3 nodes per group.
TEST(CliqueSolvers, ExactSearchesTheHighCoreNearCliqueByComplement) {
  auto remove_edge = [](ConsistencyGraph& g, std::size_t u, std::size_t v) {
    g.mutable_row(u)[v >> 6] &= ~(std::uint64_t{1} << (v & 63));
    g.mutable_row(v)[u >> 6] &= ~(std::uint64_t{1} << (u & 63));
  };
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    const std::size_t groups = 4 + 4 * seed;
    ConsistencyGraph g = planted_clique(800, 300, 0.08, seed + 4200);
    for (std::size_t group = 0; group < groups; ++group) {
      const std::size_t first = 7 * group;  // spread over the clique, not only its front
      for (std::size_t i = 0; i < 5; ++i) remove_edge(g, first + i, first + (i + 2) % 5);
    }
    ASSERT_EQ(plan_complement_search(g), ComplementPlan::kSkip);
    const std::size_t omega = 300 - 3 * groups;
    const CliqueResult r = solve_max_clique(g, "exact");
    ASSERT_TRUE(r.status.ok()) << r.status.message();
    EXPECT_TRUE(r.proven_optimal);
    EXPECT_TRUE(g.is_clique(r.vertices));
    EXPECT_EQ(r.vertices.size(), omega) << "seed " << seed;
    EXPECT_LE(r.nodes_explored, 4 * groups) << "seed " << seed;  // a few nodes per part
    if (groups == 8) {  // the colouring search's node count grows fast with the groups
      const CliqueResult colour = solve_max_clique(g, "exact-colour");
      EXPECT_EQ(colour.vertices.size(), omega) << "seed " << seed;
      EXPECT_GT(colour.nodes_explored, 10 * r.nodes_explored) << "seed " << seed;
    }
  }
}

// Graphs of small colour classes (dense ones, density 0.8-0.95, and planted cliques of a third
// of the vertices at density 0.5-0.75, as PCM's Euclidean graphs of radar matches) are where
// exact-colour prunes branches by MaxSAT reasoning (unit propagation over the colour classes);
// the same independence oracle checks it. A wrong unsatisfiable subset (for example, one not
// consumed, so two pruned vertices share clauses) makes it miss the maximum clique on some of
// these graphs.
TEST(CliqueSolvers, ColouringSearchWithMaxSatPruningMatchesIndependenceOracle) {
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    Rng rng(seed + 9000);
    const std::size_t n = 30 + rng.below(35);
    const ConsistencyGraph g =
        seed % 4 == 3
            ? planted_clique(n, n / 3 + rng.below(n / 6), 0.5 + 0.25 * rng.uniform(), seed)
            : test::random_graph(n, 0.8 + 0.15 * rng.uniform(), seed + 700000);
    const std::size_t omega = omega_by_complement(g);
    const CliqueResult r = solve_max_clique(g, "exact-colour");
    ASSERT_TRUE(r.status.ok());
    ASSERT_TRUE(g.is_clique(r.vertices)) << "seed " << seed;
    ASSERT_EQ(r.vertices.size(), omega) << "seed " << seed << " n " << n;
    ASSERT_TRUE(r.proven_optimal);
  }
}

TEST(CliqueSolvers, ExactIsDeterministic) {
  const ConsistencyGraph g = test::random_graph(120, 0.6, 77);
  const CliqueResult a = solve_max_clique(g, "exact");
  const CliqueResult b = solve_max_clique(g, "exact");
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.nodes_explored, b.nodes_explored);
}

// Anytime behaviour on a graph that takes far longer than the limit.
void expect_time_limit_honoured(const ConsistencyGraph& g) {
  CliqueOptions options;
  options.time_limit_s = 0.3;
  const auto start = std::chrono::steady_clock::now();
  const CliqueResult r = solve_max_clique(g, "exact", options);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.status.code(), StatusCode::kTimeLimit);
  EXPECT_FALSE(r.proven_optimal);
  EXPECT_TRUE(g.is_clique(r.vertices));
  EXPECT_GT(r.upper_bound, r.vertices.size());
  EXPECT_LE(wall, 0.3 * 1.1);
  EXPECT_GE(r.seconds, 0.3 * 0.9);
}

// A random maximal clique: vertices in a random order, each added when adjacent to all so far.
std::vector<std::size_t> random_maximal_clique(const ConsistencyGraph& g, Rng& rng) {
  std::vector<std::size_t> order(g.num_vertices());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
  std::vector<std::size_t> clique;
  for (const std::size_t v : order) {
    bool adjacent = true;
    for (const std::size_t u : clique) adjacent = adjacent && g.has_edge(u, v);
    if (adjacent) clique.push_back(v);
  }
  return clique;  // unsorted on purpose: solvers accept any order
}

// The warm start: exact still finds the maximum from any initial clique; exact and greedy never
// return less than it, and return it unchanged when it is already maximum (on graphs with several
// maximum cliques that is what keeps the choice stable); every solver rejects a non-clique.
TEST(CliqueSolvers, InitialCliqueWarmStart) {
  for (std::uint64_t seed = 0; seed < 600; ++seed) {
    Rng rng(seed + 52000);
    const std::size_t n = 2 + rng.below(23);
    const ConsistencyGraph g = test::random_graph(n, 0.2 + 0.75 * rng.uniform(), seed + 900000);
    const std::size_t omega = brute_force_omega(g);
    CliqueOptions options;
    options.initial_clique = random_maximal_clique(g, rng);
    std::vector<std::size_t> sorted = options.initial_clique;
    std::sort(sorted.begin(), sorted.end());
    for (const std::string& name : clique_solvers().names()) {
      const CliqueResult r = solve_max_clique(g, name, options);
      ASSERT_TRUE(r.status.ok()) << name;
      ASSERT_TRUE(g.is_clique(r.vertices)) << name << " seed " << seed;
      if (name.starts_with("exact")) {
        ASSERT_EQ(r.vertices.size(), omega) << name;
      }
      if (name.starts_with("exact") || name == "greedy") {
        ASSERT_GE(r.vertices.size(), sorted.size()) << name << " seed " << seed;
        if (sorted.size() == omega) {
          ASSERT_EQ(r.vertices, sorted) << name << " seed " << seed;
        }
      }
    }
  }
  // Dense graphs, where exact settles in the complement search or the colouring search: a
  // maximum clique given as the start is returned as it is.
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const ConsistencyGraph g = planted_clique(60, 30, 0.6 + 0.015 * seed, seed);
    Rng rng(seed);
    CliqueOptions options;
    for (int attempt = 0; attempt < 50; ++attempt) {
      options.initial_clique = random_maximal_clique(g, rng);
      std::sort(options.initial_clique.begin(), options.initial_clique.end());
      if (options.initial_clique.size() == omega_by_complement(g)) break;
    }
    for (const char* name : {"exact", "exact-colour", "exact-mis"}) {
      const CliqueResult r = solve_max_clique(g, name, options);
      ASSERT_TRUE(r.proven_optimal) << name;
      ASSERT_EQ(r.vertices.size(), omega_by_complement(g)) << name << " seed " << seed;
      if (options.initial_clique.size() == r.vertices.size()) {
        EXPECT_EQ(r.vertices, options.initial_clique) << name << " seed " << seed;
      }
    }
  }
  ConsistencyGraph path(3);
  path.add_edge(0, 1);
  path.add_edge(1, 2);
  CliqueOptions bad;
  bad.initial_clique = {0, 2};
  for (const std::string& name : clique_solvers().names()) {
    const CliqueResult r = solve_max_clique(path, name, bad);
    EXPECT_EQ(r.status.code(), StatusCode::kInvalidArgument) << name;
    EXPECT_NE(r.status.message().find("not a clique"), std::string::npos) << name;
  }
}

TEST(CliqueSolvers, ExactHonoursTimeLimit) {
  // Dense (the colouring search) and near-complete (the complement search: average complement
  // degree 6, a random sparse independent-set instance).
  expect_time_limit_honoured(test::random_graph(300, 0.9, 5));
  expect_time_limit_honoured(test::random_graph(3000, 0.998, 11));
}

TEST(CliqueSolvers, ExactHonoursNodeLimitDeterministically) {
  // 60000 nodes: long enough for the colouring search's restarts in the other tie order (from
  // its 20000th node), whose nodes count against the same budget.
  for (const auto& [density, limit] :
       std::vector<std::pair<double, std::uint64_t>>{{0.9, 2000}, {0.998, 2000}, {0.9, 60000}}) {
    const ConsistencyGraph g = test::random_graph(density > 0.99 ? 3000 : 300, density, 5);
    CliqueOptions options;
    options.node_limit = limit;
    const CliqueResult a = solve_max_clique(g, "exact", options);
    const CliqueResult b = solve_max_clique(g, "exact", options);
    EXPECT_EQ(a.status.code(), StatusCode::kTimeLimit) << density;
    EXPECT_NE(a.status.message().find("node limit"), std::string::npos) << a.status.message();
    EXPECT_FALSE(a.proven_optimal);
    EXPECT_TRUE(g.is_clique(a.vertices));
    EXPECT_LE(a.nodes_explored, limit + 1);
    EXPECT_EQ(a.vertices, b.vertices);
    EXPECT_EQ(a.nodes_explored, b.nodes_explored);
    EXPECT_EQ(a.upper_bound, b.upper_bound);
  }
}

}  // namespace
}  // namespace concord::solvers
