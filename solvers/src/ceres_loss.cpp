#include "concord/solvers/ceres_loss.h"

namespace concord::solvers {

void RobustLossFunction::Evaluate(double s, double rho[3]) const {
  const std::array<double, 3> value = loss_.evaluate(s);
  rho[0] = value[0];
  rho[1] = value[1];
  rho[2] = value[2];
}

std::unique_ptr<ceres::LossFunction> make_ceres_loss(const RobustLoss& loss) {
  return std::make_unique<RobustLossFunction>(loss);
}

}  // namespace concord::solvers
