#include "concord/registration/scale_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "concord/core/euclidean_invariant.h"
#include "concord/geometry/umeyama.h"
#include "concord/solvers/clique_solvers.h"

namespace concord::registration {
namespace {

// Ratio quantiles over the pairs whose source distance is at least the median (short pairs give
// wide, uninformative ratios). Deterministic stride sampling keeps this O(min(N^2, 2e5)).
Result<std::pair<double, double>> ratio_range(const CorrespondenceSet& set, double quantile) {
  const std::size_t n = set.size();
  const std::size_t pairs = n * (n - 1) / 2;
  const std::size_t stride = std::max<std::size_t>(1, pairs / 200000);
  std::vector<double> dp, ratio;
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j, ++k) {
      if (k % stride != 0) continue;
      const double d = (set.source[i] - set.source[j]).norm();
      if (!(d > 0.0)) continue;
      dp.push_back(d);
      ratio.push_back((set.target[i] - set.target[j]).norm() / d);
    }
  }
  if (dp.empty())
    return Status(StatusCode::kDegenerate, "scale search: all source points coincide");
  std::vector<double> sorted_dp = dp;
  std::nth_element(sorted_dp.begin(), sorted_dp.begin() + sorted_dp.size() / 2, sorted_dp.end());
  const double median_dp = sorted_dp[sorted_dp.size() / 2];
  std::vector<double> long_ratios;
  for (std::size_t m = 0; m < dp.size(); ++m) {
    if (dp[m] >= median_dp && ratio[m] > 0.0) long_ratios.push_back(ratio[m]);
  }
  if (long_ratios.empty()) {
    return Status(StatusCode::kDegenerate, "scale search: every target distance is zero");
  }
  std::sort(long_ratios.begin(), long_ratios.end());
  auto at = [&](double q) {
    const auto idx = static_cast<std::size_t>(q * static_cast<double>(long_ratios.size() - 1));
    return long_ratios[idx];
  };
  return std::make_pair(at(quantile), at(1.0 - quantile));
}

struct Hypothesis {
  double scale = 1.0;
  std::size_t greedy_size = 0, bound = 0;
  std::vector<std::size_t> greedy_clique;
};

}  // namespace

Status ScaleSearchParams::validate() const {
  if (!(std::isfinite(noise_bound) && noise_bound > 0.0)) {
    return invalid_argument("scale search noise_bound must be > 0");
  }
  if (!(log_step > 0.0 && log_step <= 0.5))
    return invalid_argument("scale search log_step must be in (0, 0.5]");
  if (!(range_quantile >= 0.0 && range_quantile < 0.5)) {
    return invalid_argument("scale search range_quantile must be in [0, 0.5)");
  }
  if (max_exact < 1) return invalid_argument("scale search max_exact must be >= 1");
  if (!solvers::clique_solvers().contains(solver))
    return solvers::clique_solvers().create(solver).status();
  return ok_status();
}

Result<ScaleSearchResult> search_scale(const CorrespondenceSet& set,
                                       const ScaleSearchParams& params) {
  const auto start = std::chrono::steady_clock::now();
  if (Status s = params.validate(); !s.ok()) return s;
  if (set.size() < 3) {
    return Status(StatusCode::kTooFewCorrespondences,
                  "scale search needs >= 3 correspondences, got " + std::to_string(set.size()));
  }
  Result<std::pair<double, double>> range = ratio_range(set, params.range_quantile);
  if (!range.ok()) return range.status();
  std::vector<double> scales;
  const double lo = std::log(range->first), hi = std::log(range->second);
  for (double l = lo; l <= hi + 1e-12; l += params.log_step) scales.push_back(std::exp(l));

  const double half = std::exp(0.5 * params.log_step);
  EuclideanInvariantParams inv_params{2.0 * params.noise_bound, (half - 1.0) * half};
  auto graph_at = [&](double s) -> Result<ConsistencyGraph> {
    CorrespondenceSet scaled = set;
    for (Eigen::Vector3d& p : scaled.source) p *= s;
    Result<EuclideanInvariant> inv = EuclideanInvariant::create(scaled, inv_params);
    if (!inv.ok()) return inv.status();
    return build_consistency_graph(*inv, {params.threads});
  };

  std::vector<Hypothesis> hypotheses;
  for (const double s : scales) {
    Result<ConsistencyGraph> graph = graph_at(s);
    if (!graph.ok()) return graph.status();
    const CliqueResult greedy = solvers::solve_max_clique(*graph, "greedy");
    Hypothesis h;
    h.scale = s;
    h.greedy_size = greedy.vertices.size();
    h.bound = greedy.upper_bound;
    h.greedy_clique = greedy.vertices;
    hypotheses.push_back(std::move(h));
  }
  // Best greedy first (ties: the smaller bound, then the grid order).
  std::vector<std::size_t> order(hypotheses.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (hypotheses[a].greedy_size != hypotheses[b].greedy_size) {
      return hypotheses[a].greedy_size > hypotheses[b].greedy_size;
    }
    return hypotheses[a].bound < hypotheses[b].bound;
  });

  ScaleSearchResult out;
  out.hypotheses = hypotheses.size();
  std::vector<std::size_t> best_clique;
  double best_scale = 1.0;
  std::size_t next = 0;
  CliqueOptions options;
  options.time_limit_s = params.clique_time_limit_s;
  options.threads = params.threads;
  for (; next < order.size() && out.exact_runs < params.max_exact; ++next) {
    const Hypothesis& h = hypotheses[order[next]];
    if (h.bound <= best_clique.size()) continue;
    Result<ConsistencyGraph> graph = graph_at(h.scale);
    if (!graph.ok()) return graph.status();
    const CliqueResult clique = solvers::solve_max_clique(*graph, params.solver, options);
    ++out.exact_runs;
    if (!clique.status.ok() && clique.status.code() != StatusCode::kTimeLimit) return clique.status;
    if (clique.vertices.size() > best_clique.size()) {
      best_clique = clique.vertices;
      best_scale = h.scale;
    }
  }
  // Proven over the grid when every remaining hypothesis' bound is at most the best clique.
  out.proven_over_grid = true;
  for (; next < order.size(); ++next) {
    out.proven_over_grid &= hypotheses[order[next]].bound <= best_clique.size();
  }
  if (best_clique.size() < 3) {
    return Status(StatusCode::kTooFewCorrespondences,
                  "scale search: no scale hypothesis has 3 mutually consistent correspondences");
  }
  std::vector<Eigen::Vector3d> src, dst;
  for (const std::size_t i : best_clique) {
    src.push_back(set.source[i]);
    dst.push_back(set.target[i]);
  }
  Result<geometry::Similarity> fit = geometry::umeyama(src, dst, true);
  if (!fit.ok()) return fit.status();
  out.scale = fit->scale;
  out.hypothesis = best_scale;
  out.clique = std::move(best_clique);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace concord::registration
