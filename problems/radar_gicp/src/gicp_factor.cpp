#include "concord/radar_gicp/gicp_factor.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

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
  Eigen::Map<Eigen::Vector3d> r(residuals);
  r = sqrt_information_ * (target_ - (q * source_ + t));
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

CondensedGicpFactor::CondensedGicpFactor(const std::vector<Match>& matches) {
  Eigen::Matrix<double, 12, 12> a = Eigen::Matrix<double, 12, 12>::Zero();
  Eigen::Matrix<double, 12, 1> g = Eigen::Matrix<double, 12, 1>::Zero();
  double c = 0.0;
  for (const Match& m : matches) {
    const Eigen::Matrix3d w = m.sqrt_information.transpose() * m.sqrt_information;
    const Eigen::Vector3d wq = w * m.target;
    const Eigen::Vector4d p(m.source.x(), m.source.y(), m.source.z(), 1.0);
    for (int i = 0; i < 4; ++i) {
      g.segment<3>(3 * i) += p(i) * wq;
      for (int j = i; j < 4; ++j) a.block<3, 3>(3 * i, 3 * j) += (p(i) * p(j)) * w;
    }
    c += m.target.dot(wq);
  }
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < i; ++j)
      a.block<3, 3>(3 * i, 3 * j) = a.block<3, 3>(3 * j, 3 * i).transpose();
  }
  // A = V D V^T, U = D^1/2 V^T. Directions with no information (D ~ 0) get zero rows; g has no
  // component there (it lies in the range of A), so dropping them loses nothing.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> eig(a);
  const double largest = std::max(0.0, eig.eigenvalues()(11));
  const Eigen::Matrix<double, 12, 1> vg = eig.eigenvectors().transpose() * g;
  u_.setZero();
  w_.setZero();
  for (int i = 0; i < 12; ++i) {
    const double d = eig.eigenvalues()(i);
    if (!(d > 1e-14 * largest)) continue;
    const double root = std::sqrt(d);
    u_.row(i) = root * eig.eigenvectors().col(i).transpose();
    w_(i) = vg(i) / root;
  }
  offset_ = std::sqrt(std::max(0.0, c - w_.squaredNorm()));
}

bool CondensedGicpFactor::Evaluate(double const* const* parameters, double* residuals,
                                   double** jacobians) const {
  const Eigen::Map<const Eigen::Quaterniond> q(parameters[0]);
  const Eigen::Map<const Eigen::Vector3d> t(parameters[1]);
  const Eigen::Matrix3d r = q.toRotationMatrix();
  Eigen::Matrix<double, 12, 1> v;
  v << r.col(0), r.col(1), r.col(2), t;
  Eigen::Map<Eigen::Matrix<double, 13, 1>> out(residuals);
  out.head<12>() = u_ * v - w_;
  out(12) = offset_;
  if (jacobians == nullptr) return true;
  if (jacobians[0] != nullptr) {
    // d v / d q: the columns of R are R e_a.
    Eigen::Matrix<double, 9, 4> dv;
    for (int a = 0; a < 3; ++a) {
      dv.block<3, 4>(3 * a, 0) = rotate_point_jacobian(q, Eigen::Vector3d::Unit(a));
    }
    Eigen::Map<Eigen::Matrix<double, 13, 4, Eigen::RowMajor>> jq(jacobians[0]);
    jq.topRows<12>() = u_.leftCols<9>() * dv;
    jq.row(12).setZero();
  }
  if (jacobians[1] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 13, 3, Eigen::RowMajor>> jt(jacobians[1]);
    jt.topRows<12>() = u_.rightCols<3>();
    jt.row(12).setZero();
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
