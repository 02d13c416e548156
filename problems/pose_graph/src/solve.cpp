#include "concord/pose_graph/solve.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "concord/pose_graph/loop_invariant.h"
#include "concord/solvers/clique_solvers.h"
#include "concord/solvers/gnc.h"

namespace concord::pose_graph {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

}  // namespace

Status SolveParams::validate() const {
  if (strategy.ransac) {
    return invalid_argument("strategy '" + strategy.to_string() +
                            "': RANSAC is not offered for pose graphs (use pcm:loop:<solver>)");
  }
  if (strategy.pcm) {
    if (strategy.pcm->invariant != "loop") {
      return invalid_argument("unknown invariant '" + strategy.pcm->invariant +
                              "' for pose graphs (valid: loop)");
    }
    if (!solvers::clique_solvers().contains(strategy.pcm->solver)) {
      return solvers::clique_solvers().create(strategy.pcm->solver).status();
    }
  }
  if (!(clique_time_limit_s >= 0.0)) return invalid_argument("clique_time_limit_s must be >= 0");
  if (audit) {
    if (Status s = audit->validate(); !s.ok()) return s;
  }
  return optimize.validate();
}

double loop_closure_loss_scale(const LossStage& loss, const PoseGraph& graph) {
  return loss.scale.value_or(std::sqrt(chi2_999(graph.residual_dof())));
}

std::optional<RobustLoss> loop_closure_loss(const RejectionStrategy& strategy,
                                            const PoseGraph& graph) {
  if (!strategy.loss || strategy.loss->kind != LossStageKind::kMEstimator) return std::nullopt;
  return RobustLoss{strategy.loss->kernel, loop_closure_loss_scale(*strategy.loss, graph)};
}

