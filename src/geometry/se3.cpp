#include "concord/geometry/se3.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace concord::geometry {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

Eigen::Matrix3d so3_exp(const Eigen::Vector3d& omega) {
  const double angle = omega.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + skew(omega);
  return Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
}

Eigen::Vector3d so3_log(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd aa(rotation);
  return aa.angle() * aa.axis();
}

Eigen::Isometry3d se3_from_vector(const Vector6d& xi) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = so3_exp(xi.tail<3>());
  t.translation() = xi.head<3>();
  return t;
}

double rotation_angle(const Eigen::Matrix3d& rotation) {
  // atan2 of (|vee(R - R^T)| / 2, (trace - 1) / 2) is accurate at both ends of [0, pi].
  const Eigen::Matrix3d a = rotation - rotation.transpose();
  const double s = 0.5 * Eigen::Vector3d(a(2, 1), a(0, 2), a(1, 0)).norm();
  const double c = 0.5 * (rotation.trace() - 1.0);
  return std::atan2(s, c);
}

double rotation_distance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return rotation_angle(a.transpose() * b);
}

Eigen::Matrix3d project_to_rotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

}  // namespace concord::geometry
