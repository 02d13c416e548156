// Ceres refinement of a similarity (s, R, t) on a set of correspondences, with an optional robust
// kernel, and the covariance of the estimate.
//
// Residual per correspondence: r_i = L_i (q_i - (s R p_i + t)) with L_i^T L_i the inverse of
// Sigma_q + s0^2 R0 Sigma_p R0^T at the starting estimate (the set's covariances) or, for sets
// without covariances, (sigma^2 I)^-1. Parameters: the rotation as an Eigen quaternion on
// ceres::EigenQuaternionManifold, the translation, and log s when the scale is estimated (held
// constant otherwise); automatic differentiation, dense Schur-free QR (7 parameters).
//
// Covariance (ceres::Covariance, DENSE_SVD) in the tangent space, order
// [rotation (3, left perturbation exp(d) R, radians), translation (3), log-scale (1, only with
// scale)]: 6x6 or 7x7. It is as good as the whitening: with isotropic sigma it scales with sigma^2.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "concord/core/correspondence.h"
#include "concord/core/result.h"
#include "concord/core/robust_loss.h"
#include "concord/geometry/umeyama.h"

namespace concord::registration {

struct RefineParams {
  bool estimate_scale = false;
  double isotropic_sigma = 0.01;   // whitening for sets without covariances
  std::optional<RobustLoss> loss;  // none: plain least squares
  int max_iterations = 50;
  bool compute_covariance = true;
  Status validate() const;
};

struct RefineResult {
  geometry::Similarity estimate;
  Eigen::MatrixXd covariance;             // 6x6 or 7x7; empty when not computed or rank deficient
  std::vector<double> residual_norms_sq;  // whitened |r_i|^2 at the solution, per used index
  int iterations = 0;
};

// Refines `initial` on the correspondences at `indices` (all when empty). Fails with
// kTooFewCorrespondences below 3 and kDiverged for a non-finite solution.
Result<RefineResult> refine_similarity(const CorrespondenceSet& set,
                                       const std::vector<std::size_t>& indices,
                                       const geometry::Similarity& initial,
                                       const RefineParams& params);

}  // namespace concord::registration
