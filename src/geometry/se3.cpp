#include "concord/geometry/se3.h"

#include <Eigen/LU>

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

namespace {

// V(omega) = I + (1 - cos t)/t^2 W + (t - sin t)/t^3 W^2, W = [omega]x, t = |omega|; its
// coefficients by Taylor series near t = 0.
Eigen::Matrix3d left_jacobian(const Eigen::Vector3d& omega) {
  const double t = omega.norm();
  const Eigen::Matrix3d w = skew(omega);
  double a, b;
  if (t < 1e-5) {
    a = 0.5 - t * t / 24.0;
    b = 1.0 / 6.0 - t * t / 120.0;
  } else {
    a = (1.0 - std::cos(t)) / (t * t);
    b = (t - std::sin(t)) / (t * t * t);
  }
  return Eigen::Matrix3d::Identity() + a * w + b * w * w;
}

}  // namespace

Eigen::Isometry3d se3_exp(const Vector6d& xi) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = so3_exp(xi.tail<3>());
  t.translation() = left_jacobian(xi.tail<3>()) * xi.head<3>();
  return t;
}

Vector6d se3_log(const Eigen::Isometry3d& transform) {
  Vector6d xi;
  xi.tail<3>() = so3_log(transform.linear());
  xi.head<3>() = left_jacobian(xi.tail<3>()).inverse() * transform.translation();
  return xi;
}

Matrix6d se3_adjoint(const Eigen::Isometry3d& transform) {
  Matrix6d ad = Matrix6d::Zero();
  const Eigen::Matrix3d r = transform.linear();
  ad.topLeftCorner<3, 3>() = r;
  ad.topRightCorner<3, 3>() = skew(transform.translation()) * r;
  ad.bottomRightCorner<3, 3>() = r;
  return ad;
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
