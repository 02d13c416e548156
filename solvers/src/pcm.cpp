#include "concord/solvers/pcm.h"

#include <algorithm>
#include <chrono>

#include "concord/core/euclidean_invariant.h"
#include "concord/core/mahalanobis_invariant.h"
#include "concord/solvers/clique_solvers.h"

namespace concord::solvers {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

template <class Invariant>
Result<std::unique_ptr<PairwiseInvariant>> wrap(Result<Invariant> made) {
  if (!made.ok()) return made.status();
  return std::unique_ptr<PairwiseInvariant>(new Invariant(std::move(*made)));
}

}  // namespace

std::vector<std::string> invariant_names() { return {"euclidean", "mahalanobis"}; }

Result<std::unique_ptr<PairwiseInvariant>> make_invariant(const CorrespondenceSet& set,
                                                          const std::string& name,
                                                          double threshold) {
  if (name == "euclidean") {
    return wrap<EuclideanInvariant>(EuclideanInvariant::create(set, {threshold}));
  }
  if (name == "mahalanobis") {
    return wrap<MahalanobisInvariant>(MahalanobisInvariant::create(set, {threshold}));
  }
  return invalid_argument("unknown invariant '" + name + "' (valid: euclidean, mahalanobis)");
}

Status validate_pcm_stage(const PcmStage& stage) {
  const std::vector<std::string> names = invariant_names();
  if (std::find(names.begin(), names.end(), stage.invariant) == names.end()) {
    return invalid_argument("unknown invariant '" + stage.invariant +
                            "' (valid: euclidean, mahalanobis)");
  }
  if (!clique_solvers().contains(stage.solver))
    return clique_solvers().create(stage.solver).status();
  return ok_status();
}

Result<PcmSelection> pcm_select(const CorrespondenceSet& set, const PcmStage& stage,
                                const PcmOptions& options) {
  if (Status s = validate_pcm_stage(stage); !s.ok()) return s;
  const double default_threshold =
      stage.invariant == "mahalanobis" ? options.mahalanobis_tau : options.euclidean_epsilon_m;
  Result<std::unique_ptr<PairwiseInvariant>> invariant =
      make_invariant(set, stage.invariant, stage.threshold.value_or(default_threshold));
  if (!invariant.ok()) return invariant.status();

  PcmSelection out;
  const auto graph_start = std::chrono::steady_clock::now();
  Result<ConsistencyGraph> graph =
      options.previous_graph != nullptr
          ? update_consistency_graph(**invariant, *options.previous_graph, options.previous_vertex,
                                     {options.threads})
          : build_consistency_graph(**invariant, {options.threads});
  if (!graph.ok()) return graph.status();
  out.graph_seconds = seconds_since(graph_start);
  out.graph_edges = graph->num_edges();
  out.graph_density = graph->density();

  const auto clique_start = std::chrono::steady_clock::now();
  CliqueOptions clique_options;
  clique_options.time_limit_s = options.clique_time_limit_s;
  clique_options.threads = options.threads;
  clique_options.initial_clique = options.initial_clique;
  const CliqueResult clique = solve_max_clique(*graph, stage.solver, clique_options);
  out.clique_seconds = seconds_since(clique_start);
  if (!clique.status.ok() && clique.status.code() != StatusCode::kTimeLimit) return clique.status;
  out.time_limit_hit = clique.status.code() == StatusCode::kTimeLimit;
  out.proven_optimal = clique.proven_optimal;
  out.kept = clique.vertices;
  out.graph = std::move(*graph);
  return out;
}

}  // namespace concord::solvers
