// Pairwise consistency maximisation over a CorrespondenceSet: the PCM stage every point-based
// problem shares (radar GICP inside its ICP loop, correspondence registration once).
//
//   invariant by name -> consistency graph -> max clique (solver by name) -> kept indices
//
// Invariants by name: "euclidean" (threshold = epsilon in metres, |d_p - d_q| <= epsilon) and
// "mahalanobis" (threshold = tau on z^2, needs covariances in the set). The stage's threshold
// overrides the problem's default for that invariant.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "concord/core/clique.h"
#include "concord/core/correspondence.h"
#include "concord/core/invariant.h"
#include "concord/core/rejection.h"
#include "concord/core/result.h"

namespace concord::solvers {

struct PcmOptions {
  double euclidean_epsilon_m = 0.1;  // default epsilon when the stage gives no threshold
  double mahalanobis_tau = 6.63;     // default tau (chi^2(1) 0.99 quantile)
  double clique_time_limit_s = 0.0;  // 0 = none: exact solvers prove optimality
  int threads = 1;                   // graph build and clique threads (results never depend on it)
  // Indices into the set known to be mutually consistent (e.g. the previous ICP iteration's
  // clique among the matches that persist): the clique solver's warm start (CliqueOptions).
  std::vector<std::size_t> initial_clique;
  // The graph of an earlier call on an overlapping set with the same stage (the previous ICP
  // iteration's, PcmSelection::graph) and each correspondence's index in it (kNewVertex when
  // new): the pairs of persisting correspondences copy its edges (update_consistency_graph).
  const ConsistencyGraph* previous_graph = nullptr;
  std::vector<std::size_t> previous_vertex;
};

struct PcmSelection {
  std::vector<std::size_t> kept;  // indices into the set, ascending: the clique found
  std::size_t graph_edges = 0;
  double graph_density = 0.0;
  bool proven_optimal = false;  // the clique is maximum
  bool time_limit_hit = false;  // the clique solver stopped at its time limit (best so far)
  double graph_seconds = 0.0, clique_seconds = 0.0;
  ConsistencyGraph graph;  // the consistency graph itself, for PcmOptions::previous_graph
};

// The invariant names known to make_invariant(), sorted.
std::vector<std::string> invariant_names();

// The stage names a known invariant and a registered clique solver; kInvalidArgument naming the
// valid ones otherwise. Problems call it from their params' validate() to fail before any work.
Status validate_pcm_stage(const PcmStage& stage);

// Fails with kInvalidArgument naming the valid invariants, or with the invariant's own error
// (e.g. no covariances for mahalanobis).
Result<std::unique_ptr<PairwiseInvariant>> make_invariant(const CorrespondenceSet& set,
                                                          const std::string& name,
                                                          double threshold);

// The PCM stage on a set. Unknown invariant or solver names fail before any work.
Result<PcmSelection> pcm_select(const CorrespondenceSet& set, const PcmStage& stage,
                                const PcmOptions& options);

}  // namespace concord::solvers
