#include "concord/radar_gicp/registration_cost.h"

#include <cmath>

#include "concord/radar_gicp/gicp_factor.h"

namespace concord::radar_gicp {

std::string_view to_string(RegistrationCost cost) {
  switch (cost) {
    case RegistrationCost::kGicp:
      return "gicp";
    case RegistrationCost::kPointToPlane:
      return "point-to-plane";
    case RegistrationCost::kPointToPoint:
      return "point-to-point";
  }
  return "gicp";
}

Result<RegistrationCost> parse_registration_cost(std::string_view name) {
  for (RegistrationCost cost : {RegistrationCost::kGicp, RegistrationCost::kPointToPlane,
                                RegistrationCost::kPointToPoint}) {
    if (name == to_string(cost)) return cost;
  }
  return invalid_argument("unknown registration cost '" + std::string(name) +
                          "' (valid: gicp, point-to-plane, point-to-point)");
}

bool match_whitening(RegistrationCost cost, const Eigen::Matrix3d& source_cov,
                     const Eigen::Matrix3d& target_cov, const Eigen::Vector3d& target_normal,
                     const Eigen::Matrix3d& rotation, Eigen::Matrix3d* out) {
  if (cost == RegistrationCost::kGicp) {
    return GicpFactor::sqrt_information(source_cov, target_cov, rotation, out);
  }
  const Eigen::Matrix3d combined = target_cov + rotation * source_cov * rotation.transpose();
  if (cost == RegistrationCost::kPointToPoint) {
    const double variance = combined.trace() / 3.0;
    if (!(variance > 0.0) || !std::isfinite(variance)) return false;
    *out = Eigen::Matrix3d::Identity() / std::sqrt(variance);
    return true;
  }
  const double norm = target_normal.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) return false;
  const Eigen::Vector3d n = target_normal / norm;
  const double variance = n.dot(combined * n);
  if (!(variance > 0.0) || !std::isfinite(variance)) return false;
  out->setZero();
  out->row(0) = n.transpose() / std::sqrt(variance);
  return true;
}

}  // namespace concord::radar_gicp
