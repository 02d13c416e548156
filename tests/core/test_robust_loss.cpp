#include <gtest/gtest.h>

#include <cmath>

#include "concord/core/robust_loss.h"

namespace concord {
namespace {

class KernelTest : public ::testing::TestWithParam<RobustKernel> {};

TEST_P(KernelTest, CeresConventionAtZero) {
  const RobustLoss loss = RobustLoss::with_default_scale(GetParam());
  const auto at0 = loss.evaluate(0.0);
  EXPECT_DOUBLE_EQ(at0[0], 0.0);
  EXPECT_DOUBLE_EQ(at0[1], 1.0);
}

// rho' and rho'' against central differences, away from the kinks at s = c^2.
TEST_P(KernelTest, DerivativesMatchNumeric) {
  for (const double c : {0.5, 1.0, 3.0}) {
    const RobustLoss loss{GetParam(), c};
    for (double s = 0.013; s < 30.0; s *= 1.37) {
      if (std::abs(s - c * c) < 1e-3) continue;
      const double h = 1e-6 * std::max(1.0, s);
      const auto v = loss.evaluate(s);
      const double d1 = (loss.rho(s + h) - loss.rho(s - h)) / (2 * h);
      const double d2 = (loss.weight(s + h) - loss.weight(s - h)) / (2 * h);
      EXPECT_NEAR(v[1], d1, 1e-6) << to_string(GetParam()) << " s=" << s << " c=" << c;
      EXPECT_NEAR(v[2], d2, 1e-5) << to_string(GetParam()) << " s=" << s << " c=" << c;
    }
  }
}

TEST_P(KernelTest, WeightsInUnitIntervalAndNonIncreasing) {
  const RobustLoss loss = RobustLoss::with_default_scale(GetParam());
  double previous = 1.0;
  for (double s = 0.0; s < 100.0; s += 0.1) {
    const double w = loss.weight(s);
    EXPECT_GE(w, 0.0);
    EXPECT_LE(w, previous + 1e-15);
    previous = w;
  }
}

TEST_P(KernelTest, NameRoundTrips) {
  const Result<RobustKernel> parsed = parse_robust_kernel(to_string(GetParam()));
  ASSERT_TRUE(parsed.ok());
  EXPECT_EQ(*parsed, GetParam());
}

INSTANTIATE_TEST_SUITE_P(AllKernels, KernelTest, ::testing::ValuesIn(all_robust_kernels()),
                         [](const auto& info) { return std::string(to_string(info.param)); });

// The one scale convention (robust_loss.h): c is the whitened residual norm where the kernel
// departs from least squares.
TEST(RobustLoss, ScaleConvention) {
  const double c = 2.0, s_at_c = c * c;
  EXPECT_DOUBLE_EQ(RobustLoss({RobustKernel::kHuber, c}).weight(s_at_c), 1.0);
  EXPECT_LT(RobustLoss({RobustKernel::kHuber, c}).weight(s_at_c * 1.01), 1.0);
  EXPECT_DOUBLE_EQ(RobustLoss({RobustKernel::kCauchy, c}).weight(s_at_c), 0.5);
  EXPECT_DOUBLE_EQ(RobustLoss({RobustKernel::kGemanMcClure, c}).weight(s_at_c), 0.25);
  EXPECT_NEAR(RobustLoss({RobustKernel::kWelsch, c}).weight(s_at_c), std::exp(-1.0), 1e-15);
  EXPECT_DOUBLE_EQ(RobustLoss({RobustKernel::kTukey, c}).weight(s_at_c * 1.0001), 0.0);
  EXPECT_DOUBLE_EQ(RobustLoss({RobustKernel::kTruncatedLeastSquares, c}).weight(s_at_c * 1.0001),
                   0.0);
  EXPECT_DOUBLE_EQ(RobustLoss({RobustKernel::kTruncatedLeastSquares, c}).rho(100.0), c * c);
}

TEST(RobustLoss, HuberMatchesClosedForm) {
  const RobustLoss huber{RobustKernel::kHuber, 1.5};
  // Ceres cost 1/2 rho(r^2): quadratic below c, linear 2c|r| - c^2 above.
  EXPECT_DOUBLE_EQ(huber.rho(1.0), 1.0);
  EXPECT_DOUBLE_EQ(huber.rho(9.0), 2 * 1.5 * 3.0 - 2.25);
}

TEST(RobustLoss, ParseErrorsListValidNames) {
  const Result<RobustKernel> bad = parse_robust_kernel("lorentz");
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("huber"), std::string::npos);
  EXPECT_EQ(*parse_robust_kernel("geman-mcclure"), RobustKernel::kGemanMcClure);
  EXPECT_FALSE(RobustLoss({RobustKernel::kHuber, 0.0}).validate().ok());
}

}  // namespace
}  // namespace concord
