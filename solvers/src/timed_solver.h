// TimedCliqueSolver: the part every built-in solver shares (internal header) — validate the
// options, time the run, report the seconds. A solver implements run().
#pragma once

#include "concord/core/clique.h"
#include "stopwatch.h"

namespace concord::solvers {

class TimedCliqueSolver : public MaxCliqueSolver {
 public:
  CliqueResult solve(const ConsistencyGraph& graph, const CliqueOptions& options) const final {
    const Stopwatch clock;
    CliqueResult result;
    result.status = options.validate();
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
};

}  // namespace concord::solvers
