#include <gtest/gtest.h>

#include <cmath>

#include "concord/core/random.h"
#include "concord/solvers/gnc.h"

namespace concord::solvers {
namespace {

TEST(Gnc, TlsWeightsBecomeBinaryAsMuGrows) {
  const double c = 3.0;
  for (const double r : {0.5, 2.9, 3.1, 10.0}) {
    const double w = gnc_weight(RobustKernel::kTruncatedLeastSquares, r * r, c, 1e6);
    EXPECT_EQ(w, r < c ? 1.0 : 0.0) << r;
  }
  // Small mu: the surrogate is nearly convex, a residual of 2c still has weight.
  EXPECT_GT(gnc_weight(RobustKernel::kTruncatedLeastSquares, 36.0, c, 0.01), 0.0);
  // The weight is continuous at both ends of the transition band.
  const double mu = 2.0;
  const double lo = mu / (mu + 1) * c * c, hi = (mu + 1) / mu * c * c;
  EXPECT_NEAR(gnc_weight(RobustKernel::kTruncatedLeastSquares, lo * (1 + 1e-12), c, mu), 1.0, 1e-6);
  EXPECT_NEAR(gnc_weight(RobustKernel::kTruncatedLeastSquares, hi * (1 - 1e-12), c, mu), 0.0, 1e-6);
}

TEST(Gnc, GemanMcClureWeightAtMuOneIsTheKernelsIrlsWeight) {
  const RobustLoss gm{RobustKernel::kGemanMcClure, 2.0};
  for (const double s : {0.0, 0.5, 4.0, 9.0, 100.0}) {
    EXPECT_NEAR(gnc_weight(RobustKernel::kGemanMcClure, s, 2.0, 1.0), gm.weight(s), 1e-12) << s;
  }
}

// A 1-D robust location problem: 70 inliers around 5 (sigma 0.1), 30 outliers spread over
// [-50, 50]. The weighted solve is the weighted mean; GNC must end at the inliers' mean.
TEST(Gnc, RobustMeanIgnoresOutliers) {
  Rng rng(3);
  std::vector<double> x;
  double inlier_sum = 0.0;
  for (int i = 0; i < 70; ++i) {
    x.push_back(5.0 + 0.1 * rng.normal());
    inlier_sum += x.back();
  }
  for (int i = 0; i < 30; ++i) x.push_back(rng.uniform(-50, 50));
  const double sigma = 0.1;
  for (const RobustKernel kernel :
       {RobustKernel::kTruncatedLeastSquares, RobustKernel::kGemanMcClure}) {
    double mean = 0.0;
    auto solve = [&](const std::vector<double>& w) -> Result<std::vector<double>> {
      double sw = 0.0, swx = 0.0;
      for (std::size_t i = 0; i < x.size(); ++i) {
        sw += w[i];
        swx += w[i] * x[i];
      }
      if (!(sw > 0.0)) return Status(StatusCode::kDegenerate, "all weights zero");
      mean = swx / sw;
      std::vector<double> r2(x.size());
      for (std::size_t i = 0; i < x.size(); ++i)
        r2[i] = (x[i] - mean) * (x[i] - mean) / (sigma * sigma);
      return r2;
    };
    GncParams params;
    params.kernel = kernel;
    const GncResult result = run_gnc(x.size(), solve, params);
    ASSERT_TRUE(result.status.ok()) << result.status.to_string();
    EXPECT_TRUE(result.converged);
    EXPECT_NEAR(mean, inlier_sum / 70.0, 0.02) << to_string(kernel);
    // TLS ends with zero weight beyond c sigmas; Geman-McClure only decays, as (c^2 / r^2)^2.
    const bool tls = kernel == RobustKernel::kTruncatedLeastSquares;
    for (std::size_t i = 70; i < x.size(); ++i) {
      if (std::abs(x[i] - 5.0) > (tls ? 1.0 : 3.0)) {
        EXPECT_LT(result.weights[i], tls ? 1e-12 : 1e-3) << i;
      }
    }
  }
}

TEST(Gnc, ErrorsAreReported) {
  auto ok_solve = [](const std::vector<double>& w) -> Result<std::vector<double>> {
    return std::vector<double>(w.size(), 100.0);
  };
  GncParams huber;
  huber.kernel = RobustKernel::kHuber;
  EXPECT_EQ(run_gnc(3, ok_solve, huber).status.code(), StatusCode::kInvalidArgument);
  auto failing = [](const std::vector<double>&) -> Result<std::vector<double>> {
    return Status(StatusCode::kDegenerate, "nope");
  };
  EXPECT_EQ(run_gnc(3, failing).status.code(), StatusCode::kDegenerate);
  auto wrong_size = [](const std::vector<double>&) -> Result<std::vector<double>> {
    return std::vector<double>(2, 1.0);
  };
  EXPECT_EQ(run_gnc(3, wrong_size).status.code(), StatusCode::kInternal);
}

}  // namespace
}  // namespace concord::solvers
