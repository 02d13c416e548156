// GicpFactor: the GICP residual of one matched pair as a Ceres cost function with analytic
// Jacobians (DESIGN.md §3):
//   r = L (q - (R p + t)),   L^T L = (Sigma_q + R0 Sigma_p R0^T)^{-1}
// with the weighting fixed at the linearisation rotation R0 of the current ICP iteration (as in
// Segal et al. and small_gicp). Parameters: the rotation as an Eigen quaternion (x, y, z, w; use
// ceres::EigenQuaternionManifold) and the translation (3). Tested against Ceres' numeric
// differentiation.
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace concord::radar_gicp {

class GicpFactor final : public ceres::SizedCostFunction<3, 4, 3> {
 public:
  GicpFactor(const Eigen::Vector3d& source, const Eigen::Vector3d& target,
             const Eigen::Matrix3d& sqrt_information)
      : source_(source), target_(target), sqrt_information_(sqrt_information) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  // L with L^T L = (Sigma_q + R0 Sigma_p R0^T)^{-1}; false if the sum is not positive definite.
  static bool sqrt_information(const Eigen::Matrix3d& source_cov, const Eigen::Matrix3d& target_cov,
                               const Eigen::Matrix3d& rotation, Eigen::Matrix3d* out);

 private:
  Eigen::Vector3d source_, target_;
  Eigen::Matrix3d sqrt_information_;
};

// The sum of many matches' GICP costs as one residual block of 13 rows, exactly. With
// v = [R.col(0); R.col(1); R.col(2); t] (12) and p~ = (p, 1), R p + t = (p~^T (x) I3) v, so
//   sum_k |L_k (q_k - R p_k - t)|^2 = v^T A v - 2 g^T v + c,
//   A = sum_k (p~ p~^T) (x) W_k,  g = sum_k p~ (x) W_k q_k,  c = sum_k q_k^T W_k q_k,  W = L^T L,
// a quadratic in v whatever the number of matches. With A = U^T U (its eigen-decomposition, so a
// rank-deficient A, e.g. point-to-plane on one plane, is exact too) the block's residual is
// [U v - w; sqrt(c - |w|^2)], w = U^+T g: the same cost at every (q, t), the same minimiser,
// and Ceres' work per iteration is independent of the number of matches (the sums are formed
// once per ICP iteration, 60 multiply-adds per match). For the matches that carry no robust
// kernel (plain GICP, PCM's clique, GNC's weights folded into L); a kernel is applied per
// residual block, so M-estimator strategies keep one GicpFactor per match.
class CondensedGicpFactor final : public ceres::SizedCostFunction<13, 4, 3> {
 public:
  struct Match {
    Eigen::Vector3d source, target;
    Eigen::Matrix3d sqrt_information;
  };
  explicit CondensedGicpFactor(const std::vector<Match>& matches);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Matrix<double, 12, 12> u_;
  Eigen::Matrix<double, 12, 1> w_;
  double offset_ = 0.0;  // sqrt(c - |w|^2): keeps the block's cost equal to the sum
};

// d(R(q) p) / d(qx, qy, qz, qw) for a unit quaternion q (the ambient Jacobian Ceres' quaternion
// manifold composes with).
Eigen::Matrix<double, 3, 4> rotate_point_jacobian(const Eigen::Quaterniond& q,
                                                  const Eigen::Vector3d& p);

}  // namespace concord::radar_gicp
