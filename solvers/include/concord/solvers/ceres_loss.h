// Ceres adapter for concord's robust kernels: one ceres::LossFunction that evaluates a
// RobustLoss (concord/core/robust_loss.h), so every kernel keeps the same scale convention in
// Ceres problems as in IRLS/GNC weighting.
#pragma once

#include <ceres/loss_function.h>

#include <memory>

#include "concord/core/robust_loss.h"

namespace concord::solvers {

class RobustLossFunction final : public ceres::LossFunction {
 public:
  explicit RobustLossFunction(const RobustLoss& loss) : loss_(loss) {}
  void Evaluate(double s, double rho[3]) const override;
  const RobustLoss& loss() const { return loss_; }

 private:
  RobustLoss loss_;
};

// A new Ceres loss for the kernel (hand it to ceres::Problem, which takes ownership by default).
std::unique_ptr<ceres::LossFunction> make_ceres_loss(const RobustLoss& loss);

}  // namespace concord::solvers
