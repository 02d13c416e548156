// Small SE(3)/SO(3) helpers on Eigen types (Eigen only): exponential maps, angles between
// rotations and translation/rotation errors, used by problems, metrics and tests.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace concord::geometry {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// Rotation exp map: axis-angle vector (radians) to rotation matrix (Rodrigues).
Eigen::Matrix3d so3_exp(const Eigen::Vector3d& omega);
// Inverse of so3_exp, angle in [0, pi].
Eigen::Vector3d so3_log(const Eigen::Matrix3d& rotation);
// [rho; omega] (translation first) -> transform with rotation so3_exp(omega), translation rho.
Eigen::Isometry3d se3_from_vector(const Vector6d& xi);
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

// The SE(3) Lie group maps with tangent [rho; omega] (translation part first):
// se3_exp(xi) = [so3_exp(omega), V(omega) rho], se3_log its inverse, and the adjoint
// Ad_T = [[R, [t]x R], [0, R]] with T exp(xi) T^-1 = exp(Ad_T xi). Used for covariance
// propagation along pose chains (pose-graph loop invariant).
using Matrix6d = Eigen::Matrix<double, 6, 6>;
Eigen::Isometry3d se3_exp(const Vector6d& xi);
Vector6d se3_log(const Eigen::Isometry3d& transform);
Matrix6d se3_adjoint(const Eigen::Isometry3d& transform);

// Angle of a rotation matrix in radians, robust near 0 and pi.
double rotation_angle(const Eigen::Matrix3d& rotation);
// Geodesic angle between two rotations, radians.
double rotation_distance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// Makes a matrix the nearest rotation (SVD projection), e.g. after accumulating round-off.
Eigen::Matrix3d project_to_rotation(const Eigen::Matrix3d& m);

}  // namespace concord::geometry
