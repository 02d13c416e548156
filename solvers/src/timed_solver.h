// TimedCliqueSolver: the part every built-in solver shares (internal header) — validate the
// options, time the run, report the seconds. A solver implements run(); those that warm-start
// take their incumbent from start_clique().
#pragma once

#include <algorithm>
#include <vector>

#include "concord/core/clique.h"
#include "stopwatch.h"

namespace concord::solvers {

class TimedCliqueSolver : public MaxCliqueSolver {
 public:
  CliqueResult solve(const ConsistencyGraph& graph, const CliqueOptions& options) const final {
    const Stopwatch clock;
    CliqueResult result;
    result.status = options.validate(graph);
    if (!result.status.ok()) return result;
    run(graph, options, clock, result);
    result.seconds = clock.seconds();
    return result;
  }

 protected:
  // Fills result (vertices sorted, bounds, counters, status) for valid options; `clock` started
  // when solve() was called (for time limits).
  virtual void run(const ConsistencyGraph& graph, const CliqueOptions& options,
                   const Stopwatch& clock, CliqueResult& result) const = 0;

  // The larger of a solver's own starting clique and the caller's initial clique, the latter on
  // a tie (so a repeated call on a similar graph keeps the previous answer); sorted.
  static std::vector<std::size_t> start_clique(std::vector<std::size_t> own,
                                               const CliqueOptions& options) {
    if (options.initial_clique.size() >= own.size() && !options.initial_clique.empty()) {
      own = options.initial_clique;
      std::sort(own.begin(), own.end());
    }
    return own;
  }
};

}  // namespace concord::solvers
