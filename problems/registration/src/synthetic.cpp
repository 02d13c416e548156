#include "concord/registration/synthetic.h"

#include <algorithm>
#include <cmath>

#include "concord/core/random.h"

namespace concord::registration {

Status SyntheticCorrespondenceParams::validate() const {
  if (num_correspondences == 0) return invalid_argument("num_correspondences must be >= 1");
  if (!(outlier_ratio >= 0.0 && outlier_ratio < 1.0)) {
    return invalid_argument("outlier_ratio must be in [0, 1)");
  }
  if (!(std::isfinite(noise_sigma_m) && noise_sigma_m >= 0.0)) {
    return invalid_argument("noise_sigma_m must be finite and >= 0");
  }
  if (!(std::isfinite(cloud_extent_m) && cloud_extent_m > 0.0)) {
    return invalid_argument("cloud_extent_m must be finite and > 0");
  }
  if (!(std::isfinite(max_translation_m) && max_translation_m >= 0.0)) {
    return invalid_argument("max_translation_m must be finite and >= 0");
  }
  if (!(std::isfinite(scale) && scale > 0.0))
    return invalid_argument("scale must be finite and > 0");
  return ok_status();
}

std::size_t SyntheticCorrespondences::num_inliers() const {
  return static_cast<std::size_t>(std::count(is_inlier.begin(), is_inlier.end(), true));
}

Result<SyntheticCorrespondences> make_synthetic_correspondences(
    const SyntheticCorrespondenceParams& params) {
  if (Status s = params.validate(); !s.ok()) return s;
  Rng rng(params.seed);
  SyntheticCorrespondences out;
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  q.normalize();
  out.T_target_source.linear() = q.toRotationMatrix();
  for (int k = 0; k < 3; ++k) {
    out.T_target_source.translation()[k] =
        rng.uniform(-params.max_translation_m, params.max_translation_m);
  }

  const std::size_t n = params.num_correspondences;
  const auto num_outliers = static_cast<std::size_t>(std::llround(params.outlier_ratio * n));
  out.is_inlier.assign(n, true);
  // Outlier positions: a seeded Fisher-Yates shuffle of the indices, first num_outliers taken.
  std::vector<std::size_t> index(n);
  for (std::size_t i = 0; i < n; ++i) index[i] = i;
  for (std::size_t i = n; i > 1; --i) std::swap(index[i - 1], index[rng.below(i)]);
  for (std::size_t k = 0; k < num_outliers; ++k) out.is_inlier[index[k]] = false;

  const double half = 0.5 * params.cloud_extent_m;
  // The target cloud's bounding cube: the rotated source cube spans at most sqrt(3) * half.
  const double target_half = std::sqrt(3.0) * half * params.scale;
  out.scale = params.scale;
  const Eigen::Matrix3d target_cov =
      Eigen::Matrix3d::Identity() * params.noise_sigma_m * params.noise_sigma_m;
  // A tiny source covariance keeps Mahalanobis variances positive for noise-free sets.
  const Eigen::Matrix3d source_cov = Eigen::Matrix3d::Identity() * 1e-12;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p(rng.uniform(-half, half), rng.uniform(-half, half),
                            rng.uniform(-half, half));
    Eigen::Vector3d t;
    if (out.is_inlier[i]) {
      t = out.T_target_source * Eigen::Vector3d(params.scale * p) +
          params.noise_sigma_m * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    } else {
      t = out.T_target_source.translation() +
          Eigen::Vector3d(rng.uniform(-target_half, target_half),
                          rng.uniform(-target_half, target_half),
                          rng.uniform(-target_half, target_half));
    }
    if (params.attach_covariances) {
      out.set.add(p, t, source_cov, target_cov);
    } else {
      out.set.add(p, t);
    }
  }
  return out;
}

}  // namespace concord::registration
