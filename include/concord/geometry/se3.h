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

// Angle of a rotation matrix in radians, robust near 0 and pi.
double rotation_angle(const Eigen::Matrix3d& rotation);
// Geodesic angle between two rotations, radians.
double rotation_distance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// Makes a matrix the nearest rotation (SVD projection), e.g. after accumulating round-off.
Eigen::Matrix3d project_to_rotation(const Eigen::Matrix3d& m);

}  // namespace concord::geometry
