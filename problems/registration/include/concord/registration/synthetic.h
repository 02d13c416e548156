// Seeded synthetic correspondence sets with known ground truth: the generator behind the
// registration tests, the clique benchmarks and the demo.
//
// Source points are uniform in a cube of side cloud_extent_m centred at the origin; a random
// rigid motion (uniform rotation, translation up to max_translation_m per axis), after scaling by
// `scale` (1 = rigid), maps them to the target, plus isotropic Gaussian noise of sigma
// noise_sigma_m per axis on the target. A fraction outlier_ratio of the correspondences (chosen at
// random positions) instead get a target uniform in the target cloud's bounding cube. Same params
// => identical output.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "concord/core/correspondence.h"
#include "concord/core/result.h"

namespace concord::registration {

struct SyntheticCorrespondenceParams {
  std::size_t num_correspondences = 1000;
  double outlier_ratio = 0.9;      // in [0, 1)
  double noise_sigma_m = 0.01;     // per-axis Gaussian noise on inlier targets
  double cloud_extent_m = 1.0;     // side of the source cube
  double max_translation_m = 1.0;  // |t_k| <= this for each axis
  double scale = 1.0;              // q = scale R p + t for inliers
  bool attach_covariances = true;  // sigma^2 I on targets, tiny isotropic on sources
  std::uint64_t seed = 0;
  Status validate() const;
};

struct SyntheticCorrespondences {
  CorrespondenceSet set;
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();  // R and t
  double scale = 1.0;
  std::vector<bool> is_inlier;  // per correspondence
  std::size_t num_inliers() const;
};

Result<SyntheticCorrespondences> make_synthetic_correspondences(
    const SyntheticCorrespondenceParams& params);

}  // namespace concord::registration
