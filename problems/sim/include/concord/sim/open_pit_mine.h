// OpenPitMine: the procedural world of the simulator — a terraced pit (walls and flat berms,
// radially wavy, with small-scale roughness), ramps descending from berm to berm, boulders and
// parked machinery, and the ray caster the radar model uses.
//
// Geometry: levels 0 (the rim, z = 0) .. B (the floor, z = -B * bench_height). Seen from the
// pit centre, a point's "profile radius" is rho' = rho + waviness(theta); wall i drops from
// level i to i+1 between rho' = crest_i and crest_i - run (run = height / tan(wall angle)),
// then berm i+1 is flat for berm_width. Ramp i joins the middle of berm i to the middle of
// berm i+1 over ramp_angle degrees of theta, as a road 16 m wide whose height falls linearly.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "concord/sim/sim_params.h"

namespace concord::sim {

enum class SurfaceKind { kTerrain, kBoulder, kMachine, kTruck };

struct RayHit {
  double distance = 0.0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  SurfaceKind kind = SurfaceKind::kTerrain;
  int object = -1;  // index of the box/sphere hit, -1 for terrain
};

struct Sphere {
  Eigen::Vector3d center;
  double radius;
};

// An oriented box standing on the ground (yaw only).
struct Box {
  Eigen::Vector3d center;
  Eigen::Vector3d half_extent;
  double yaw;
};

class OpenPitMine {
 public:
  OpenPitMine(const MineParams& params, const TrajectoryParams& trajectory, std::uint64_t seed);

  // Ground height at (x, y) including ramps and roughness.
  double height(double x, double y) const;
  // Upward unit normal of the ground, by central differences of height().
  Eigen::Vector3d normal(double x, double y) const;

  int levels() const { return params_.benches; }
  double level_height(int level) const { return -level * params_.bench_height_m; }
  // Profile radius of the middle of berm `level` (level = benches: a ring on the floor).
  double berm_middle_radius(int level) const;
  double floor_radius() const;
  // Radial undulation at angle theta (the profile radius is rho + waviness).
  double waviness(double theta) const;
  // Ramp from `level` to level + 1 starts at this angle (radians) and spans ramp_angle.
  double ramp_start_angle(int level) const;
  double ramp_span() const;
  int first_level() const { return first_level_; }

  const std::vector<Sphere>& boulders() const { return boulders_; }
  const std::vector<Box>& machines() const { return machines_; }

  // First intersection of the ray origin + t * direction (unit), t in [t_min, t_max], with the
  // ground, boulders, machines and the given extra boxes (moving trucks).
  std::optional<RayHit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             double t_min, double t_max, const std::vector<Box>& trucks) const;

 private:
  double profile_height(double profile_radius) const;
  double roughness(double x, double y) const;

  MineParams params_;
  TrajectoryParams trajectory_;
  int first_level_ = 0;
  double run_ = 0.0;
  std::vector<double> wave_amplitude_, wave_phase_;
  std::uint64_t noise_seed_ = 0;
  std::vector<Sphere> boulders_;
  std::vector<Box> machines_;
};

}  // namespace concord::sim
