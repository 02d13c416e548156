// The exact solver against the known clique numbers of the DIMACS benchmark graphs
// (../shared/data/dimacs/OMEGA.tsv). Correctness only, under a short time limit per instance:
// a clique found is never larger than omega, and a proven optimum equals omega. Speed targets
// are measured by `concord bench-clique` (docs/benchmarks.md), not here.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "concord/io/dimacs.h"
#include "concord/solvers/clique_solvers.h"
#include "support/test_support.h"

namespace concord::solvers {
namespace {

struct Instance {
  std::string name;
  std::size_t vertices = 0, edges = 0, omega = 0;
  bool omega_is_lower_bound = false;
};

std::vector<Instance> read_instances() {
  std::vector<Instance> out;
  std::ifstream file(test::shared_data("dimacs/OMEGA.tsv"));
  std::string line;
  std::getline(file, line);
  while (std::getline(file, line)) {
    std::istringstream fields(line);
    Instance inst;
    std::string omega, tier;
    fields >> inst.name >> inst.vertices >> inst.edges >> omega >> tier;
    inst.omega_is_lower_bound = omega.rfind(">=", 0) == 0;
    inst.omega = std::stoul(inst.omega_is_lower_bound ? omega.substr(2) : omega);
    out.push_back(inst);
  }
  return out;
}

TEST(DimacsInstances, ExactNeverContradictsKnownOmega) {
  const std::vector<Instance> instances = read_instances();
  ASSERT_EQ(instances.size(), 61u) << "OMEGA.tsv not found or changed";
  CliqueOptions options;
  // 0.4 s per instance in an optimised build; sanitizer instrumentation makes the solver ~3-5x
  // slower, so its budget is scaled to keep the "most are proven" check meaningful there too.
#ifdef CONCORD_SANITIZED
  options.time_limit_s = 0.4 * 5.0;
#else
  options.time_limit_s = 0.4;
#endif
  int proven = 0;
  for (const Instance& inst : instances) {
    Result<io::DimacsGraph> g = io::read_dimacs(test::shared_data("dimacs/" + inst.name + ".clq"));
    ASSERT_TRUE(g.ok()) << g.status().message();
    ASSERT_EQ(g->graph.num_vertices(), inst.vertices) << inst.name;
    ASSERT_EQ(g->graph.num_edges(), inst.edges) << inst.name;
    const CliqueResult r = solve_max_clique(g->graph, "exact", options);
    ASSERT_TRUE(g->graph.is_clique(r.vertices)) << inst.name;
    if (!inst.omega_is_lower_bound) {
      EXPECT_LE(r.vertices.size(), inst.omega) << inst.name;
      EXPECT_GE(r.upper_bound, inst.omega) << inst.name;
      if (r.proven_optimal) {
        EXPECT_EQ(r.vertices.size(), inst.omega) << inst.name;
      }
    } else {
      EXPECT_GE(r.upper_bound, inst.omega) << inst.name;
    }
    proven += r.proven_optimal;
  }
  EXPECT_GT(proven, 30);  // most must-tier instances are proven well inside 0.4 s
}

// The colouring search's node count depends on how its degeneracy order breaks ties
// (exact_clique.cpp, kAlternateShare): it runs in the degree queue's order and restarts in the
// complement queue's now and then. Each of these instances is hard in one of the orders:
// gen400_p0.9_75 takes 1.9 million nodes to prove in the degree queue's order (33 thousand in
// the other), so it needs the restarts; san400_0.9_1's maximum clique is not found in 10 million
// nodes in the complement queue's order, and johnson16-2-4 (regular) takes 380 thousand there
// (220 thousand in the degree queue's), so neither may be the main order. Node budgets are
// deterministic, so this does not depend on the machine.
TEST(DimacsInstances, ExactProvesWhatOneTieOrderFindsHard) {
  const std::vector<Instance> instances = read_instances();
  for (const auto& [name, node_budget] : std::vector<std::pair<std::string, std::uint64_t>>{
           {"gen400_p0.9_75", 400000}, {"san400_0.9_1", 200000}, {"johnson16-2-4", 330000}}) {
    const auto inst = std::find_if(instances.begin(), instances.end(),
                                   [&](const Instance& i) { return i.name == name; });
    ASSERT_NE(inst, instances.end()) << name;
    Result<io::DimacsGraph> g = io::read_dimacs(test::shared_data("dimacs/" + name + ".clq"));
    ASSERT_TRUE(g.ok()) << g.status().message();
    CliqueOptions options;
    options.node_limit = node_budget;
    const CliqueResult r = solve_max_clique(g->graph, "exact", options);
    EXPECT_TRUE(r.proven_optimal) << name << ": " << r.status.message();
    EXPECT_EQ(r.vertices.size(), inst->omega) << name;
    EXPECT_TRUE(g->graph.is_clique(r.vertices)) << name;
    EXPECT_LE(r.nodes_explored, node_budget) << name;
  }
}

}  // namespace
}  // namespace concord::solvers
