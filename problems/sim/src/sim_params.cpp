#include "concord/sim/sim_params.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <variant>

#include "concord/io/flat_yaml.h"
#include "concord/io/json.h"

namespace concord::sim {
namespace {

struct Entry {
  std::string name;
  std::variant<double*, int*, std::uint64_t*> field;
  std::string description;
};

// The one table of named parameters: set(), describe_sim_params() and scenario files use it.
std::vector<Entry> table(SimParams& p) {
  MineParams& m = p.mine;
  TrajectoryParams& t = p.trajectory;
  RadarParams& r = p.radar;
  return {
      {"seed", &p.seed, "random seed; the same seed gives a byte-identical sequence"},
      {"frames", &p.frames, "number of scans"},
      {"rate_hz", &p.rate_hz, "scan rate"},
      {"mine.top_radius_m", &m.top_radius_m, "pit rim radius (m)"},
      {"mine.benches", &m.benches, "terraces from rim to floor"},
      {"mine.bench_height_m", &m.bench_height_m, "height of each wall (m)"},
      {"mine.berm_width_m", &m.berm_width_m, "width of the flat berms (m)"},
      {"mine.wall_angle_deg", &m.wall_angle_deg, "steepness of the wall faces (deg)"},
      {"mine.rim_waviness_m", &m.rim_waviness_m, "radial undulation of the walls (m)"},
      {"mine.surface_roughness_m", &m.surface_roughness_m, "small-scale surface height noise (m)"},
      {"mine.ramp_angle_deg", &m.ramp_angle_deg, "angular length of each ramp (deg)"},
      {"mine.boulders", &m.boulders, "number of boulders (1-3 m)"},
      {"mine.machines", &m.machines, "number of parked machines"},
      {"trajectory.speed_mps", &t.speed_mps, "vehicle speed (m/s)"},
      {"trajectory.sensor_height_m", &t.sensor_height_m, "radar height above the road (m)"},
      {"trajectory.start_angle_deg", &t.start_angle_deg, "start position on the rim berm (deg)"},
      {"trajectory.berm_arc_deg", &t.berm_arc_deg, "arc driven on each berm (deg)"},
      {"trajectory.floor_straight_m", &t.floor_straight_m, "straight drive on the pit floor (m)"},
      {"radar.fov_azimuth_deg", &r.fov_azimuth_deg, "horizontal field of view (deg)"},
      {"radar.fov_elevation_deg", &r.fov_elevation_deg, "vertical field of view (deg)"},
      {"radar.max_range_m", &r.max_range_m, "maximum range (m)"},
      {"radar.min_range_m", &r.min_range_m, "minimum range (m)"},
      {"radar.azimuth_resolution_deg", &r.azimuth_resolution_deg, "azimuth ray spacing (deg)"},
      {"radar.elevation_resolution_deg", &r.elevation_resolution_deg,
       "elevation ray spacing (deg)"},
      {"radar.sigma_range_m", &r.sigma_range_m, "range noise (m, 1 sigma)"},
      {"radar.sigma_azimuth_deg", &r.sigma_azimuth_deg, "azimuth noise (deg, 1 sigma)"},
      {"radar.sigma_elevation_deg", &r.sigma_elevation_deg, "elevation noise (deg, 1 sigma)"},
      {"radar.sigma_doppler_mps", &r.sigma_doppler_mps, "Doppler noise (m/s, 1 sigma)"},
      {"radar.detection_probability", &r.detection_probability,
       "probability that a ray hit is detected, before range/incidence falloff"},
      {"radar.clutter_rate", &r.clutter_rate, "clutter detections per true detection"},
      {"radar.ghost_rate", &r.ghost_rate, "multipath ghosts per static detection"},
      {"radar.trucks", &r.trucks, "moving haul trucks"},
      {"radar.truck_speed_mps", &r.truck_speed_mps, "truck speed (m/s)"},
  };
}

template <class T>
bool parse_value(const std::string& text, T& out) {
  const auto r = std::from_chars(text.data(), text.data() + text.size(), out);
  return r.ec == std::errc() && r.ptr == text.data() + text.size();
}

std::string valid_names() {
  SimParams p;
  std::string out;
  for (const Entry& e : table(p)) out += (out.empty() ? "" : ", ") + e.name;
  return out;
}

// Flattens a JSON object's members into dotted names ({"radar": {"a": 1}} -> "radar.a").
void flatten(const io::Json& json, const std::string& prefix,
             std::vector<std::pair<std::string, const io::Json*>>& out) {
  for (const auto& [key, value] : json.as_object()) {
    const std::string name = prefix.empty() ? key : prefix + "." + key;
    if (value.is_object()) {
      flatten(value, name, out);
    } else {
      out.emplace_back(name, &value);
    }
  }
}

}  // namespace

Status SimParams::set(const std::string& name, const std::string& value) {
  for (Entry& e : table(*this)) {
    if (e.name != name) continue;
    const bool ok = std::visit([&](auto* field) { return parse_value(value, *field); }, e.field);
    if (!ok) return invalid_argument("simulator parameter " + name + ": bad value '" + value + "'");
    return ok_status();
  }
  return invalid_argument("unknown simulator parameter '" + name + "' (valid: " + valid_names() +
                          ")");
}

std::vector<SimParamInfo> describe_sim_params() {
  SimParams defaults;
  std::vector<SimParamInfo> out;
  for (const Entry& e : table(defaults)) {
    const std::string value = std::visit(
        [](auto* field) {
          std::ostringstream s;
          s << *field;
          return s.str();
        },
        e.field);
    out.push_back({e.name, value, e.description});
  }
  return out;
}

Status SimParams::validate() const {
  auto positive = [](double v, const char* name) {
    return std::isfinite(v) && v > 0.0 ? ok_status()
                                       : invalid_argument(std::string(name) + " must be > 0");
  };
  auto non_negative = [](double v, const char* name) {
    return std::isfinite(v) && v >= 0.0 ? ok_status()
                                        : invalid_argument(std::string(name) + " must be >= 0");
  };
  for (const Status& s :
       {positive(frames, "frames"), positive(rate_hz, "rate_hz"),
        positive(mine.top_radius_m, "mine.top_radius_m"), positive(mine.benches, "mine.benches"),
        positive(mine.bench_height_m, "mine.bench_height_m"),
        positive(mine.berm_width_m, "mine.berm_width_m"),
        positive(mine.ramp_angle_deg, "mine.ramp_angle_deg"),
        non_negative(mine.rim_waviness_m, "mine.rim_waviness_m"),
        non_negative(mine.surface_roughness_m, "mine.surface_roughness_m"),
        non_negative(mine.boulders, "mine.boulders"), non_negative(mine.machines, "mine.machines"),
        positive(trajectory.speed_mps, "trajectory.speed_mps"),
        positive(trajectory.sensor_height_m, "trajectory.sensor_height_m"),
        positive(trajectory.berm_arc_deg, "trajectory.berm_arc_deg"),
        non_negative(trajectory.floor_straight_m, "trajectory.floor_straight_m"),
        positive(radar.fov_azimuth_deg, "radar.fov_azimuth_deg"),
        positive(radar.fov_elevation_deg, "radar.fov_elevation_deg"),
        positive(radar.max_range_m, "radar.max_range_m"),
        non_negative(radar.min_range_m, "radar.min_range_m"),
        positive(radar.azimuth_resolution_deg, "radar.azimuth_resolution_deg"),
        positive(radar.elevation_resolution_deg, "radar.elevation_resolution_deg"),
        non_negative(radar.sigma_range_m, "radar.sigma_range_m"),
        non_negative(radar.sigma_azimuth_deg, "radar.sigma_azimuth_deg"),
        non_negative(radar.sigma_elevation_deg, "radar.sigma_elevation_deg"),
        non_negative(radar.sigma_doppler_mps, "radar.sigma_doppler_mps"),
        non_negative(radar.clutter_rate, "radar.clutter_rate"),
        non_negative(radar.ghost_rate, "radar.ghost_rate"), non_negative(radar.trucks, "radar.trucks"),
        non_negative(radar.truck_speed_mps, "radar.truck_speed_mps")}) {
    if (!s.ok()) return s;
  }
  if (!(mine.wall_angle_deg > 5.0 && mine.wall_angle_deg < 89.0)) {
    return invalid_argument("mine.wall_angle_deg must be in (5, 89)");
  }
  if (!(radar.detection_probability > 0.0 && radar.detection_probability <= 1.0)) {
    return invalid_argument("radar.detection_probability must be in (0, 1]");
  }
  if (!(radar.min_range_m < radar.max_range_m)) {
    return invalid_argument("radar.min_range_m must be below radar.max_range_m");
  }
  if (radar.fov_azimuth_deg > 360.0 || radar.fov_elevation_deg > 180.0) {
    return invalid_argument("radar field of view too large");
  }
  const double floor_radius =
      mine.top_radius_m - mine.benches * (mine.berm_width_m +
                                          mine.bench_height_m / std::tan(mine.wall_angle_deg *
                                                                         3.14159265358979 / 180.0));
  if (floor_radius < 20.0) {
    return invalid_argument("the mine's benches do not fit inside mine.top_radius_m (floor radius " +
                            std::to_string(floor_radius) + " m < 20 m)");
  }
  return ok_status();
}

Status apply_scenario_file(const std::string& path, SimParams& params) {
  std::ifstream file(path);
  if (!file) return io_error(path + ": cannot open scenario file");
  std::ostringstream text;
  text << file.rdbuf();
  const std::string content = text.str();
  const std::size_t first = content.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && content[first] == '{') {
    std::string error;
    const std::optional<io::Json> json = io::Json::parse(content, &error);
    if (!json) return invalid_input(path + ": " + error);
    std::vector<std::pair<std::string, const io::Json*>> members;
    flatten(*json, "", members);
    for (const auto& [name, value] : members) {
      std::string literal = value->dump();
      if (value->is_string()) literal = value->as_string();
      if (Status s = params.set(name, literal); !s.ok()) {
        return invalid_input(path + ": " + s.message());
      }
    }
    return ok_status();
  }
  Result<std::map<std::string, io::FlatYamlValue>> yaml = io::parse_flat_yaml(content, path);
  if (!yaml.ok()) return yaml.status();
  for (const auto& [name, value] : *yaml) {
    if (value.is_list) {
      return invalid_input(path + ":" + std::to_string(value.line) + ": " + name +
                           " takes one value");
    }
    if (Status s = params.set(name, value.items[0]); !s.ok()) {
      return invalid_input(path + ":" + std::to_string(value.line) + ": " + s.message());
    }
  }
  return ok_status();
}

}  // namespace concord::sim
