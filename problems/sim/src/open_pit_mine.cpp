#include "concord/sim/open_pit_mine.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "concord/core/random.h"

namespace concord::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kRampHalfWidth = 8.0;  // m: a two-lane haul road
constexpr double kNoiseCell = 2.0;      // m: grid of the roughness noise

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Angle of `theta` after `start`, in [0, 2 pi).
double angle_after(double theta, double start) {
  double d = std::fmod(theta - start, 2.0 * kPi);
  return d < 0.0 ? d + 2.0 * kPi : d;
}

std::optional<double> intersect_sphere(const Sphere& s, const Eigen::Vector3d& o,
                                       const Eigen::Vector3d& d) {
  const Eigen::Vector3d oc = o - s.center;
  const double b = oc.dot(d);
  const double c = oc.squaredNorm() - s.radius * s.radius;
  const double disc = b * b - c;
  if (disc < 0.0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (t < 0.0) return std::nullopt;
  return t;
}

// Slab test in the box frame; returns distance and the hit face's normal (world frame).
std::optional<std::pair<double, Eigen::Vector3d>> intersect_box(const Box& box,
                                                                const Eigen::Vector3d& o,
                                                                const Eigen::Vector3d& d) {
  const double c = std::cos(box.yaw), s = std::sin(box.yaw);
  const Eigen::Vector3d rel = o - box.center;
  const Eigen::Vector3d lo(c * rel.x() + s * rel.y(), -s * rel.x() + c * rel.y(), rel.z());
  const Eigen::Vector3d ld(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  double t_near = -1e300, t_far = 1e300;
  int axis = -1;
  double sign = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(ld[k]) < 1e-12) {
      if (std::abs(lo[k]) > box.half_extent[k]) return std::nullopt;
      continue;
    }
    double t1 = (-box.half_extent[k] - lo[k]) / ld[k];
    double t2 = (box.half_extent[k] - lo[k]) / ld[k];
    double face_sign = -1.0;
    if (t1 > t2) {
      std::swap(t1, t2);
      face_sign = 1.0;
    }
    if (t1 > t_near) {
      t_near = t1;
      axis = k;
      sign = face_sign;
    }
    t_far = std::min(t_far, t2);
    if (t_near > t_far) return std::nullopt;
  }
  if (axis < 0 || t_near < 0.0) return std::nullopt;
  Eigen::Vector3d local_normal = Eigen::Vector3d::Zero();
  local_normal[axis] = sign;
  const Eigen::Vector3d normal(c * local_normal.x() - s * local_normal.y(),
                               s * local_normal.x() + c * local_normal.y(), local_normal.z());
  return std::pair{t_near, normal};
}

}  // namespace

