// MaxCliqueSolver: the interface every clique solver implements, and the registry that lets
// users swap solvers by name (in Params, in strategy strings and on the command line).
//
// A solver returns a CliqueResult: the clique found, whether it is proven maximum, the best
// upper bound on the clique number it knows, counters and a status (kTimeLimit when the time
// limit stopped it; the clique is then the best found so far and still a valid clique).
// Built-in solvers (exact, greedy, kcore, bron-kerbosch) live in solvers/ and are registered in
// concord::solvers::clique_solvers().
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "concord/core/consistency_graph.h"
#include "concord/core/result.h"

namespace concord {

struct CliqueOptions {
  double time_limit_s = 0.0;  // wall-clock limit; 0 = none (exact solvers then prove optimality)
  // Search-node budget of `exact`; 0 = none. Unlike the clock, it stops at the same node on any
  // machine, so a budget-limited result is still deterministic. Hitting it reports kTimeLimit.
  std::uint64_t node_limit = 0;
  int threads = 1;  // solvers that parallelise give the same clique for any count
  // A clique known beforehand, e.g. the previous ICP iteration's mapped into this graph: `exact`
  // and `greedy` start from it and return it unless they find a larger one (a warm start that
  // also keeps the choice among equally large cliques stable from one call to the next). Other
  // solvers may ignore it. It must be a clique of the graph (kInvalidArgument otherwise).
  std::vector<std::size_t> initial_clique;
  Status validate() const;
  // validate() plus the initial clique checked against `graph`.
  Status validate(const ConsistencyGraph& graph) const;
};

struct CliqueResult {
  std::vector<std::size_t> vertices;  // sorted ascending
  bool proven_optimal = false;        // vertices.size() is the clique number
  std::size_t upper_bound = 0;        // clique number <= upper_bound
  std::uint64_t nodes_explored = 0;   // search nodes (solver-specific unit)
  double seconds = 0.0;
  Status status;  // ok, kTimeLimit (best so far), or kInvalidArgument for bad options
};

class MaxCliqueSolver {
 public:
  virtual ~MaxCliqueSolver() = default;
  virtual std::string name() const = 0;
  // True when, without a time limit, the result is proven maximum.
  virtual bool is_exact() const = 0;
  virtual CliqueResult solve(const ConsistencyGraph& graph, const CliqueOptions& options) const = 0;
};

// Solvers by name. Factories make a fresh solver per call so solvers may keep scratch state.
class CliqueSolverRegistry {
 public:
  using Factory = std::function<std::unique_ptr<MaxCliqueSolver>()>;

  // Adds or replaces a solver under `name`.
  void add(const std::string& name, const std::string& description, Factory factory);
  bool contains(std::string_view name) const;
  // Fails with kInvalidArgument listing the valid names when `name` is unknown.
  Result<std::unique_ptr<MaxCliqueSolver>> create(std::string_view name) const;
  std::vector<std::string> names() const;  // sorted
  std::string description(std::string_view name) const;

 private:
  struct Entry {
    std::string description;
    Factory factory;
  };
  std::map<std::string, Entry, std::less<>> entries_;
};

}  // namespace concord
