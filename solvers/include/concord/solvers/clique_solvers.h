// The built-in max-clique solvers and the process-wide registry that names them.
//
//   exact          proven maximum; runs exact-mis on near-complete graphs (complement average
//                  degree <= 8), exact-colour otherwise.
//   exact-colour   bitset branch and bound (MCS/BBMC family): smallest-last initial order,
//                  greedy initial clique, greedy-colouring bound, core-number pruning.
//   exact-mis      maximum independent set of the sparse complement by branch and reduce
//                  (domination and LP/Nemhauser-Trotter reductions, LP bound).
//                  All three are anytime: under a time limit or node budget they return the
//                  best clique so far and a valid upper bound.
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

// The exact solver's two searches: bitset branch and bound with a colouring bound, and the
// independent-set branch and reduce on the complement for near-complete graphs. kAuto
// ("exact") picks by the complement's average degree; the others force one (for comparison).
enum class ExactMethod { kAuto, kColouring, kComplement };
std::unique_ptr<MaxCliqueSolver> make_exact_clique_solver(ExactMethod method = ExactMethod::kAuto);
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
