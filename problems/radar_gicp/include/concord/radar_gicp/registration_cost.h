// The per-match cost of the ICP refinement. All three are the same residual r = L e with
// e = q - (R p + t) and a 3x3 whitening L fixed at the iteration's linearisation rotation R0, so
// one Ceres factor (GicpFactor), one Hessian and every rejection strategy serve them all; they
// differ only in L:
//   gicp            L^T L = C^-1,  C = Sigma_q + R0 Sigma_p R0^T           (Segal et al.)
//   point-to-plane  L = [n^T / sigma_n; 0; 0],  sigma_n^2 = n^T C n        (n: target normal)
//   point-to-point  L = I / sigma,  sigma^2 = trace(C) / 3
// Point-to-point and point-to-plane are the classic ICP costs; each pair's scalar variance comes
// from the same covariances GICP uses, so a robust kernel's scale means "so many standard
// deviations" in all three and a comparison changes the cost only.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "concord/core/result.h"

namespace concord::radar_gicp {

enum class RegistrationCost { kGicp, kPointToPlane, kPointToPoint };

std::string_view to_string(RegistrationCost cost);
// "gicp", "point-to-plane" or "point-to-point"; anything else is an error listing them.
Result<RegistrationCost> parse_registration_cost(std::string_view name);

// L for one match (see above). `target_normal` is used by point-to-plane only; a zero normal
// (no plane at that target point) or a covariance that is not positive definite along the
// residual gives false: the match cannot be weighed and is skipped.
bool match_whitening(RegistrationCost cost, const Eigen::Matrix3d& source_cov,
                     const Eigen::Matrix3d& target_cov, const Eigen::Vector3d& target_normal,
                     const Eigen::Matrix3d& rotation, Eigen::Matrix3d* out);

}  // namespace concord::radar_gicp
