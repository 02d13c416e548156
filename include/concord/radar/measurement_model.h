// The 4D radar measurement model: spherical <-> Cartesian conversion, the anisotropic
// per-detection covariance that the uncertainty-aware invariant and GICP use, and the Doppler
// (radial velocity) of a static point seen from a moving sensor.
//
// A detection with range r, azimuth alpha and elevation epsilon (radians; sensor frame x forward,
// y left, z up) is  p = r [cos e cos a, cos e sin a, sin e].  With independent noise
// (sigma_r, sigma_a, sigma_e) its first-order covariance is
//   Sigma = J diag(sigma_r^2, sigma_a^2, sigma_e^2) J^T,   J = dp / d(r, a, e),
// equivalently R diag(sigma_r^2, (r cos e sigma_a)^2, (r sigma_e)^2) R^T with R's columns the
// range, azimuth and elevation unit directions: far detections have wide, flat ellipsoids.
// Being first order, it misses the arc's curvature, which adds about
// r^2 (sigma_a^4 + sigma_e^4) / 2 to the (thin) range-axis variance: negligible near the sensor,
// ~25% of sigma_r^2 at 140 m with 1 deg / 1.5 deg angular noise and sigma_r = 0.15 m.
#pragma once

#include <Eigen/Core>

#include "concord/core/result.h"

namespace concord::radar {

struct RadarNoise {
  double sigma_range_m = 0.10;
  double sigma_azimuth_rad = 0.5 * 3.14159265358979323846 / 180.0;    // 0.5 deg
  double sigma_elevation_rad = 1.0 * 3.14159265358979323846 / 180.0;  // 1.0 deg
  static RadarNoise from_degrees(double sigma_range_m, double sigma_azimuth_deg,
                                 double sigma_elevation_deg);
  Status validate() const;  // all finite and >= 0
};

struct SphericalPoint {
  double range = 0.0;      // metres, >= 0
  double azimuth = 0.0;    // radians, (-pi, pi], positive to the left (towards +y)
  double elevation = 0.0;  // radians, [-pi/2, pi/2], positive up
};

Eigen::Vector3d spherical_to_cartesian(const SphericalPoint& s);
// Inverse of spherical_to_cartesian; the origin maps to (0, 0, 0).
SphericalPoint cartesian_to_spherical(const Eigen::Vector3d& p);
// J = dp / d(range, azimuth, elevation), columns in that order.
Eigen::Matrix3d spherical_jacobian(const SphericalPoint& s);
// First-order covariance of the Cartesian detection.
Eigen::Matrix3d measurement_covariance(const SphericalPoint& s, const RadarNoise& noise);
Eigen::Matrix3d measurement_covariance(const Eigen::Vector3d& p, const RadarNoise& noise);

// Radial velocity (Doppler, m/s) that a static point at p (sensor frame) shows to a sensor
// moving with linear velocity v (sensor frame): -(p / |p|) . v. Negative when approaching.
// The sensor's rotation adds nothing: (w x p) is orthogonal to p. Zero at the origin.
double static_point_doppler(const Eigen::Vector3d& p, const Eigen::Vector3d& sensor_velocity);

}  // namespace concord::radar
