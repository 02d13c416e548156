// RobustLoss: the M-estimator kernels concord offers, with ONE scale convention.
//
// Whitening and robustness are separate steps (as in GTSAM): a residual is first whitened by
// its covariance, r = Sigma^{-1/2} e, then the kernel acts on s = |r|^2. So the scale c is in
// sigmas of the whitened residual, whatever the problem's units:
//
//   c is the whitened residual norm at which the kernel departs from least squares.
//   Huber turns linear at |r| = c; Tukey and TLS give zero weight beyond c; the smooth kernels
//   weight a residual of norm c by 1/2 (Cauchy), 1/4 (Geman-McClure) and 1/e (Welsch).
//
// rho follows Ceres' convention (cost = 1/2 rho(s), rho(0) = 0, rho'(0) = 1), so the same
// kernel plugs into ceres::LossFunction (concord/solvers/ceres_loss.h) and into IRLS/GNC weights
// (weight = rho'(s)). With c the kernel's scale and s = r^2:
//   huber    rho = s                         (s <= c^2),  2 c sqrt(s) - c^2          otherwise
//   cauchy   rho = c^2 log(1 + s / c^2)
//   gm       rho = s c^2 / (c^2 + s)                                         (Geman-McClure)
//   tukey    rho = c^2/3 (1 - (1 - s/c^2)^3)  (s <= c^2),  c^2 / 3                   otherwise
//   welsch   rho = c^2 (1 - exp(-s / c^2))
//   tls      rho = s                         (s <= c^2),  c^2   (truncated least squares)
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "concord/core/result.h"

namespace concord {

enum class RobustKernel { kHuber, kCauchy, kGemanMcClure, kTukey, kWelsch, kTruncatedLeastSquares };

// Canonical names: huber, cauchy, gm, tukey, welsch, tls. parse also accepts "geman-mcclure"
// and "truncated".
std::string_view to_string(RobustKernel kernel);
Result<RobustKernel> parse_robust_kernel(std::string_view name);
std::vector<RobustKernel> all_robust_kernels();

// Default scale c per kernel, in whitened sigmas. Huber 1.345, Cauchy 2.3849, Tukey 4.6851 and
// Welsch 2.9846 are the classical constants giving 95% asymptotic efficiency on Gaussian
// (1-D) residuals; Geman-McClure and TLS default to 3 (a 3-sigma gate: 99.7% of 1-D Gaussian
// inliers are inside). Residual vectors of dimension d have |r|^2 ~ chi^2(d), so a user may
// want a larger c for d > 1; the convention itself does not change.
double default_robust_scale(RobustKernel kernel);

struct RobustLoss {
  RobustKernel kernel = RobustKernel::kHuber;
  double scale = 1.345;

  static RobustLoss with_default_scale(RobustKernel kernel) {
    return {kernel, default_robust_scale(kernel)};
  }
  Status validate() const;  // scale finite and > 0

  // {rho(s), rho'(s), rho''(s)} for s = |r|^2 >= 0 (Ceres' LossFunction::Evaluate layout).
  std::array<double, 3> evaluate(double s) const;
  double rho(double s) const { return evaluate(s)[0]; }
  // IRLS weight rho'(s) in [0, 1].
  double weight(double s) const { return evaluate(s)[1]; }
};

}  // namespace concord
