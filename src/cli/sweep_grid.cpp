#include "sweep_grid.h"

#include <functional>
#include <sstream>

#include "cli_common.h"
#include "concord/sim/sim_source.h"

namespace concord::cli {
namespace {

struct OdometryKey {
  std::string name, description;
  bool integer;
  std::function<void(radar_gicp::OdometryParams&, double)> apply;
};

const std::vector<OdometryKey>& odometry_keys() {
  using P = radar_gicp::OdometryParams;
  static const std::vector<OdometryKey> keys{
      {"pcm.tau", "chi2(1) threshold of the mahalanobis invariant (--tau)", false,
       [](P& p, double v) { p.gicp.mahalanobis_tau = v; }},
      {"pcm.epsilon", "threshold (m) of the euclidean invariant (--epsilon)", false,
       [](P& p, double v) { p.gicp.euclidean_epsilon_m = v; }},
      {"pcm.association_sigma", "association std (m) of the mahalanobis invariant", false,
       [](P& p, double v) { p.gicp.association_sigma_m = v; }},
      {"gicp.gate", "association gate (m) (--gate)", false,
       [](P& p, double v) { p.gicp.max_correspondence_distance_m = v; }},
      {"gicp.max_iterations", "ICP iterations per scan", true,
       [](P& p, double v) { p.gicp.max_iterations = static_cast<int>(v); }},
      {"odometry.keyframes", "keyframes in the submap", true,
       [](P& p, double v) { p.submap_keyframes = static_cast<int>(v); }},
      {"odometry.keyframe_distance", "travel (m) between keyframes", false,
       [](P& p, double v) { p.keyframe_distance_m = v; }},
      {"odometry.doppler_model_sigma",
       "Doppler prior: per-frame displacement error beyond the velocities' (m, 1 sigma)", false,
       [](P& p, double v) { p.doppler_model_sigma_m = v; }},
      {"odometry.rotation_prior", "1: constant-turn-rate prior on the rotation (--rotation-prior)",
       true, [](P& p, double v) { p.rotation_prior = v != 0.0; }},
      {"odometry.angular_acceleration",
       "rotation prior: unforeseen angular acceleration (rad/s^2, 1 sigma)", false,
       [](P& p, double v) { p.angular_acceleration_radps2 = v; }},
      {"gicp.prediction_gate",
       "chi2(3) bound of the prediction gate, 0 = off (--prediction-gate-chi2; needs both priors)",
       false,
       [](P& p, double v) {
         p.gicp.prediction_gate = v != 0.0;
         if (v != 0.0) p.gicp.prediction_gate_chi2 = v;
       }},
      {"gicp.body_gate",
       "link radius (m) of the body gate, 0 = off (--body-gate-radius; needs the prediction gate)",
       false,
       [](P& p, double v) {
         p.gicp.body_gate = v != 0.0;
         if (v != 0.0) p.gicp.body_gate_radius_m = v;
       }},
      {"odometry.clean_map", "1: keyframes leave out rejected detections (--clean-map)", true,
       [](P& p, double v) { p.clean_map = v != 0.0; }},
      {"pcm.warm_start", "1: keep the last ICP iteration's clique on ties (0: --pcm-fresh-clique)",
       true, [](P& p, double v) { p.gicp.pcm_warm_start = v != 0.0; }},
      {"covariance.nearest_sample",
       "1: in-plane variance of the nearest sample (--in-plane nearest-sample), 0: spread", true,
       [](P& p, double v) {
         p.covariance.in_plane = v != 0.0 ? radar_gicp::InPlaneVariance::kNearestSample
                                          : radar_gicp::InPlaneVariance::kNeighbourhoodSpread;
       }},
      {"covariance.surface_scale", "fixed in-plane variance (m^2), 0 = off (--surface-scale)",
       false, [](P& p, double v) { p.covariance.surface_scale_m2 = v; }},
      {"filter.voxel", "voxel leaf (m) for scans, 0 = off", false,
       [](P& p, double v) { p.filter.voxel_m = v; }},
      {"filter.min_range", "drop detections closer than this (m)", false,
       [](P& p, double v) { p.filter.min_range_m = v; }},
  };
  return keys;
}

const OdometryKey* find_odometry_key(const std::string& name) {
  for (const OdometryKey& k : odometry_keys()) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

const std::vector<std::string> kOutlierKinds{"all", "ghosts", "clutter", "moving", "none"};

// The simulator settings that keep only one kind of outlier.
std::vector<std::pair<std::string, std::string>> outlier_settings(const std::string& kind) {
  const bool clutter = kind == "all" || kind == "clutter";
  const bool ghosts = kind == "all" || kind == "ghosts";
  const bool moving = kind == "all" || kind == "moving";
  std::vector<std::pair<std::string, std::string>> out;
  if (!clutter) out.emplace_back("radar.clutter_rate", "0");
  if (!ghosts) out.emplace_back("radar.ghost_rate", "0");
  if (!moving) out.emplace_back("radar.trucks", "0");
  return out;
}

}  // namespace

std::string file_safe(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '-' || c == '_';
    out += ok ? c : '_';
  }
  return out;
}

std::string describe_grid_keys() {
  std::string out =
      "  sim.<name>            any simulator parameter (concord simulate --list)\n"
      "  outliers              all,ghosts,clutter,moving,none: keep one kind of outlier\n";
  for (const OdometryKey& k : odometry_keys()) {
    out += "  " + k.name + std::string(k.name.size() < 22 ? 22 - k.name.size() : 1, ' ') +
           k.description + "\n";
  }
  return out;
}

Result<GridAxis> parse_grid_axis(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    return invalid_argument("--grid '" + text + "': expected KEY=V1,V2,...");
  }
  GridAxis axis{text.substr(0, eq), {}};
  std::istringstream values(text.substr(eq + 1));
  std::string value;
  while (std::getline(values, value, ',')) {
    if (value.empty()) return invalid_argument("--grid '" + text + "': empty value");
    axis.values.push_back(value);
  }
  for (std::size_t i = 0; i < axis.values.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (axis.values[i] == axis.values[j]) {
        return invalid_argument("--grid '" + text + "': value '" + axis.values[i] + "' twice");
      }
    }
  }
  if (axis.key == "outliers") {
    for (const std::string& v : axis.values) {
      if (std::find(kOutlierKinds.begin(), kOutlierKinds.end(), v) == kOutlierKinds.end()) {
        return invalid_argument("--grid outliers: unknown kind '" + v +
                                "' (valid: all, ghosts, clutter, moving, none)");
      }
    }
    return axis;
  }
  if (axis.key.rfind("sim.", 0) == 0) {
    if (axis.key == "sim.seed") {
      return invalid_argument("--grid sim.seed: seeds come from --seed and --repeat");
    }
    for (const std::string& v : axis.values) {
      sim::SimParams probe;
      if (Status s = probe.set(axis.key.substr(4), v); !s.ok()) {
        return invalid_argument("--grid " + axis.key + ": " + s.message());
      }
    }
    return axis;
  }
  const OdometryKey* key = find_odometry_key(axis.key);
  if (!key) {
    std::string valid = "sim.<name>, outliers";
    for (const OdometryKey& k : odometry_keys()) valid += ", " + k.name;
    return invalid_argument("--grid: unknown key '" + axis.key + "' (valid: " + valid +
                            "; see concord sweep --help)");
  }
  for (const std::string& v : axis.values) {
    double number = 0.0;
    if (!parse_number(v, &number) || (key->integer && number != static_cast<int>(number))) {
      return invalid_argument("--grid " + axis.key + ": '" + v + "' is not " +
                              (key->integer ? "an integer" : "a number"));
    }
  }
  return axis;
}

