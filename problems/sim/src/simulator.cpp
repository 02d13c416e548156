#include "concord/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "concord/sim/drive_path.h"
#include "concord/sim/open_pit_mine.h"
#include "concord/sim/radar_simulator.h"

namespace concord::sim {
namespace {

constexpr double kPi = std::numbers::pi;

std::uint64_t frame_seed(std::uint64_t seed, int frame) {
  std::uint64_t x = seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(frame) + 1;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// A haul truck driving the ego vehicle's route in the opposite direction, in the oncoming lane
// 5 m to the ego's left, so the radar meets it head-on and sees it pass.
struct Truck {
  double s0;  // arc length along the route at t = 0
};

MovingBox truck_at(const DrivePath& path, const Truck& t, double speed, double time) {
  const double s = t.s0 - speed * time;
  const Eigen::Isometry3d frame = path.sensor_pose_at(s, 0.0);
  const Eigen::Vector3d forward = frame.linear().col(0), left = frame.linear().col(1),
                        up = frame.linear().col(2);
  MovingBox box;
  box.box.half_extent = Eigen::Vector3d(4.5, 2.5, 2.2);
  box.box.center = frame.translation() + 5.0 * left + 2.2 * up;
  box.box.yaw = std::atan2(-forward.y(), -forward.x());
  // Parked at the route's start once it gets there.
  box.velocity_world = s > 2.5 ? Eigen::Vector3d(-speed * forward) : Eigen::Vector3d::Zero();
  return box;
}

}  // namespace

io::Json SimStats::to_json(const SimParams& params) const {
  io::Json j = io::Json::object();
  j["frames"] = frames;
  j["detections"] = detections;
  j["detections_per_scan"]["mean"] = frames ? double(detections) / double(frames) : 0.0;
  j["detections_per_scan"]["min"] = min_per_scan;
  j["detections_per_scan"]["max"] = max_per_scan;
  j["labels"]["static"] = static_count;
  j["labels"]["ghost"] = ghost_count;
  j["labels"]["clutter"] = clutter_count;
  j["labels"]["dynamic"] = dynamic_count;
  const double total = std::max<double>(1.0, static_cast<double>(detections));
  j["outlier_ratio"]["ghost"] = ghost_count / total;
  j["outlier_ratio"]["clutter"] = clutter_count / total;
  j["outlier_ratio"]["dynamic"] = dynamic_count / total;
  j["outlier_ratio"]["all"] = (ghost_count + clutter_count + dynamic_count) / total;
  // The rates as configured, measured the way they are defined (per static / true detection).
  j["measured_rates"]["ghost_per_static"] =
      static_count ? double(ghost_count) / double(static_count) : 0.0;
  j["measured_rates"]["clutter_per_true"] =
      static_count + dynamic_count ? double(clutter_count) / double(static_count + dynamic_count)
                                   : 0.0;
  j["configured_rates"]["ghost_per_static"] = params.radar.ghost_rate;
  j["configured_rates"]["clutter_per_true"] = params.radar.clutter_rate;
  j["path_length_m"] = path_length_m;
  return j;
}

Result<SimulatedSequence> simulate_open_pit(const SimParams& params,
                                            const std::function<void(int)>& progress) {
  if (Status s = params.validate(); !s.ok()) return s;
  const OpenPitMine mine(params.mine, params.trajectory, params.seed);
  const DrivePath path = DrivePath::build(mine, params.trajectory);
  Result<std::vector<SensorState>> states =
      drive(path, params.trajectory, params.frames, params.rate_hz);
  if (!states.ok()) return states.status();

  Rng truck_rng(frame_seed(params.seed, -7));
  std::vector<Truck> trucks;
  for (int i = 0; i < params.radar.trucks; ++i) {
    // Spread over the route plus the distance the trucks themselves cover, so they are met
    // at different times of the drive.
    const double span = path.length() + params.radar.truck_speed_mps * params.frames / params.rate_hz;
    trucks.push_back({truck_rng.uniform(0.2, 1.0) * span});
  }

  SimulatedSequence out;
  out.meta.sensor_type = "radar4d";
  out.meta.rate_hz = params.rate_hz;
  out.meta.sigma_range_m = params.radar.sigma_range_m;
  out.meta.sigma_azimuth_deg = params.radar.sigma_azimuth_deg;
  out.meta.sigma_elevation_deg = params.radar.sigma_elevation_deg;
  out.meta.max_range_m = params.radar.max_range_m;
  out.meta.fov_azimuth_deg = params.radar.fov_azimuth_deg;
  out.meta.fov_elevation_deg = params.radar.fov_elevation_deg;
  out.stats.frames = static_cast<std::size_t>(params.frames);
  out.stats.path_length_m =
      params.trajectory.speed_mps * (params.frames - 1) / params.rate_hz;
  out.stats.min_per_scan = SIZE_MAX;
  for (int k = 0; k < params.frames; ++k) {
    const SensorState& state = (*states)[static_cast<std::size_t>(k)];
    std::vector<MovingBox> moving;
    for (const Truck& t : trucks) {
      moving.push_back(truck_at(path, t, params.radar.truck_speed_mps, state.time));
    }
    Rng rng(frame_seed(params.seed, k));
    SimulatedScan scan = simulate_scan(mine, state, moving, params.radar, rng);
    for (const io::DetectionLabel l : scan.labels) {
      switch (l) {
        case io::DetectionLabel::kStatic: ++out.stats.static_count; break;
        case io::DetectionLabel::kGhost: ++out.stats.ghost_count; break;
        case io::DetectionLabel::kClutter: ++out.stats.clutter_count; break;
        case io::DetectionLabel::kDynamic: ++out.stats.dynamic_count; break;
      }
    }
    out.stats.detections += scan.labels.size();
    out.stats.min_per_scan = std::min(out.stats.min_per_scan, scan.labels.size());
    out.stats.max_per_scan = std::max(out.stats.max_per_scan, scan.labels.size());
    out.times.push_back(state.time);
    out.groundtruth.push_back({state.time, state.T_world_sensor});
    out.scans.push_back(std::move(scan.cloud));
    out.labels.push_back(std::move(scan.labels));
    if (progress) progress(k);
  }
  return out;
}

Status write_simulated_sequence(const SimulatedSequence& sequence, const SimParams& params,
                                const std::string& directory) {
  if (Status s = io::write_sequence(directory, sequence.meta, sequence.times, sequence.scans,
                                    sequence.groundtruth, sequence.labels);
      !s.ok()) {
    return s;
  }
  const std::string stats_path = (std::filesystem::path(directory) / "stats.json").string();
  std::ofstream stats(stats_path);
  stats << sequence.stats.to_json(params).dump(2) << "\n";
  if (!stats) return io_error(stats_path + ": write error");
  return ok_status();
}

}  // namespace concord::sim