OpenPitMine::OpenPitMine(const MineParams& params, const TrajectoryParams& trajectory,
                         std::uint64_t seed)
    : params_(params), trajectory_(trajectory) {
  run_ = params_.bench_height_m / std::tan(params_.wall_angle_deg * kDeg);
  first_level_ = std::max(0, params_.benches - 2);
  Rng rng(splitmix(seed ^ 0x4D494E45ULL));  // "MINE"
  noise_seed_ = rng.next_u64();
  for (int k = 2; k <= 5; ++k) {
    wave_amplitude_.push_back(params_.rim_waviness_m * rng.uniform(0.3, 1.0) / (k - 1));
    wave_phase_.push_back(rng.uniform(0.0, 2.0 * kPi));
  }
  // Objects sit on the berms of the driven levels and on the floor, off the road's middle.
  const int lowest = params_.benches;
  auto place = [&](double min_offset) {
    const int level = first_level_ + static_cast<int>(rng.below(lowest - first_level_ + 1));
    const double theta = rng.uniform(0.0, 2.0 * kPi);
    double profile;
    if (level == lowest) {
      profile = rng.uniform(0.0, floor_radius() - 3.0);
      if (std::abs(profile - berm_middle_radius(lowest)) < min_offset) {
        profile = berm_middle_radius(lowest) - min_offset - 2.0;
      }
    } else {
      const double side = rng.uniform() < 0.5 ? -1.0 : 1.0;
      profile = berm_middle_radius(level) +
                side * rng.uniform(min_offset, 0.5 * params_.berm_width_m - 1.0);
    }
    const double rho = std::max(0.0, profile - waviness(theta));
    return Eigen::Vector2d(rho * std::cos(theta), rho * std::sin(theta));
  };
  for (int i = 0; i < params_.boulders; ++i) {
    const Eigen::Vector2d xy = place(4.0);
    const double r = rng.uniform(0.5, 1.5);
    boulders_.push_back({Eigen::Vector3d(xy.x(), xy.y(), height(xy.x(), xy.y()) + 0.7 * r), r});
  }
  for (int i = 0; i < params_.machines; ++i) {
    const Eigen::Vector2d xy = place(std::min(7.0, 0.5 * params_.berm_width_m - 6.0));
    const Eigen::Vector3d half(rng.uniform(3.0, 6.0), rng.uniform(2.0, 3.0), rng.uniform(2.0, 3.0));
    machines_.push_back({Eigen::Vector3d(xy.x(), xy.y(), height(xy.x(), xy.y()) + half.z()), half,
                         rng.uniform(0.0, kPi)});
  }
}

double OpenPitMine::waviness(double theta) const {
  double w = 0.0;
  for (std::size_t k = 0; k < wave_amplitude_.size(); ++k) {
    w += wave_amplitude_[k] * std::sin(static_cast<double>(k + 2) * theta + wave_phase_[k]);
  }
  return w;
}

double OpenPitMine::floor_radius() const {
  return params_.top_radius_m - params_.benches * (run_ + params_.berm_width_m) +
         params_.berm_width_m;
}

double OpenPitMine::berm_middle_radius(int level) const {
  if (level <= 0) return params_.top_radius_m + 0.5 * params_.berm_width_m;
  if (level >= params_.benches) return floor_radius() - 0.5 * params_.berm_width_m;
  // Berm `level` lies inside wall level-1: from crest_{level-1} - run inwards for berm_width.
  const double crest = params_.top_radius_m - (level - 1) * (run_ + params_.berm_width_m);
  return crest - run_ - 0.5 * params_.berm_width_m;
}

double OpenPitMine::ramp_span() const { return params_.ramp_angle_deg * kDeg; }

double OpenPitMine::ramp_start_angle(int level) const {
  const int k = level - first_level_;
  return trajectory_.start_angle_deg * kDeg + (k + 1) * trajectory_.berm_arc_deg * kDeg +
         k * ramp_span();
}

double OpenPitMine::profile_height(double profile_radius) const {
  const double h = params_.bench_height_m;
  double crest = params_.top_radius_m;
  for (int i = 0; i < params_.benches; ++i) {
    if (profile_radius >= crest) return -i * h;
    if (profile_radius >= crest - run_) return -i * h - h * (crest - profile_radius) / run_;
    crest -= run_ + params_.berm_width_m;
  }
  return -params_.benches * h;
}

double OpenPitMine::roughness(double x, double y) const {
  if (params_.surface_roughness_m <= 0.0) return 0.0;
  const double gx = x / kNoiseCell, gy = y / kNoiseCell;
  const double fx = std::floor(gx), fy = std::floor(gy);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  auto corner = [&](std::int64_t a, std::int64_t b) {
    const std::uint64_t hash =
        splitmix(noise_seed_ ^ splitmix(static_cast<std::uint64_t>(a) * 0x100000001B3ULL +
                                        static_cast<std::uint64_t>(b)));
    return static_cast<double>(hash >> 11) * 0x1.0p-53 * 2.0 - 1.0;
  };
  const double tx = gx - fx, ty = gy - fy;
  const double v = (1 - tx) * (1 - ty) * corner(ix, iy) + tx * (1 - ty) * corner(ix + 1, iy) +
                   (1 - tx) * ty * corner(ix, iy + 1) + tx * ty * corner(ix + 1, iy + 1);
  return params_.surface_roughness_m * v;
}

