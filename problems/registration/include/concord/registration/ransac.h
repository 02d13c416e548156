// RANSAC for correspondence registration (Fischler & Bolles 1981), the classic baseline PCM and
// GNC are compared against: seeded, so runs repeat exactly.
//
// Each hypothesis is the closed-form (Umeyama) fit to 3 distinct correspondences drawn
// uniformly; samples whose source or target points are nearly collinear, or (rigid mode) whose
// pairwise distances already disagree by more than 2 noise bounds, are rejected before fitting
// (a sample is flat when its triangle's height over the longest side is below the noise bound).
// A correspondence supports a hypothesis when |q - (s R p + t)| <= noise_bound. The iteration
// count adapts to the best support w found so far, k = log(1 - confidence) / log(1 - w^3), capped
// at max_iterations. The best hypothesis is refitted once on its support and re-scored (the
// "local optimisation" step of LO-RANSAC in its simplest form).
#pragma once

#include <cstdint>
#include <vector>

#include "concord/core/correspondence.h"
#include "concord/core/result.h"
#include "concord/geometry/umeyama.h"

namespace concord::registration {

struct RansacParams {
  double noise_bound = 0.01;
  bool estimate_scale = false;
  long long max_iterations = 10000;  // a common default: 99.9% success up to ~80% outliers
  double confidence = 0.999;
  std::uint64_t seed = 0;
  Status validate() const;
};

struct RansacResult {
  geometry::Similarity estimate;
  std::vector<std::size_t> inliers;  // ascending
  long long iterations = 0;          // hypotheses drawn
  bool hit_iteration_limit = false;  // stopped at max_iterations before reaching `confidence`
};

// Fails with kTooFewCorrespondences below 3 correspondences or when no hypothesis has 3
// supporters (nothing better than a guess was found).
Result<RansacResult> ransac_register(const CorrespondenceSet& set, const RansacParams& params);

}  // namespace concord::registration
