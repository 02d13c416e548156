#include "concord/sim/radar_simulator.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "concord/radar/measurement_model.h"

namespace concord::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct TrueDetection {
  Eigen::Vector3d point_world;
  Eigen::Vector3d normal_world;
  Eigen::Vector3d target_velocity_world;
  io::DetectionLabel label;
  bool is_object;
};

}  // namespace

int poisson(Rng& rng, double mean) {
  if (mean <= 0.0) return 0;
  if (mean > 30.0) return std::max(0, static_cast<int>(std::lround(rng.normal(mean, std::sqrt(mean)))));
  const double limit = std::exp(-mean);
  int k = 0;
  double product = rng.uniform();
  while (product > limit) {
    ++k;
    product *= rng.uniform();
  }
  return k;
}

SimulatedScan simulate_scan(const OpenPitMine& mine, const SensorState& sensor,
                            const std::vector<MovingBox>& trucks, const RadarParams& radar,
                            Rng& rng) {
  const Eigen::Matrix3d R = sensor.T_world_sensor.linear();
  const Eigen::Vector3d origin = sensor.T_world_sensor.translation();
  const Eigen::Vector3d v_sensor = R.transpose() * sensor.velocity_world;
  std::vector<Box> boxes;
  for (const MovingBox& t : trucks) boxes.push_back(t.box);

  // 1. Ray grid -> true detections.
  std::vector<TrueDetection> detections;
  const double half_az = 0.5 * radar.fov_azimuth_deg, half_el = 0.5 * radar.fov_elevation_deg;
  for (double el = -half_el; el <= half_el + 1e-9; el += radar.elevation_resolution_deg) {
    for (double az = -half_az; az <= half_az + 1e-9; az += radar.azimuth_resolution_deg) {
      const Eigen::Vector3d dir = R * radar::spherical_to_cartesian({1.0, az * kDeg, el * kDeg});
      const std::optional<RayHit> hit =
          mine.cast(origin, dir, radar.min_range_m, radar.max_range_m, boxes);
      if (!hit) continue;
      const bool object = hit->kind != SurfaceKind::kTerrain;
      const double incidence = std::abs(hit->normal.dot(dir));
      const double range_fraction = hit->distance / radar.max_range_m;
      const double p = std::min(1.0, radar.detection_probability * std::sqrt(incidence) *
                                         (1.0 - 0.5 * range_fraction * range_fraction) *
                                         (object ? 2.5 : 1.0));
      if (rng.uniform() >= p) continue;
      TrueDetection d{hit->point, hit->normal, Eigen::Vector3d::Zero(), io::DetectionLabel::kStatic,
                      object};
      if (hit->kind == SurfaceKind::kTruck) {
        d.label = io::DetectionLabel::kDynamic;
        d.target_velocity_world = trucks[static_cast<std::size_t>(hit->object)].velocity_world;
      }
      detections.push_back(d);
    }
  }

  // 2. Ghosts: static detections mirrored in up to two wall planes.
  std::vector<std::size_t> static_index, wall_index;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    if (detections[i].label != io::DetectionLabel::kStatic) continue;
    static_index.push_back(i);
    if (!detections[i].is_object && std::abs(detections[i].normal_world.z()) < 0.6) {
      wall_index.push_back(i);
    }
  }
  const radar::RadarNoise noise = radar::RadarNoise::from_degrees(
      radar.sigma_range_m, radar.sigma_azimuth_deg, radar.sigma_elevation_deg);
  auto in_view = [&](const Eigen::Vector3d& q) {
    const radar::SphericalPoint s = radar::cartesian_to_spherical(q);
    return s.range >= radar.min_range_m && s.range <= radar.max_range_m &&
           std::abs(s.azimuth) <= half_az * kDeg && std::abs(s.elevation) <= half_el * kDeg;
  };
  const int ghosts = static_index.empty() || wall_index.empty()
                         ? 0
                         : poisson(rng, radar.ghost_rate * static_cast<double>(static_index.size()));
  std::vector<std::size_t> mirrors;
  for (int m = 0; m < 2 && !wall_index.empty(); ++m) {
    mirrors.push_back(wall_index[rng.below(wall_index.size())]);
  }
  std::vector<TrueDetection> ghost_points;
  for (int g = 0; g < ghosts; ++g) {
    for (int attempt = 0; attempt < 8; ++attempt) {
      const TrueDetection& mirror = detections[mirrors[rng.below(mirrors.size())]];
      const TrueDetection& target = detections[static_index[rng.below(static_index.size())]];
      Eigen::Vector3d n = mirror.normal_world;
      n.z() = 0.0;  // walls are treated as vertical mirrors
      if (n.norm() < 1e-6) continue;
      n.normalize();
      const Eigen::Vector3d p = target.point_world;
      const Eigen::Vector3d image = p - 2.0 * (p - mirror.point_world).dot(n) * n;
      if (!in_view(R.transpose() * (image - origin))) continue;
      ghost_points.push_back({image, n, Eigen::Vector3d::Zero(), io::DetectionLabel::kGhost, false});
      break;
    }
  }
  detections.insert(detections.end(), ghost_points.begin(), ghost_points.end());

  // 3. Measurement: noise in (r, a, e), Doppler, intensity.
  SimulatedScan scan;
  const std::size_t true_count = detections.size() - ghost_points.size();
  for (const TrueDetection& d : detections) {
    const Eigen::Vector3d q = R.transpose() * (d.point_world - origin);
    radar::SphericalPoint s = radar::cartesian_to_spherical(q);
    const double range = s.range;
    s.range += noise.sigma_range_m * rng.normal();
    s.azimuth += noise.sigma_azimuth_rad * rng.normal();
    s.elevation += noise.sigma_elevation_rad * rng.normal();
    const Eigen::Vector3d measured = radar::spherical_to_cartesian(s);
    const Eigen::Vector3d u = q / range;
    const Eigen::Vector3d v_target = R.transpose() * d.target_velocity_world;
    const double doppler = u.dot(v_target - v_sensor) + radar.sigma_doppler_mps * rng.normal();
    const double incidence = std::abs(d.normal_world.dot((d.point_world - origin) / range));
    const double intensity = 30.0 + 10.0 * incidence - 20.0 * std::log10(std::max(1.0, range) / 10.0) +
                             (d.is_object ? 8.0 : 0.0) + 2.0 * rng.normal();
    scan.cloud.points.push_back(measured);
    scan.cloud.doppler.push_back(static_cast<float>(doppler));
    scan.cloud.intensity.push_back(static_cast<float>(intensity));
    scan.labels.push_back(d.label);
  }

  // 4. Clutter.
  const int clutter = poisson(rng, radar.clutter_rate * static_cast<double>(true_count));
  const double speed = v_sensor.norm();
  for (int c = 0; c < clutter; ++c) {
    const radar::SphericalPoint s{rng.uniform(radar.min_range_m, radar.max_range_m),
                                  rng.uniform(-half_az, half_az) * kDeg,
                                  rng.uniform(-half_el, half_el) * kDeg};
    scan.cloud.points.push_back(radar::spherical_to_cartesian(s));
    scan.cloud.doppler.push_back(static_cast<float>(rng.uniform(-speed - 3.0, speed + 3.0)));
    scan.cloud.intensity.push_back(static_cast<float>(15.0 + 5.0 * rng.normal()));
    scan.labels.push_back(io::DetectionLabel::kClutter);
  }

  // 5. Seeded shuffle, so the order of detections says nothing about their labels.
  for (std::size_t i = scan.labels.size(); i > 1; --i) {
    const std::size_t j = rng.below(i);
    std::swap(scan.cloud.points[i - 1], scan.cloud.points[j]);
    std::swap(scan.cloud.doppler[i - 1], scan.cloud.doppler[j]);
    std::swap(scan.cloud.intensity[i - 1], scan.cloud.intensity[j]);
    std::swap(scan.labels[i - 1], scan.labels[j]);
  }
  return scan;
}

}  // namespace concord::sim