std::string Setting::label() const {
  if (values.empty()) return "default";
  std::string out;
  for (const auto& [key, value] : values) out += (out.empty() ? "" : " ") + key + "=" + value;
  return out;
}

std::string Setting::file_id() const {
  if (values.empty()) return "default";
  std::string out;
  for (const auto& [key, value] : values)
    out += (out.empty() ? "" : "__") + file_safe(key + "-" + value);
  return out;
}

std::vector<Setting> expand_grid(const std::vector<GridAxis>& axes) {
  std::vector<Setting> settings{Setting{}};
  for (const GridAxis& axis : axes) {
    std::vector<Setting> next;
    for (const Setting& s : settings) {
      for (const std::string& v : axis.values) {
        Setting t = s;
        t.values.emplace_back(axis.key, v);
        next.push_back(std::move(t));
      }
    }
    settings = std::move(next);
  }
  return settings;
}

Result<std::string> setting_sequence(const std::string& sequence, const Setting& setting) {
  std::vector<std::pair<std::string, std::string>> sim_values;
  for (const auto& [key, value] : setting.values) {
    if (key == "outliers") {
      for (const auto& kv : outlier_settings(value)) sim_values.push_back(kv);
    } else if (key.rfind("sim.", 0) == 0) {
      sim_values.emplace_back(key.substr(4), value);
    }
  }
  if (sim_values.empty()) return sequence;
  if (!sim::is_sim_source(sequence)) {
    return invalid_argument("setting '" + setting.label() + "' changes the simulator, but '" +
                            sequence + "' is not a sim: sequence");
  }
  std::string text = sequence;
  for (const auto& [key, value] : sim_values) {
    text += (text.find('?') == std::string::npos ? "?" : "&") + key + "=" + value;
  }
  Result<sim::SimParams> parsed = sim::parse_sim_source(text);
  if (!parsed.ok()) {
    return invalid_argument("setting '" + setting.label() + "': " + parsed.status().message());
  }
  return text;
}

Result<radar_gicp::OdometryParams> setting_params(const radar_gicp::OdometryParams& base,
                                                  const Setting& setting) {
  radar_gicp::OdometryParams params = base;
  for (const auto& [key, value] : setting.values) {
    const OdometryKey* k = find_odometry_key(key);
    if (!k) continue;  // a simulator key
    double number = 0.0;
    if (!parse_number(value, &number)) {
      return invalid_argument("setting '" + setting.label() + "': '" + value + "' is not a number");
    }
    k->apply(params, number);
  }
  if (Status s = params.validate(); !s.ok()) {
    return invalid_argument("setting '" + setting.label() + "': " + s.message());
  }
  return params;
}

}  // namespace concord::cli
