#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "concord/core/random.h"
#include "concord/radar/measurement_model.h"

namespace concord::radar {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(RadarModel, SphericalRoundTrip) {
  Rng rng(1);
  for (int k = 0; k < 1000; ++k) {
    const SphericalPoint s{rng.uniform(0.5, 150.0), rng.uniform(-3.1, 3.1), rng.uniform(-1.5, 1.5)};
    const SphericalPoint back = cartesian_to_spherical(spherical_to_cartesian(s));
    EXPECT_NEAR(back.range, s.range, 1e-9);
    EXPECT_NEAR(back.azimuth, s.azimuth, 1e-12);
    EXPECT_NEAR(back.elevation, s.elevation, 1e-9);
  }
  const Eigen::Vector3d forward = spherical_to_cartesian({10.0, 0.0, 0.0});
  EXPECT_TRUE(forward.isApprox(Eigen::Vector3d(10, 0, 0)));
  const Eigen::Vector3d left = spherical_to_cartesian({2.0, std::numbers::pi / 2, 0.0});
  EXPECT_NEAR(left.y(), 2.0, 1e-15);
  EXPECT_EQ(cartesian_to_spherical(Eigen::Vector3d::Zero()).range, 0.0);
}

TEST(RadarModel, JacobianMatchesNumeric) {
  Rng rng(2);
  for (int k = 0; k < 200; ++k) {
    const SphericalPoint s{rng.uniform(0.5, 150.0), rng.uniform(-3.0, 3.0), rng.uniform(-1.4, 1.4)};
    const Eigen::Matrix3d j = spherical_jacobian(s);
    const double h = 1e-6;
    for (int c = 0; c < 3; ++c) {
      SphericalPoint plus = s, minus = s;
      double* fields_plus[3] = {&plus.range, &plus.azimuth, &plus.elevation};
      double* fields_minus[3] = {&minus.range, &minus.azimuth, &minus.elevation};
      *fields_plus[c] += h;
      *fields_minus[c] -= h;
      const Eigen::Vector3d numeric =
          (spherical_to_cartesian(plus) - spherical_to_cartesian(minus)) / (2 * h);
      EXPECT_TRUE(numeric.isApprox(j.col(c), 1e-6)) << "column " << c;
    }
  }
}

TEST(RadarModel, CovarianceEqualsRotatedDiagonalForm) {
  const RadarNoise noise = RadarNoise::from_degrees(0.1, 0.5, 1.0);
  const SphericalPoint s{80.0, 0.3, 0.1};
  Eigen::Matrix3d r;
  r.col(0) = spherical_jacobian(s).col(0);
  r.col(1) = spherical_jacobian(s).col(1).normalized();
  r.col(2) = spherical_jacobian(s).col(2).normalized();
  const Eigen::Vector3d d(0.01, std::pow(80.0 * std::cos(0.1) * 0.5 * kDeg, 2),
                          std::pow(80.0 * 1.0 * kDeg, 2));
  const Eigen::Matrix3d expected = r * d.asDiagonal() * r.transpose();
  EXPECT_TRUE(measurement_covariance(s, noise).isApprox(expected, 1e-12));
  // Far detections are wide and flat: the largest axis is the elevation one, ~1.4 m at 80 m.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(measurement_covariance(s, noise));
  EXPECT_NEAR(std::sqrt(eig.eigenvalues()(2)), 80.0 * kDeg, 1e-9);
  EXPECT_NEAR(std::sqrt(eig.eigenvalues()(0)), 0.1, 1e-9);
}

// The analytic covariance against the sample covariance of detections whose (r, a, e) carry the
// stated Gaussian noise. The model is first order: everywhere the covariance matches in relative
// (Frobenius) terms; near the sensor it matches in every axis (whitened check). Far away the
// arc's curvature adds ~ r^2 (sigma_a^4 + sigma_e^4) / 2 to the thin range axis (documented in
// measurement_model.h), so the whitened check is only made where that term is negligible.
TEST(RadarModel, CovarianceMatchesMonteCarlo) {
  const RadarNoise noise = RadarNoise::from_degrees(0.15, 1.0, 1.5);
  Rng rng(3);
  for (const SphericalPoint s : {SphericalPoint{5.0, 0.2, -0.05}, SphericalPoint{60.0, -0.7, 0.2},
                                 SphericalPoint{140.0, 1.0, 0.0}}) {
    const int samples = 200000;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
    for (int k = 0; k < samples; ++k) {
      const SphericalPoint noisy{s.range + noise.sigma_range_m * rng.normal(),
                                 s.azimuth + noise.sigma_azimuth_rad * rng.normal(),
                                 s.elevation + noise.sigma_elevation_rad * rng.normal()};
      const Eigen::Vector3d p = spherical_to_cartesian(noisy);
      mean += p;
      second += p * p.transpose();
    }
    mean /= samples;
    const Eigen::Matrix3d sample = second / samples - mean * mean.transpose();
    const Eigen::Matrix3d analytic = measurement_covariance(s, noise);
    EXPECT_LT((sample - analytic).norm() / analytic.norm(), 0.02) << "range " << s.range;
    if (s.range <= 5.0) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(analytic);
      const Eigen::Matrix3d w = eig.operatorInverseSqrt();
      EXPECT_LT((w * sample * w - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 0.02);
    }
  }
}

TEST(RadarModel, StaticPointDoppler) {
  const Eigen::Vector3d v(10.0, 0.0, 0.0);  // driving forward at 10 m/s
  EXPECT_DOUBLE_EQ(static_point_doppler({50.0, 0.0, 0.0}, v), -10.0);  // approaching ahead
  EXPECT_DOUBLE_EQ(static_point_doppler({-20.0, 0.0, 0.0}, v), 10.0);  // receding behind
  EXPECT_NEAR(static_point_doppler({0.0, 30.0, 0.0}, v), 0.0, 1e-15);  // abeam
  EXPECT_NEAR(static_point_doppler({30.0, 30.0, 0.0}, v), -10.0 / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(static_point_doppler(Eigen::Vector3d::Zero(), v), 0.0);
}

TEST(RadarModel, NoiseValidation) {
  EXPECT_TRUE(RadarNoise{}.validate().ok());
  EXPECT_FALSE((RadarNoise{-0.1, 0.01, 0.01}).validate().ok());
  const RadarNoise bad{0.1, std::nan(""), 0.01};
  EXPECT_NE(bad.validate().message().find("sigma_azimuth"), std::string::npos);
}

}  // namespace
}  // namespace concord::radar
