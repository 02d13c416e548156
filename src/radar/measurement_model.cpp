#include "concord/radar/measurement_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace concord::radar {

RadarNoise RadarNoise::from_degrees(double sigma_range_m, double sigma_azimuth_deg,
                                    double sigma_elevation_deg) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  return {sigma_range_m, sigma_azimuth_deg * kDeg, sigma_elevation_deg * kDeg};
}

Status RadarNoise::validate() const {
  for (const auto& [value, name] : {std::pair{sigma_range_m, "sigma_range_m"},
                                    std::pair{sigma_azimuth_rad, "sigma_azimuth"},
                                    std::pair{sigma_elevation_rad, "sigma_elevation"}}) {
    if (!std::isfinite(value) || value < 0.0) {
      return invalid_argument(std::string("radar noise ") + name + " must be finite and >= 0");
    }
  }
  return ok_status();
}

Eigen::Vector3d spherical_to_cartesian(const SphericalPoint& s) {
  const double ce = std::cos(s.elevation);
  return s.range * Eigen::Vector3d(ce * std::cos(s.azimuth), ce * std::sin(s.azimuth),
                                   std::sin(s.elevation));
}

SphericalPoint cartesian_to_spherical(const Eigen::Vector3d& p) {
  const double r = p.norm();
  if (r == 0.0) return {};
  return {r, std::atan2(p.y(), p.x()), std::asin(std::clamp(p.z() / r, -1.0, 1.0))};
}

Eigen::Matrix3d spherical_jacobian(const SphericalPoint& s) {
  const double ca = std::cos(s.azimuth), sa = std::sin(s.azimuth);
  const double ce = std::cos(s.elevation), se = std::sin(s.elevation);
  const double r = s.range;
  Eigen::Matrix3d j;
  j.col(0) << ce * ca, ce * sa, se;
  j.col(1) << -r * ce * sa, r * ce * ca, 0.0;
  j.col(2) << -r * se * ca, -r * se * sa, r * ce;
  return j;
}

Eigen::Matrix3d measurement_covariance(const SphericalPoint& s, const RadarNoise& noise) {
  const Eigen::Matrix3d j = spherical_jacobian(s);
  const Eigen::Vector3d variances(noise.sigma_range_m * noise.sigma_range_m,
                                  noise.sigma_azimuth_rad * noise.sigma_azimuth_rad,
                                  noise.sigma_elevation_rad * noise.sigma_elevation_rad);
  return j * variances.asDiagonal() * j.transpose();
}

Eigen::Matrix3d measurement_covariance(const Eigen::Vector3d& p, const RadarNoise& noise) {
  return measurement_covariance(cartesian_to_spherical(p), noise);
}

double static_point_doppler(const Eigen::Vector3d& p, const Eigen::Vector3d& sensor_velocity) {
  const double r = p.norm();
  if (r == 0.0) return 0.0;
  return -p.dot(sensor_velocity) / r;
}

}  // namespace concord::radar
