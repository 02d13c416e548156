// Graduated non-convexity (Yang, Antonante, Tzoumas, Carlone, RA-L 2020) as a problem-agnostic
// outer loop: any weighted least-squares solver becomes a robust estimator.
//
// The caller provides solve(weights) -> whitened squared residuals r_i^2 of the estimate that
// minimises sum_i w_i r_i^2. GNC starts from the least-squares estimate (all weights 1), then
// alternates a closed-form weight update with a weighted solve while it anneals the surrogate
// from convex towards the robust kernel:
//   tls  weights w_i = 1 if r^2 <= mu/(mu+1) c^2, 0 if r^2 >= (mu+1)/mu c^2,
//        c sqrt(mu (mu+1)) / r - mu between; mu starts at c^2 / (2 max r^2 - c^2) and grows by
//        `mu_factor` (the kernel becomes TLS as mu -> inf).
//   gm   w_i = (mu c^2 / (r^2 + mu c^2))^2; mu starts at 2 max r^2 / c^2 and shrinks by
//        `mu_factor` down to 1 (Geman-McClure with scale c).
// c is the kernel's scale in whitened sigmas (robust_loss.h convention): TLS gives zero weight
// beyond |r| = c. The loop stops when the weights are binary to `weight_tolerance` (TLS), mu
// has reached 1 (GM), the weighted cost stops changing, or `max_iterations` is hit (status
// kNotConverged, weights of the last iterate).
#pragma once

#include <functional>
#include <vector>

#include "concord/core/result.h"
#include "concord/core/robust_loss.h"

namespace concord::solvers {

struct GncParams {
  RobustKernel kernel =
      RobustKernel::kTruncatedLeastSquares;  // kTruncatedLeastSquares or kGemanMcClure
  double scale = 3.0;                        // c, whitened sigmas
  double mu_factor = 1.4;                    // the annealing step of the paper
  int max_iterations = 100;                  // outer iterations (weighted solves after the first)
  double weight_tolerance = 1e-6;            // TLS: stop when sum w (1 - w) is below this
  double cost_tolerance = 1e-9;  // relative change of the weighted cost that counts as no change
  Status validate() const;
};

struct GncResult {
  std::vector<double> weights;  // final weights in [0, 1]
  int iterations = 0;           // weighted solves after the initial least-squares one
  bool converged = false;
  Status status;  // ok, kNotConverged, or the weighted solver's error
};

// Returns whitened squared residuals (one per measurement) of the weighted solution, or an error.
using WeightedSolve =
    std::function<Result<std::vector<double>>(const std::vector<double>& weights)>;

GncResult run_gnc(std::size_t num_measurements, const WeightedSolve& solve,
                  const GncParams& params = {});

// The weight of one whitened squared residual at control parameter mu (exposed for tests).
double gnc_weight(RobustKernel kernel, double residual_sq, double scale, double mu);

}  // namespace concord::solvers
