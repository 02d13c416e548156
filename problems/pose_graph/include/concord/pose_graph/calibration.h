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

#include <Eigen/Core>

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

// Per-block calibration: four factors, one for each of the odometry's and the closures'
// translation and rotation blocks, for files whose stated information is off in its shape too
// (sphere_smallnoise states the identity for every edge; this fit puts its odometry's noise at
// about 0.1 m and 0.025 rad, its closures' several times smaller). A block factor f scales the
// information as D I D with D = sqrt(f) on that block (the cross terms take the geometric mean, so
// correlations stay).
//
// Estimator: maximum likelihood of the factors from the loops whose first-order covariance is
// exact: every closure against the odometry chain (closure_score's loop) and pairs of closures
// whose two chains share no odometry step (LoopClosureInvariant::chains_disjoint; overlapping
// chains are correlated and the pair score ignores that): each closure with its 3 nearest such
// neighbours (short chains: the closures' own noise) and as many pairs again by a deterministic
// stride (long chains: the odometry's), among the closures presumed correct at
// estimate_information_scale's factor. Each loop's covariance is linear in the blocks' variance
// factors v = 1/f (component invariants, each built from one block of every edge's covariance);
// Fisher scoring on log v fits first one factor for all blocks, then the four from it, each kept
// within 100x of that single factor; loops scoring above chi^2_d(0.999) at the current factors
// (wrong closures, pairs holding one) are left out of each iteration.
//
// What it is for: PCM's pair scores and the kernels' residuals in the calibrated shape. The
// factors themselves are only as well determined as the graph lets them be: where closures are
// tested only through long chains, their own noise and the odometry's trade off (measured on
// synthetic graphs of known noise: factors within about 2x of the truth, the loops' scores
// calibrated; see the tests). log_error gives each log factor's standard error.
struct InformationBlocks {
  double odometry_translation = 1.0, odometry_rotation = 1.0;
  double closure_translation = 1.0, closure_rotation = 1.0;
  double single = 1.0;  // the single factor fitted first
  // Standard error of each log factor (same order), from the inverse Fisher information inflated
  // by the loops per closure (loops sharing a closure are dependent).
  Eigen::Vector4d log_error = Eigen::Vector4d::Zero();
  std::size_t closures = 0;  // closure-versus-odometry loops presumed correct at the end
  std::size_t pairs = 0;     // disjoint-chain pairs presumed correct at the end
  int iterations = 0;        // of the four-factor fit
  // false: a fit stopped after 100 iterations, and the factors are estimate_information_scale's
  bool converged = false;
};

// Fails like estimate_information_scale.
Result<InformationBlocks> estimate_information_blocks(const PoseGraph& graph);
// The same from an estimate_information_scale result already at hand for this graph.
Result<InformationBlocks> estimate_information_blocks(const PoseGraph& graph,
                                                      const InformationScale& start);

// Applies the four factors (each > 0) as described above.
void scale_information(PoseGraph& graph, const InformationBlocks& blocks);

}  // namespace concord::pose_graph
