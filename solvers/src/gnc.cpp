#include "concord/solvers/gnc.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace concord::solvers {

Status GncParams::validate() const {
  if (kernel != RobustKernel::kTruncatedLeastSquares && kernel != RobustKernel::kGemanMcClure) {
    return invalid_argument("gnc kernel must be tls or gm, got " + std::string(to_string(kernel)));
  }
  if (!(std::isfinite(scale) && scale > 0.0)) return invalid_argument("gnc scale must be > 0");
  if (!(std::isfinite(mu_factor) && mu_factor > 1.0)) {
    return invalid_argument("gnc mu_factor must be > 1");
  }
  if (max_iterations < 1) return invalid_argument("gnc max_iterations must be >= 1");
  if (!(weight_tolerance >= 0.0) || !(cost_tolerance >= 0.0)) {
    return invalid_argument("gnc tolerances must be >= 0");
  }
  return ok_status();
}

double gnc_weight(RobustKernel kernel, double residual_sq, double scale, double mu) {
  const double c2 = scale * scale;
  if (kernel == RobustKernel::kGemanMcClure) {
    const double a = mu * c2 / (residual_sq + mu * c2);
    return a * a;
  }
  if (residual_sq >= (mu + 1.0) / mu * c2) return 0.0;
  if (residual_sq <= mu / (mu + 1.0) * c2) return 1.0;
  return std::clamp(scale * std::sqrt(mu * (mu + 1.0) / residual_sq) - mu, 0.0, 1.0);
}

GncResult run_gnc(std::size_t num_measurements, const WeightedSolve& solve,
                  const GncParams& params) {
  GncResult out;
  if (Status s = params.validate(); !s.ok()) {
    out.status = s;
    return out;
  }
  out.weights.assign(num_measurements, 1.0);
  Result<std::vector<double>> residuals = solve(out.weights);
  if (!residuals.ok()) {
    out.status = residuals.status();
    return out;
  }
  if (residuals->size() != num_measurements) {
    out.status = Status(StatusCode::kInternal,
                        "gnc: the solver returned " + std::to_string(residuals->size()) +
                            " residuals for " + std::to_string(num_measurements));
    return out;
  }
  const double c2 = params.scale * params.scale;
  const double max_r2 =
      residuals->empty() ? 0.0 : *std::max_element(residuals->begin(), residuals->end());
  const bool tls = params.kernel == RobustKernel::kTruncatedLeastSquares;
  if (max_r2 <= c2) {  // every residual already inside the kernel's quadratic part
    out.converged = true;
    return out;
  }
  double mu = tls ? c2 / std::max(2.0 * max_r2 - c2, 1e-12) : 2.0 * max_r2 / c2;
  double previous_cost = -1.0;
  for (int iteration = 1; iteration <= params.max_iterations; ++iteration) {
    for (std::size_t i = 0; i < num_measurements; ++i) {
      out.weights[i] = gnc_weight(params.kernel, (*residuals)[i], params.scale, mu);
    }
    residuals = solve(out.weights);
    out.iterations = iteration;
    if (!residuals.ok()) {
      out.status = residuals.status();
      return out;
    }
    double cost = 0.0, undecided = 0.0;
    for (std::size_t i = 0; i < num_measurements; ++i) {
      cost += out.weights[i] * (*residuals)[i];
      undecided += out.weights[i] * (1.0 - out.weights[i]);
    }
    const bool cost_settled =
        previous_cost >= 0.0 &&
        std::abs(cost - previous_cost) <= params.cost_tolerance * (previous_cost + 1e-300);
    if (tls ? (undecided <= params.weight_tolerance || cost_settled)
            : (mu <= 1.0 || cost_settled)) {
      out.converged = true;
      return out;
    }
    previous_cost = cost;
    mu = tls ? mu * params.mu_factor : std::max(1.0, mu / params.mu_factor);
  }
  out.status = Status(StatusCode::kNotConverged,
                      "gnc: " + std::to_string(params.max_iterations) + " iterations");
  return out;
}

}  // namespace concord::solvers
