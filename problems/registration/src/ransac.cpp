#include "concord/registration/ransac.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "concord/core/random.h"

namespace concord::registration {
namespace {

// The triangle's height over its longest side exceeds min_height (collinear points: ~0).
bool well_spread(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                 double min_height) {
  const double area2 = (b - a).cross(c - a).norm();
  const double longest = std::max({(b - a).norm(), (c - a).norm(), (c - b).norm(), 1e-300});
  return area2 / longest > min_height;
}

std::vector<std::size_t> support_of(const CorrespondenceSet& set, const geometry::Similarity& x,
                                    double noise_bound) {
  std::vector<std::size_t> inliers;
  const double b2 = noise_bound * noise_bound;
  for (std::size_t i = 0; i < set.size(); ++i) {
    if ((set.target[i] - x.apply(set.source[i])).squaredNorm() <= b2) inliers.push_back(i);
  }
  return inliers;
}

}  // namespace

Status RansacParams::validate() const {
  if (!(std::isfinite(noise_bound) && noise_bound > 0.0)) {
    return invalid_argument("ransac noise_bound must be finite and > 0");
  }
  if (max_iterations < 1) return invalid_argument("ransac max_iterations must be >= 1");
  if (!(confidence > 0.0 && confidence < 1.0)) {
    return invalid_argument("ransac confidence must be in (0, 1)");
  }
  return ok_status();
}

Result<RansacResult> ransac_register(const CorrespondenceSet& set, const RansacParams& params) {
  if (Status s = params.validate(); !s.ok()) return s;
  const std::size_t n = set.size();
  if (n < 3) {
    return Status(StatusCode::kTooFewCorrespondences,
                  "ransac needs >= 3 correspondences, got " + std::to_string(n));
  }
  Rng rng(params.seed);
  RansacResult best;
  long long needed = params.max_iterations;
  std::vector<Eigen::Vector3d> src(3), dst(3);
  for (long long k = 0; k < needed; ++k) {
    best.iterations = k + 1;
    std::size_t idx[3];
    idx[0] = rng.below(n);
    do idx[1] = rng.below(n);
    while (idx[1] == idx[0]);
    do idx[2] = rng.below(n);
    while (idx[2] == idx[0] || idx[2] == idx[1]);
    for (int m = 0; m < 3; ++m) {
      src[m] = set.source[idx[m]];
      dst[m] = set.target[idx[m]];
    }
    // Degenerate (collinear) samples fix no rotation; rigid samples whose distances disagree
    // cannot all be inliers.
    if (!well_spread(src[0], src[1], src[2], params.noise_bound) ||
        !well_spread(dst[0], dst[1], dst[2], params.noise_bound)) {
      continue;
    }
    if (!params.estimate_scale) {
      bool consistent = true;
      for (int a = 0; a < 3 && consistent; ++a) {
        const int b = (a + 1) % 3;
        consistent = std::abs((src[a] - src[b]).norm() - (dst[a] - dst[b]).norm()) <=
                     2.0 * params.noise_bound;
      }
      if (!consistent) continue;
    }
    Result<geometry::Similarity> fit = geometry::umeyama(src, dst, params.estimate_scale);
    if (!fit.ok() || !(fit->scale > 0.0)) continue;
    std::vector<std::size_t> inliers = support_of(set, *fit, params.noise_bound);
    if (inliers.size() <= best.inliers.size()) continue;
    best.estimate = *fit;
    best.inliers = std::move(inliers);
    const double w = static_cast<double>(best.inliers.size()) / static_cast<double>(n);
    const double miss = 1.0 - w * w * w;
    if (miss <= 0.0) {
      needed = k + 1;
    } else {
      const double k_needed = std::log(1.0 - params.confidence) / std::log(miss);
      if (k_needed < static_cast<double>(params.max_iterations)) {
        needed = std::max(k + 1, static_cast<long long>(std::ceil(k_needed)));
      }
    }
  }
  if (best.inliers.size() < 3) {
    return Status(StatusCode::kTooFewCorrespondences,
                  "ransac: no hypothesis in " + std::to_string(best.iterations) +
                      " iterations has 3 supporting correspondences");
  }
  best.hit_iteration_limit = needed == params.max_iterations;
  // Local optimisation: refit on the support, keep it if the support does not shrink.
  std::vector<Eigen::Vector3d> in_src, in_dst;
  for (const std::size_t i : best.inliers) {
    in_src.push_back(set.source[i]);
    in_dst.push_back(set.target[i]);
  }
  Result<geometry::Similarity> refit = geometry::umeyama(in_src, in_dst, params.estimate_scale);
  if (refit.ok()) {
    std::vector<std::size_t> inliers = support_of(set, *refit, params.noise_bound);
    if (inliers.size() >= best.inliers.size()) {
      best.estimate = *refit;
      best.inliers = std::move(inliers);
    }
  }
  return best;
}

}  // namespace concord::registration
