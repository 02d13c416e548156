#include "concord/radar_gicp/gicp_factor.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "concord/geometry/se3.h"

namespace concord::radar_gicp {

Eigen::Matrix<double, 3, 4> rotate_point_jacobian(const Eigen::Quaterniond& q,
                                                  const Eigen::Vector3d& p) {
  // R p = p + 2 w (v x p) + 2 v x (v x p),  v x (v x p) = v (v.p) - p (v.v).
  const double w = q.w();
  const Eigen::Vector3d v = q.vec();
  Eigen::Matrix<double, 3, 4> j;
  j.leftCols<3>() =
      -2.0 * w * geometry::skew(p) +
      2.0 * (v.dot(p) * Eigen::Matrix3d::Identity() + v * p.transpose() - 2.0 * p * v.transpose());
  j.col(3) = 2.0 * v.cross(p);
  return j;
}

bool GicpFactor::Evaluate(double const* const* parameters, double* residuals,
                          double** jacobians) const {
  const Eigen::Map<const Eigen::Quaterniond> q(parameters[0]);
  const Eigen::Map<const Eigen::Vector3d> t(parameters[1]);
  const Eigen::Vector3d error = target_ - (q * source_ + t);
  Eigen::Map<Eigen::Vector3d> r(residuals);
  r = sqrt_information_ * error;
  if (jacobians == nullptr) return true;
  if (jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> jq(jacobians[0]);
    jq = -sqrt_information_ * rotate_point_jacobian(q, source_);
  }
  if (jacobians[1] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> jt(jacobians[1]);
    jt = -sqrt_information_;
  }
  return true;
}

bool GicpFactor::sqrt_information(const Eigen::Matrix3d& source_cov,
                                  const Eigen::Matrix3d& target_cov,
                                  const Eigen::Matrix3d& rotation, Eigen::Matrix3d* out) {
  const Eigen::Matrix3d combined = target_cov + rotation * source_cov * rotation.transpose();
  // Information = combined^{-1} = (U^T U)^{-1}; with combined = L L^T (Cholesky),
  // combined^{-1} = L^{-T} L^{-1}, so the square root is L^{-1}.
  const Eigen::LLT<Eigen::Matrix3d> llt(combined);
  if (llt.info() != Eigen::Success) return false;
  *out = llt.matrixL().solve(Eigen::Matrix3d::Identity());
  return out->allFinite();
}

}  // namespace concord::radar_gicp