Result<Solution> solve_pose_graph(const PoseGraph& graph, const SolveParams& params) {
  const auto start = Clock::now();
  if (Status s = params.validate(); !s.ok()) return s;
  const RejectionStrategy& strategy = params.strategy;
  const int dof = graph.residual_dof();
  Solution out;
  std::vector<double> weights(graph.edges.size(), 1.0);
  std::vector<std::size_t> candidates = graph.loop_closures;

  if (strategy.pcm) {
    const auto pcm_start = Clock::now();
    Result<LoopClosureInvariant> invariant =
        LoopClosureInvariant::create(graph, strategy.pcm->threshold.value_or(chi2_999(dof)));
    if (!invariant.ok()) return invariant.status();
    Result<ConsistencyGraph> cg = build_consistency_graph(*invariant, {params.threads});
    if (!cg.ok()) return cg.status();
    out.graph_edges = cg->num_edges();
    CliqueOptions options;
    options.time_limit_s = params.clique_time_limit_s;
    options.node_limit = params.clique_node_limit;
    options.threads = params.threads;
    const CliqueResult clique = solvers::solve_max_clique(*cg, strategy.pcm->solver, options);
    if (!clique.status.ok() && clique.status.code() != StatusCode::kTimeLimit) return clique.status;
    out.clique_proven_optimal = clique.proven_optimal;
    out.clique_stopped = clique.status.code() == StatusCode::kTimeLimit;
    out.clique_upper_bound = clique.upper_bound;
    out.clique_nodes = clique.nodes_explored;
    std::vector<bool> in_clique(graph.edges.size(), false);
    candidates.clear();
    for (const std::size_t v : clique.vertices) {
      candidates.push_back(graph.loop_closures[v]);
      in_clique[graph.loop_closures[v]] = true;
    }
    for (const std::size_t c : graph.loop_closures) weights[c] = in_clique[c] ? 1.0 : 0.0;
    out.rejection_seconds = since(pcm_start);
  }

  OptimizeParams optimize = params.optimize;
  if (params.progress && !optimize.on_iteration) {
    optimize.on_iteration = [&params, &optimize](int iteration) {
      params.progress("least squares (iterations)", static_cast<std::size_t>(iteration),
                      static_cast<std::size_t>(optimize.max_iterations));
    };
  }
  std::vector<Eigen::Isometry3d> poses = graph.initial;
  optimize.loop_closure_loss = loop_closure_loss(strategy, graph);
  if (strategy.loss && strategy.loss->kind == LossStageKind::kGnc && !candidates.empty()) {
    const auto gnc_start = Clock::now();
    auto solve = [&](const std::vector<double>& w) -> Result<std::vector<double>> {
      for (std::size_t k = 0; k < candidates.size(); ++k) weights[candidates[k]] = w[k];
      Result<OptimizeResult> r = pose_graph::optimize(graph, poses, weights, optimize);
      if (!r.ok()) return r.status();
      poses = r->poses;
      const std::vector<double> errors = edge_errors(graph, poses);
      std::vector<double> r2(candidates.size());
      for (std::size_t k = 0; k < candidates.size(); ++k) r2[k] = errors[candidates[k]];
      return r2;
    };
    solvers::GncParams gnc;
    gnc.kernel = strategy.loss->kernel;
    gnc.scale = loop_closure_loss_scale(*strategy.loss, graph);
    const solvers::GncResult result = solvers::run_gnc(candidates.size(), solve, gnc);
    if (!result.status.ok() && result.status.code() != StatusCode::kNotConverged)
      return result.status;
    out.gnc_iterations = result.iterations;
    std::vector<std::size_t> kept;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const bool keep = result.weights[k] > 0.5;
      weights[candidates[k]] = keep ? 1.0 : 0.0;
      if (keep) kept.push_back(candidates[k]);
    }
    candidates = std::move(kept);
    out.rejection_seconds += since(gnc_start);
  }

  // The final optimisation; with an M-estimator, which keeps every closure with some weight,
  // the closures it trusts at least half are the kept ones.
  auto finish = [&]() -> Status {
    Result<OptimizeResult> final_result = pose_graph::optimize(graph, poses, weights, optimize);
    if (!final_result.ok()) return final_result.status();
    out.optimizer = *final_result;
    out.poses = final_result->poses;
    if (!optimize.loop_closure_loss) {
      out.kept = candidates;
      return ok_status();
    }
    out.kept.clear();
    const std::vector<double> errors = edge_errors(graph, out.poses);
    for (const std::size_t c : candidates) {
      if (optimize.loop_closure_loss->weight(errors[c]) >= 0.5) out.kept.push_back(c);
    }
    return ok_status();
  };
  if (Status s = finish(); !s.ok()) return s;
  if (params.audit && !out.kept.empty()) {
    ClosureAuditParams audit = *params.audit;
    audit.loop_closure_loss = optimize.loop_closure_loss;
    audit.threads = params.threads;
    audit.progress = params.progress;
    Result<ClosureAudit> result = audit_closures(graph, out.poses, out.kept, audit);
    if (!result.ok()) return result.status();
    out.audit_candidates = result->candidates.size();
    out.audit_growing = result->growing;
    out.audit_rejected = result->rejected;
    out.audit_skipped = result->skipped;
    out.audit_seconds = result->seconds;
    out.rejection_seconds += result->seconds;
    if (!result->rejected.empty()) {
      // The final optimisation again, from the initial guess as the strategy's own, on the
      // closures kept minus the rejected ones. Not from the audited solution: the removed
      // closures had bent stretches of it that the optimiser does not unbend from there (w20000
      // at 10%: converged 109 m from the outlier-free optimum); and not with the closures the
      // kernel distrusted put back (from there it let 16 wrong ones in again).
      std::vector<std::size_t> left;
      for (const std::size_t c : out.kept) {
        if (!std::binary_search(result->rejected.begin(), result->rejected.end(), c)) {
          left.push_back(c);
        }
      }
      for (const std::size_t c : graph.loop_closures) weights[c] = 0.0;
      for (const std::size_t c : left) weights[c] = 1.0;
      candidates = std::move(left);
      poses = graph.initial;
      if (Status s = finish(); !s.ok()) return s;
    }
  }
  out.seconds = since(start);
  return out;
}

}  // namespace concord::pose_graph
