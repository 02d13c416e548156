// SimParams: every knob of the open-pit-mine 4D radar simulator, with its documented default.
//
// Each field is also reachable by a dotted name ("radar.clutter_rate", "mine.bench_height_m",
// ...), so a scenario file (JSON object or the flat YAML of meta.yaml, same names) and
// `concord simulate --set key=value` set the same things, and sweeps can vary any of them.
// `describe_sim_params()` lists names, defaults and meanings (shown by `concord simulate --list`).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "concord/core/result.h"

namespace concord::sim {

struct MineParams {
  double top_radius_m = 320.0;      // pit rim radius
  int benches = 6;                  // number of terraces from rim to floor
  double bench_height_m = 12.0;     // vertical height of each wall
  double berm_width_m = 28.0;       // flat berm between walls (the vehicle drives on these)
  double wall_angle_deg = 65.0;     // steepness of each wall face
  double rim_waviness_m = 6.0;      // amplitude of the walls' low-frequency radial undulation
  double surface_roughness_m = 0.15;  // small-scale height noise of every surface
  double ramp_angle_deg = 40.0;     // angular length of each ramp between two berms
  int boulders = 60;                // 1-3 m rocks scattered on the berms and floor
  int machines = 6;                 // parked machinery (excavators, drills: large boxes)
};

struct TrajectoryParams {
  double speed_mps = 8.0;           // along-path speed
  double sensor_height_m = 2.2;     // radar above the road
  double start_angle_deg = 0.0;     // where on the rim berm the drive starts
  double berm_arc_deg = 30.0;       // arc driven on each berm before the next ramp
  double floor_straight_m = 180.0;  // feature-poor straight drive across the pit floor
};

struct RadarParams {
  double fov_azimuth_deg = 120.0;
  double fov_elevation_deg = 30.0;
  double max_range_m = 150.0;
  double min_range_m = 1.0;
  double azimuth_resolution_deg = 1.0;    // ray spacing
  double elevation_resolution_deg = 2.0;
  double sigma_range_m = 0.10;            // per-detection measurement noise
  double sigma_azimuth_deg = 0.5;
  double sigma_elevation_deg = 1.0;
  double sigma_doppler_mps = 0.05;
  double detection_probability = 0.30;    // per ray hit, before the range/incidence falloff
  double clutter_rate = 0.12;    // clutter detections per true detection (Poisson mean ratio)
  double ghost_rate = 0.08;      // multipath ghosts per static detection
  int trucks = 4;                // moving haul trucks (dynamic objects)
  double truck_speed_mps = 9.0;
};

struct SimParams {
  std::uint64_t seed = 1;
  int frames = 750;              // 75 s at 10 Hz at 8 m/s: a 600 m drive
  double rate_hz = 10.0;
  MineParams mine;
  TrajectoryParams trajectory;
  RadarParams radar;

  Status validate() const;
  // Sets a field by dotted name from text ("radar.clutter_rate", "0.2"); errors list the names.
  Status set(const std::string& name, const std::string& value);
};

struct SimParamInfo {
  std::string name;
  std::string default_value;
  std::string description;
};
std::vector<SimParamInfo> describe_sim_params();

// Applies every member of a JSON object ({"radar": {"clutter_rate": 0.2}, "seed": 3} or the
// flat {"radar.clutter_rate": 0.2}) or flat YAML text (as meta.yaml) to params.
Status apply_scenario_file(const std::string& path, SimParams& params);

}  // namespace concord::sim
