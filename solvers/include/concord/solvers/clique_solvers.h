// The built-in max-clique solvers and the process-wide registry that names them.
//
//   exact          bitset branch and bound (MCS/BBMC family): smallest-last initial order,
//                  greedy initial clique, greedy-colouring bound, core-number pruning. Anytime:
//                  under a time limit returns the best clique so far and a valid upper bound.
//   greedy         fast heuristic (PCM/Kimera style): restarts from the highest-core vertices,
//                  each grown by adding the candidate of highest core number.
//   kcore          ROBIN-style: the max k-core (boost::core_numbers) peeled by minimum degree
//                  until it is a clique.
//   bron-kerbosch  boost::bron_kerbosch_all_cliques; enumerates every maximal clique, so it is
//                  exponential: the oracle for tests, not for production.
#pragma once

#include <memory>

#include "concord/core/clique.h"

namespace concord::solvers {

std::unique_ptr<MaxCliqueSolver> make_exact_clique_solver();
std::unique_ptr<MaxCliqueSolver> make_greedy_clique_solver();
std::unique_ptr<MaxCliqueSolver> make_kcore_clique_solver();
std::unique_ptr<MaxCliqueSolver> make_bron_kerbosch_clique_solver();

// The registry with every built-in solver. Users may add their own solvers to it (or build a
// CliqueSolverRegistry of their own). Access is not synchronised: register before solving.
CliqueSolverRegistry& clique_solvers();

// Convenience: registry lookup + solve. Unknown names give a CliqueResult whose status names the
// valid solvers.
CliqueResult solve_max_clique(const ConsistencyGraph& graph, std::string_view solver,
                              const CliqueOptions& options = {});

}  // namespace concord::solvers
