#include "concord/pose_graph/edge_factor.h"

#include <ceres/manifold.h>

#include "concord/geometry/se3.h"

namespace concord::pose_graph {
namespace {

using Matrix63 = Eigen::Matrix<double, 6, 3>;

// The ambient (6 x 4, row-major) Jacobian whose product with the quaternion manifold's
// PlusJacobian at q is `tangent`.
void write_ambient(const Matrix63& tangent, const double* q, double* out) {
  Eigen::Matrix<double, 4, 3, Eigen::RowMajor> plus;
  ceres::EigenQuaternionManifold().PlusJacobian(q, plus.data());
  const double norm2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  Eigen::Map<Eigen::Matrix<double, 6, 4, Eigen::RowMajor>> ambient(out);
  ambient = tangent * plus.transpose() / norm2;
}

}  // namespace

Se3EdgeFactor::Se3EdgeFactor(const Eigen::Isometry3d& measurement,
                             const Eigen::Matrix<double, 6, 6>& sqrt_information)
    : qz_inverse_(Eigen::Quaterniond(measurement.linear()).conjugate()),
      tz_(measurement.translation()),
      sqrt_information_(sqrt_information) {}

bool Se3EdgeFactor::Evaluate(double const* const* parameters, double* residuals,
                             double** jacobians) const {
  const Eigen::Map<const Eigen::Quaterniond> qi(parameters[0]), qj(parameters[2]);
  const Eigen::Map<const Eigen::Vector3d> ti(parameters[1]), tj(parameters[3]);
  const Eigen::Quaterniond qi_inverse = qi.conjugate();
  const Eigen::Vector3d d = tj - ti;
  const Eigen::Quaterniond q_err = qz_inverse_ * (qi_inverse * qj);
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = qz_inverse_ * (qi_inverse * d - tz_);
  e.tail<3>() = 2.0 * q_err.vec();
  Eigen::Map<Eigen::Matrix<double, 6, 1>> r(residuals);
  r = sqrt_information_ * e;
  if (jacobians == nullptr) return true;
  const Eigen::Matrix3d a = (qz_inverse_ * qi_inverse).toRotationMatrix();
  const Eigen::Matrix3d m = q_err.w() * Eigen::Matrix3d::Identity() - geometry::skew(q_err.vec());
  Matrix63 j;
  if (jacobians[0] != nullptr) {  // q_i
    j.topRows<3>() = 2.0 * a * geometry::skew(d);
    j.bottomRows<3>() = -2.0 * m * a;
    write_ambient(sqrt_information_ * j, parameters[0], jacobians[0]);
  }
  if (jacobians[1] != nullptr) {  // t_i
    j.topRows<3>() = -a;
    j.bottomRows<3>().setZero();
    Eigen::Map<Eigen::Matrix<double, 6, 3, Eigen::RowMajor>> jt(jacobians[1]);
    jt = sqrt_information_ * j;
  }
  if (jacobians[2] != nullptr) {  // q_j
    j.topRows<3>().setZero();
    j.bottomRows<3>() = 2.0 * m * a;
    write_ambient(sqrt_information_ * j, parameters[2], jacobians[2]);
  }
  if (jacobians[3] != nullptr) {  // t_j
    j.topRows<3>() = a;
    j.bottomRows<3>().setZero();
    Eigen::Map<Eigen::Matrix<double, 6, 3, Eigen::RowMajor>> jt(jacobians[3]);
    jt = sqrt_information_ * j;
  }
  return true;
}

}  // namespace concord::pose_graph
