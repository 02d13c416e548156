// Se3EdgeFactor: the residual of one 3D pose-graph edge as a Ceres cost function with analytic
// Jacobians. With poses (R_i, t_i), (R_j, t_j) and the measurement (R_z, t_z):
//   e_t = R_z^T (R_i^T (t_j - t_i) - t_z),   e_r = 2 vec(q_z^-1 q_i^-1 q_j),   r = L [e_t; e_r]
// (L^T L = the edge's information). Rotations are Eigen quaternions (x, y, z, w) on
// ceres::EigenQuaternionManifold, whose update is q <- exp(delta) q. The Jacobians are derived
// in that tangent space, where they are short closed forms:
//   de_t/dt_i = -A, de_t/dt_j = A, de_t/ddelta_i = 2 A [t_j - t_i]x, de_t/ddelta_j = 0,
//   de_r/ddelta_j = 2 (w I - [v]x) A = -de_r/ddelta_i,
// with A = R_z^T R_i^T and (w, v) = q_z^-1 q_i^-1 q_j. They are handed to Ceres as J P^T / |q|^2,
// P the manifold's PlusJacobian (P^T P = |q|^2 I), so that J_ambient P, the product the solver
// uses, is exactly the tangent Jacobian. Tested against numeric differentiation through the
// manifold.
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace concord::pose_graph {

class Se3EdgeFactor final : public ceres::SizedCostFunction<6, 4, 3, 4, 3> {
 public:
  // `sqrt_information`: L above, upper triangular or not.
  Se3EdgeFactor(const Eigen::Isometry3d& measurement,
                const Eigen::Matrix<double, 6, 6>& sqrt_information);

  // Parameters: q_i, t_i, q_j, t_j.
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Quaterniond qz_inverse_;
  Eigen::Vector3d tz_;
  Eigen::Matrix<double, 6, 6> sqrt_information_;
};

}  // namespace concord::pose_graph
