#include <gtest/gtest.h>

#include <ceres/ceres.h>

#include "concord/solvers/ceres_loss.h"

namespace concord::solvers {
namespace {

TEST(CeresLoss, EvaluatesTheSameKernel) {
  for (const RobustKernel kernel : all_robust_kernels()) {
    const RobustLoss loss = RobustLoss::with_default_scale(kernel);
    const std::unique_ptr<ceres::LossFunction> ceres_loss = make_ceres_loss(loss);
    for (double s = 0.0; s < 50.0; s += 0.37) {
      double rho[3];
      ceres_loss->Evaluate(s, rho);
      const auto expected = loss.evaluate(s);
      EXPECT_EQ(rho[0], expected[0]);
      EXPECT_EQ(rho[1], expected[1]);
      EXPECT_EQ(rho[2], expected[2]);
    }
  }
}

// A 1-D location problem with one gross outlier: least squares is pulled towards it, while
// each redescending kernel (through Ceres) stays at the inliers' mean.
struct Offset {
  explicit Offset(double y) : y(y) {}
  template <class T>
  bool operator()(const T* x, T* r) const {
    r[0] = x[0] - T(y);
    return true;
  }
  double y;
};

TEST(CeresLoss, RobustKernelsIgnoreAGrossOutlierInCeres) {
  const std::vector<double> data{1.0, 1.1, 0.9, 1.05, 0.95, 40.0};
  for (const RobustKernel kernel : {RobustKernel::kGemanMcClure, RobustKernel::kTukey,
                                    RobustKernel::kWelsch, RobustKernel::kTruncatedLeastSquares,
                                    RobustKernel::kCauchy}) {
    double x = 1.2;  // start in the inliers' basin
    ceres::Problem problem;
    for (const double y : data) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Offset, 1, 1>(new Offset(y)),
                               make_ceres_loss({kernel, 1.0}).release(), &x);
    }
    ceres::Solver::Options options;
    options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    EXPECT_NEAR(x, 1.0, kernel == RobustKernel::kCauchy ? 0.1 : 0.01) << to_string(kernel);
  }
}

}  // namespace
}  // namespace concord::solvers