double OpenPitMine::height(double x, double y) const {
  const double rho = std::hypot(x, y);
  const double theta = std::atan2(y, x);
  const double profile = rho + waviness(theta);
  double z = profile_height(profile);
  for (int level = first_level_; level < params_.benches; ++level) {
    const double s = angle_after(theta, ramp_start_angle(level)) / ramp_span();
    if (s > 1.0) continue;
    const double road = berm_middle_radius(level) +
                        s * (berm_middle_radius(level + 1) - berm_middle_radius(level));
    if (std::abs(profile - road) < kRampHalfWidth) {
      z = level_height(level) + s * (level_height(level + 1) - level_height(level));
      break;
    }
  }
  return z + roughness(x, y);
}

Eigen::Vector3d OpenPitMine::normal(double x, double y) const {
  const double h = 0.25;
  const double dzdx = (height(x + h, y) - height(x - h, y)) / (2 * h);
  const double dzdy = (height(x, y + h) - height(x, y - h)) / (2 * h);
  return Eigen::Vector3d(-dzdx, -dzdy, 1.0).normalized();
}

std::optional<RayHit> OpenPitMine::cast(const Eigen::Vector3d& origin,
                                        const Eigen::Vector3d& direction, double t_min,
                                        double t_max, const std::vector<Box>& trucks) const {
  std::optional<RayHit> best;
  auto consider = [&](double t, const Eigen::Vector3d& normal, SurfaceKind kind, int object) {
    if (t < t_min || t > t_max || (best && t >= best->distance)) return;
    best = RayHit{t, origin + t * direction, normal, kind, object};
  };
  for (std::size_t i = 0; i < boulders_.size(); ++i) {
    if (const std::optional<double> t = intersect_sphere(boulders_[i], origin, direction)) {
      const Eigen::Vector3d p = origin + *t * direction;
      consider(*t, (p - boulders_[i].center).normalized(), SurfaceKind::kBoulder,
               static_cast<int>(i));
    }
  }
  for (std::size_t i = 0; i < machines_.size(); ++i) {
    if (const auto hit = intersect_box(machines_[i], origin, direction)) {
      consider(hit->first, hit->second, SurfaceKind::kMachine, static_cast<int>(i));
    }
  }
  for (std::size_t i = 0; i < trucks.size(); ++i) {
    if (const auto hit = intersect_box(trucks[i], origin, direction)) {
      consider(hit->first, hit->second, SurfaceKind::kTruck, static_cast<int>(i));
    }
  }
  // Heightfield march: the step is a fraction of the ray's height above the ground (walls are
  // at most ~2.2 m/m steep), so no crossing is skipped; the crossing is then bisected.
  const double limit = best ? best->distance : t_max;
  double t_prev = t_min;
  Eigen::Vector3d p = origin + t_min * direction;
  double gap = p.z() - height(p.x(), p.y());
  if (gap <= 0.0) return best;  // starts below ground: nothing sensible to see
  double t = t_min;
  while (t < limit) {
    const double step = std::max(0.25, gap / 2.5);
    t_prev = t;
    t = std::min(limit, t + step);
    p = origin + t * direction;
    gap = p.z() - height(p.x(), p.y());
    if (gap <= 0.0) {
      double lo = t_prev, hi = t;
      for (int k = 0; k < 16; ++k) {
        const double mid = 0.5 * (lo + hi);
        const Eigen::Vector3d q = origin + mid * direction;
        (q.z() - height(q.x(), q.y()) > 0.0 ? lo : hi) = mid;
      }
      const Eigen::Vector3d hit = origin + hi * direction;
      consider(hi, normal(hit.x(), hit.y()), SurfaceKind::kTerrain, -1);
      break;
    }
    if (t >= limit) break;
  }
  return best;
}

}  // namespace concord::sim
