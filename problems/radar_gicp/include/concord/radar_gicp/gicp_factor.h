// GicpFactor: the GICP residual of one matched pair as a Ceres cost function with analytic
// Jacobians (DESIGN.md §3):
//   r = L (q - (R p + t)),   L^T L = (Sigma_q + R0 Sigma_p R0^T)^{-1}
// with the weighting fixed at the linearisation rotation R0 of the current ICP iteration (as in
// Segal et al. and small_gicp). Parameters: the rotation as an Eigen quaternion (x, y, z, w; use
// ceres::EigenQuaternionManifold) and the translation (3). Tested against Ceres' numeric
// differentiation.
#pragma once

#include <ceres/cost_function.h>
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

// The same residual for many matches stacked in one residual block (3 rows per match), for the
// matches that carry no robust kernel (plain GICP, PCM's clique, GNC's weights folded into L).
// Ceres' cost per residual block (bookkeeping, a virtual call, a Jacobian block) is most of an
// ICP solve over thousands of matches; one block leaves only the arithmetic. A robust kernel is
// applied by Ceres per residual block, so M-estimator strategies keep one GicpFactor per match.
class GicpBatchFactor final : public ceres::CostFunction {
 public:
  struct Match {
    Eigen::Vector3d source, target;
    Eigen::Matrix3d sqrt_information;
  };
  explicit GicpBatchFactor(std::vector<Match> matches);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  std::vector<Match> matches_;
};

// d(R(q) p) / d(qx, qy, qz, qw) for a unit quaternion q (the ambient Jacobian Ceres' quaternion
// manifold composes with).
Eigen::Matrix<double, 3, 4> rotate_point_jacobian(const Eigen::Quaterniond& q,
                                                  const Eigen::Vector3d& p);

}  // namespace concord::radar_gicp
