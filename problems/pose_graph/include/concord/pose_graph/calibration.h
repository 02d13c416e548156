// Calibrating a graph's information from its own loop closures.
//
// Some benchmark files state covariances far from the noise in their measurements: w100 says
// sigma = 1 m and 1 rad per odometry step, while its poses advance 1 m per step with a few cm of
// scatter. PCM's chi^2 test then admits every closure (measured: precision 0.95 / 0.82 at 10% /
// 30% wrong closures) and a robust kernel's scale means nothing. If the information is off by
// one global factor k, each correct closure's score against the odometry alone
// (LoopClosureInvariant::closure_score) is chi^2(d) / k distributed; wrong closures score far
// higher, so the correct ones are the lower part of the scores.
//
// Estimator, first stage (iterated): p = share of closures with k s <= chi^2_d(0.999) (p = 1 at the
// start), then k = median(chi^2_d) / (p/2-quantile of the scores), i.e. the median of the presumed
// correct closures is matched to chi^2(d)'s median; until k changes by less than 1%. It assumes
// at least half of the closures are correct and the file's information is right up to one factor
// (its shape: the ratio of translation to rotation and between edges, is kept).
#pragma once

#include "concord/core/result.h"
#include "concord/pose_graph/pose_graph.h"

namespace concord::pose_graph {

struct InformationScale {
  double scale = 1.0;         // multiply every information matrix by this
  double inlier_share = 1.0;  // closures consistent with the odometry at that scale
  std::size_t closures = 0;   // closures with a finite score
  int iterations = 0;
};

// Fails with kTooFewCorrespondences for fewer than 8 scorable closures.
Result<InformationScale> estimate_information_scale(const PoseGraph& graph);

// Multiplies the information of every edge by `scale` (> 0).
void scale_information(PoseGraph& graph, double scale);

}  // namespace concord::pose_graph
