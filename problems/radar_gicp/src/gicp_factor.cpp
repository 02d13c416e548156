#include "concord/radar_gicp/gicp_factor.h"

#include <Eigen/Geometry>
#include <cmath>
#include <utility>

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

namespace {

// One match's three residual rows and, when asked, its rows of the row-major Jacobians (3 x 4
// for the quaternion, 3 x 3 for the translation). A block's Jacobian is row-major over all its
// residuals, so in the stacked block match k's rows are contiguous too, at offsets 12k and 9k.
void evaluate_match(const Eigen::Quaterniond& q, const Eigen::Vector3d& t,
                    const Eigen::Vector3d& source, const Eigen::Vector3d& target,
                    const Eigen::Matrix3d& l, double* residual, double* jacobian_q,
                    double* jacobian_t) {
  Eigen::Map<Eigen::Vector3d> r(residual);
  r = l * (target - (q * source + t));
  if (jacobian_q != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> jq(jacobian_q);
    jq = -l * rotate_point_jacobian(q, source);
  }
  if (jacobian_t != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> jt(jacobian_t);
    jt = -l;
  }
}

}  // namespace

bool GicpFactor::Evaluate(double const* const* parameters, double* residuals,
                          double** jacobians) const {
  const Eigen::Map<const Eigen::Quaterniond> q(parameters[0]);
  const Eigen::Map<const Eigen::Vector3d> t(parameters[1]);
  evaluate_match(q, t, source_, target_, sqrt_information_, residuals,
                 jacobians != nullptr ? jacobians[0] : nullptr,
                 jacobians != nullptr ? jacobians[1] : nullptr);
  return true;
}

GicpBatchFactor::GicpBatchFactor(std::vector<Match> matches) : matches_(std::move(matches)) {
  set_num_residuals(static_cast<int>(3 * matches_.size()));
  mutable_parameter_block_sizes()->push_back(4);
  mutable_parameter_block_sizes()->push_back(3);
}

bool GicpBatchFactor::Evaluate(double const* const* parameters, double* residuals,
                               double** jacobians) const {
  const Eigen::Quaterniond q = Eigen::Map<const Eigen::Quaterniond>(parameters[0]);
  const Eigen::Vector3d t = Eigen::Map<const Eigen::Vector3d>(parameters[1]);
  double* jq = jacobians != nullptr ? jacobians[0] : nullptr;
  double* jt = jacobians != nullptr ? jacobians[1] : nullptr;
  // Row-major Jacobians: match k's three rows are contiguous (3 x 4 and 3 x 3 blocks).
  for (std::size_t k = 0; k < matches_.size(); ++k) {
    const Match& m = matches_[k];
    evaluate_match(q, t, m.source, m.target, m.sqrt_information, residuals + 3 * k,
                   jq != nullptr ? jq + 12 * k : nullptr, jt != nullptr ? jt + 9 * k : nullptr);
  }
  return true;
}

bool GicpFactor::sqrt_information(const Eigen::Matrix3d& source_cov,
                                  const Eigen::Matrix3d& target_cov,
                                  const Eigen::Matrix3d& rotation, Eigen::Matrix3d* out) {
  const Eigen::Matrix3d c = target_cov + rotation * source_cov * rotation.transpose();
  // Information = C^{-1}; with C = L L^T (Cholesky), C^{-1} = L^{-T} L^{-1}, so the square root
  // is L^{-1}. Written out for 3 x 3 (Eigen's LLT and triangular solve are general-size
  // routines, a tenth of an ICP solve over thousands of matches); a pivot that is not positive
  // means C is not positive definite.
  const double d0 = c(0, 0);
  if (!(d0 > 0.0)) return false;
  const double l00 = std::sqrt(d0);
  const double l10 = c(1, 0) / l00, l20 = c(2, 0) / l00;
  const double d1 = c(1, 1) - l10 * l10;
  if (!(d1 > 0.0)) return false;
  const double l11 = std::sqrt(d1);
  const double l21 = (c(2, 1) - l20 * l10) / l11;
  const double d2 = c(2, 2) - l20 * l20 - l21 * l21;
  if (!(d2 > 0.0)) return false;
  const double l22 = std::sqrt(d2);
  const double m00 = 1.0 / l00, m11 = 1.0 / l11, m22 = 1.0 / l22;
  const double m10 = -l10 * m00 / l11;
  const double m21 = -l21 * m11 / l22;
  const double m20 = -(l20 * m00 + l21 * m10) / l22;
  *out << m00, 0.0, 0.0, m10, m11, 0.0, m20, m21, m22;
  return out->allFinite();
}

}  // namespace concord::radar_gicp
