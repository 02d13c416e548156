// Scale search for similarity registration: which scale hypothesis has the largest set of
// mutually consistent correspondences.
//
// Pairwise distance-ratio votes alone (scale_estimation.h) lose the true scale once outliers
// are many: at 95% outliers among 1000 correspondences the 1225 inlier pairs vote for it, but
// tens of thousands of outlier pairs vote everywhere. Mutual consistency is far more selective,
// so the search scores hypotheses by cliques:
//   1. Hypotheses: a log-spaced grid with step `log_step` over the distance ratios d_q / d_p of
//      the longer source pairs (d_p at least the median), from quantile `range_quantile` to
//      1 - range_quantile.
//   2. Each hypothesis s: the Euclidean graph on the source scaled by s with epsilon = 2 b and
//      relative tolerance kappa = (e^{step/2} - 1) e^{step/2}, so the true inliers are a clique
//      at the grid point nearest the true scale (|s_grid - s| d_p is covered); greedy clique
//      size and core-number bound (max core + 1).
//   3. The `solver` runs on the hypotheses with the largest greedy cliques, best first, while
//      a hypothesis' bound exceeds the best clique found, at most `max_exact` of them.
// The result's scale is the closed-form (Umeyama) scale of the winning clique.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "concord/core/correspondence.h"
#include "concord/core/result.h"

namespace concord::registration {

struct ScaleSearchParams {
  double noise_bound = 0.01;
  double log_step = 0.02;         // grid step in log-scale (2%)
  double range_quantile = 0.005;  // the grid spans the central 99% of long-pair ratios
  std::string solver = "exact";
  std::size_t max_exact = 4;
  double clique_time_limit_s = 0.0;
  int threads = 1;
  Status validate() const;
};

struct ScaleSearchResult {
  double scale = 1.0;               // Umeyama scale of the winning clique
  double hypothesis = 1.0;          // the grid scale it was found at
  std::vector<std::size_t> clique;  // ascending
  std::size_t hypotheses = 0;       // grid points tried
  std::size_t exact_runs = 0;
  bool proven_over_grid = false;  // no unresolved hypothesis could have a larger clique
  double seconds = 0.0;
};

Result<ScaleSearchResult> search_scale(const CorrespondenceSet& set,
                                       const ScaleSearchParams& params);

}  // namespace concord::registration
