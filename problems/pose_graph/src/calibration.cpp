#include "concord/pose_graph/calibration.h"

#include <algorithm>
#include <cmath>

#include "concord/pose_graph/loop_invariant.h"

namespace concord::pose_graph {
namespace {

constexpr std::size_t kMinClosures = 8;
constexpr int kMaxIterations = 50;
// Pair scores sampled (deterministic stride) for the final factor.
constexpr std::size_t kMaxPairs = 20000;

}  // namespace

Result<InformationScale> estimate_information_scale(const PoseGraph& graph) {
  const int dof = graph.residual_dof();
  Result<LoopClosureInvariant> invariant = LoopClosureInvariant::create(graph, chi2_999(dof));
  if (!invariant.ok()) return invariant.status();
  std::vector<double> by_closure(invariant->size());  // infinite: not scorable
  std::vector<double> scores;                         // the finite ones, sorted below
  for (std::size_t c = 0; c < invariant->size(); ++c) {
    by_closure[c] = std::max(invariant->closure_score(c), 1e-300);
    if (std::isfinite(by_closure[c])) scores.push_back(by_closure[c]);
  }
  if (scores.size() < kMinClosures) {
    return Status(StatusCode::kTooFewCorrespondences,
                  "information calibration needs at least " + std::to_string(kMinClosures) +
                      " loop closures with a finite score, the graph has " +
                      std::to_string(scores.size()));
  }
  std::sort(scores.begin(), scores.end());
  auto quantile = [&](double q) {
    const double position = std::clamp(q, 0.0, 1.0) * static_cast<double>(scores.size() - 1);
    return scores[static_cast<std::size_t>(std::floor(position))];
  };
  InformationScale out;
  out.closures = scores.size();
  double share = 1.0;
  for (int it = 0; it < kMaxIterations; ++it) {
    const double scale = chi2_median(dof) / quantile(share / 2.0);
    const double threshold = chi2_999(dof) / scale;
    share = static_cast<double>(std::upper_bound(scores.begin(), scores.end(), threshold) -
                                scores.begin()) /
            static_cast<double>(scores.size());
    share = std::max(share, 1.0 / static_cast<double>(scores.size()));
    const bool settled = std::abs(scale - out.scale) <= 0.01 * out.scale;
    out.scale = scale;
    out.inlier_share = share;
    out.iterations = it + 1;
    if (settled && it > 0) break;
  }
  // The final factor comes from the pair scores PCM thresholds, among the closures presumed
  // correct: their 0.999 quantile is matched to chi^2_d(0.999), PCM's test, so that about 0.1% of
  // the correct pairs fail it whatever the score distribution's shape. Reason, measured: on w100
  // a closure's score against the long odometry chain reflects mostly the odometry noise, a pair
  // of nearby closures mostly the closures' own, and the file's information is wrong in that
  // ratio too; the unary estimate (about 1400) cuts 14% of the correct closures there. Pair
  // scores are not chi^2 either (overlapping chains' correlation is ignored: on sphere2500 their
  // median is 13x below chi^2(6)'s) but their tail is close: this estimate gives 1.5 on
  // sphere2500, whose information is right. Wrong closures that slipped into the presumed set
  // only raise the quantile, i.e. loosen the test.
  std::vector<std::size_t> presumed;  // ascending closure index
  const double threshold = chi2_999(dof) / out.scale;
  for (std::size_t c = 0; c < by_closure.size(); ++c) {
    if (by_closure[c] <= threshold) presumed.push_back(c);
  }
  const std::size_t pairs = presumed.size() * (presumed.size() - 1) / 2;
  const std::size_t stride = std::max<std::size_t>(1, pairs / kMaxPairs);
  std::vector<double> pair_scores;
  std::size_t index = 0;
  for (std::size_t a = 0; a < presumed.size(); ++a) {
    for (std::size_t b = a + 1; b < presumed.size(); ++b, ++index) {
      if (index % stride != 0) continue;
      const double s = invariant->score(presumed[a], presumed[b]);
      if (std::isfinite(s)) pair_scores.push_back(std::max(s, 1e-300));
    }
  }
  if (pair_scores.size() >= kMinClosures) {
    std::sort(pair_scores.begin(), pair_scores.end());
    const std::size_t at =
        static_cast<std::size_t>(0.999 * static_cast<double>(pair_scores.size() - 1));
    out.scale = chi2_999(dof) / pair_scores[at];
  }
  return out;
}

void scale_information(PoseGraph& graph, double scale) {
  for (PoseGraph::Edge& e : graph.edges) e.information *= scale;
}

}  // namespace concord::pose_graph
