// Robust scale from pairwise distance ratios (TEASER++'s decoupling, Yang et al. T-RO 2021):
// for a similarity q = s R p + t with every inlier target within the noise bound b of its
// prediction, two inlier correspondences i, j satisfy |d_q - s d_p| <= 2b with d_p = |p_i - p_j|
// and d_q = |q_i - q_j|, so s lies in [(d_q - 2b) / d_p, (d_q + 2b) / d_p]. The estimate is the
// point covered by the most such intervals (maximum consensus, "adaptive voting"), taken in the
// middle of the deepest stretch.
//
// With many outliers and few inliers, outlier pairs can outvote the inlier pairs at a wrong
// scale (TEASER++'s benchmark_6: 141 pairs at s = 4.4 against the 45 inlier pairs at 2.49), so
// the search returns the deepest points of several separate regions as hypotheses; the
// registration keeps the one whose consistency graph has the largest clique (registration.h).
//
// The search never stores the O(N^2) intervals: a first pass counts interval coverage in 4096
// log-spaced bins (an upper bound on the depth of any point in a bin), then the deepest bins are
// resolved exactly from only the intervals that overlap them, until no unresolved bin can enter
// the top candidates. Memory is O(bins + intervals overlapping the resolved bins).
#pragma once

#include <cstddef>
#include <vector>

#include "concord/core/correspondence.h"
#include "concord/core/result.h"

namespace concord::registration {

struct ScaleEstimate {
  double scale = 1.0;
  std::size_t support = 0;          // pairs whose interval contains the estimate
  std::size_t pairs = 0;            // pairs that voted (d_p > 0)
  double lower = 1.0, upper = 1.0;  // the deepest stretch: every s in it has the same support
};

// noise_bound > 0. Fails with kTooFewCorrespondences below 2 correspondences and kDegenerate
// when every source point coincides.
Result<ScaleEstimate> estimate_scale(const CorrespondenceSet& set, double noise_bound);

// Up to max_candidates deepest points of separate regions (candidates within 5% of a deeper one
// are the same region), deepest first; the first is estimate_scale()'s answer.
Result<std::vector<ScaleEstimate>> scale_candidates(const CorrespondenceSet& set,
                                                    double noise_bound, std::size_t max_candidates);

}  // namespace concord::registration
