#include "odometry_options.h"

#include <CLI/CLI.hpp>

namespace concord::cli {

void add_odometry_options(CLI::App& command, OdometryOptions& o) {
  radar_gicp::OdometryParams& p = o.params;
  command.add_option("--mode", o.mode, "submap (scan-to-submap) | scan (scan-to-scan)")
      ->capture_default_str();
  command.add_flag("--remove-moving", p.filter.remove_moving,
                   "Drop detections whose Doppler disagrees with the ego-velocity");
  command.add_flag("--doppler-prior", p.doppler_prior,
                   "Use the Doppler ego-velocity as a prior on the translation");
  command
      .add_option("--doppler-model-sigma", p.doppler_model_sigma_m,
                  "Doppler prior: per-frame error of the integrated displacement beyond the "
                  "velocities' own (m, 1 sigma per axis)")
      ->capture_default_str();
  command.add_flag("--rotation-prior", p.rotation_prior,
                   "Hold the rotation to the constant-turn-rate prediction where geometry is weak");
  command
      .add_option("--angular-acceleration", p.angular_acceleration_radps2,
                  "Rotation prior: unforeseen angular acceleration (rad/s^2, 1 sigma)")
      ->capture_default_str();
  command.add_flag("--prediction-gate", p.gicp.prediction_gate,
                   "With both priors: keep only matches consistent with the predicted pose");
  command
      .add_option("--prediction-gate-chi2", p.gicp.prediction_gate_chi2,
                  "Prediction gate: chi2(3) bound on a match's residual at the prediction")
      ->capture_default_str();
  command.add_flag("--body-gate", p.gicp.body_gate,
                   "With the prediction gate: hold back whole bodies of matches (source points "
                   "linked within --body-gate-radius) whose mean residual is off the prediction");
  command
      .add_option("--body-gate-radius", p.gicp.body_gate_radius_m,
                  "Body gate: link source points of matches at most this far apart (m)")
      ->capture_default_str();
  command.add_flag("--clean-map", p.clean_map,
                   "Leave the detections the strategy rejected out of the submap keyframes");
  command.add_flag("!--pcm-fresh-clique", p.gicp.pcm_warm_start,
                   "PCM: each ICP iteration picks its clique afresh instead of keeping the last "
                   "one on ties");
  command.add_option("--keyframes", p.submap_keyframes, "Keyframes in the sliding submap")
      ->capture_default_str();
  command.add_option("--keyframe-distance", p.keyframe_distance_m, "Travel (m) between keyframes")
      ->capture_default_str();
  command.add_option("--gate", p.gicp.max_correspondence_distance_m, "Association gate (m)")
      ->capture_default_str();
  command.add_option("--max-iterations", p.gicp.max_iterations, "ICP iterations per scan")
      ->capture_default_str();
  command.add_option("--cost", o.cost, "Per-match cost: gicp | point-to-plane | point-to-point")
      ->capture_default_str();
  command
      .add_option("--epsilon", p.gicp.euclidean_epsilon_m,
                  "Default threshold (m) of the euclidean invariant")
      ->capture_default_str();
  command
      .add_option("--tau", p.gicp.mahalanobis_tau,
                  "Default chi2(1) threshold of the mahalanobis invariant")
      ->capture_default_str();
  command
      .add_option("--association-sigma", p.gicp.association_sigma_m,
                  "Association std (m) added to the mahalanobis invariant's covariances")
      ->capture_default_str();
  command.add_option("--min-range", p.filter.min_range_m, "Drop detections closer than this (m)")
      ->capture_default_str();
  command
      .add_option("--max-range", p.filter.max_range_m, "Drop detections beyond this (m, 0 = off)")
      ->capture_default_str();
  command
      .add_option("--fov-azimuth", p.filter.max_azimuth_deg,
                  "Keep detections with |azimuth| up to this (deg, 180 = all)")
      ->capture_default_str();
  command
      .add_option("--fov-elevation", p.filter.max_elevation_deg,
                  "Keep detections with |elevation| up to this (deg, 90 = all)")
      ->capture_default_str();
  command.add_option("--voxel", p.filter.voxel_m, "Voxel grid leaf for scans (m, 0 = off)")
      ->capture_default_str();
  command
      .add_option("--in-plane", o.in_plane,
                  "In-plane variance of the GICP surface covariances: spread (the neighbourhood's) "
                  "| nearest-sample (2k/(k-1)^2 of it: the offset to the nearest sample)")
      ->capture_default_str();
  command
      .add_option("--surface-scale", p.covariance.surface_scale_m2,
                  "Fixed in-plane variance (m^2) of the GICP surface covariances (0 = off, as "
                  "--in-plane says)")
      ->capture_default_str();
}

Result<radar_gicp::OdometryParams> to_odometry_params(const OdometryOptions& o) {
  radar_gicp::OdometryParams params = o.params;
  Result<radar_gicp::OdometryMode> mode = radar_gicp::parse_odometry_mode(o.mode);
  if (!mode.ok()) return mode.status();
  params.mode = *mode;
  Result<radar_gicp::RegistrationCost> cost = radar_gicp::parse_registration_cost(o.cost);
  if (!cost.ok()) return cost.status();
  params.gicp.cost = *cost;
  Result<radar_gicp::InPlaneVariance> in_plane = radar_gicp::parse_in_plane_variance(o.in_plane);
  if (!in_plane.ok()) return in_plane.status();
  params.covariance.in_plane = *in_plane;
  if (Status s = params.validate(); !s.ok()) return s;
  return params;
}

io::Json odometry_settings_json(const radar_gicp::OdometryParams& p) {
  io::Json settings = io::Json::object();
  settings["mode"] = radar_gicp::to_string(p.mode);
  settings["doppler_prior"] = p.doppler_prior;
  if (p.doppler_prior) settings["doppler_model_sigma_m"] = p.doppler_model_sigma_m;
  settings["rotation_prior"] = p.rotation_prior;
  if (p.rotation_prior) settings["angular_acceleration_radps2"] = p.angular_acceleration_radps2;
  settings["prediction_gate"] = p.gicp.prediction_gate;
  if (p.gicp.prediction_gate) settings["prediction_gate_chi2"] = p.gicp.prediction_gate_chi2;
  settings["body_gate"] = p.gicp.body_gate;
  if (p.gicp.body_gate) settings["body_gate_radius_m"] = p.gicp.body_gate_radius_m;
  settings["remove_moving"] = p.filter.remove_moving;
  settings["clean_map"] = p.clean_map;
  settings["pcm_warm_start"] = p.gicp.pcm_warm_start;
  settings["keyframes"] = p.submap_keyframes;
  settings["keyframe_distance_m"] = p.keyframe_distance_m;
  settings["gate_m"] = p.gicp.max_correspondence_distance_m;
  settings["max_iterations"] = p.gicp.max_iterations;
  settings["cost"] = std::string(radar_gicp::to_string(p.gicp.cost));
  settings["euclidean_epsilon_m"] = p.gicp.euclidean_epsilon_m;
  settings["mahalanobis_tau"] = p.gicp.mahalanobis_tau;
  settings["association_sigma_m"] = p.gicp.association_sigma_m;
  settings["min_range_m"] = p.filter.min_range_m;
  settings["max_range_m"] = p.filter.max_range_m;
  settings["max_azimuth_deg"] = p.filter.max_azimuth_deg;
  settings["max_elevation_deg"] = p.filter.max_elevation_deg;
  settings["voxel_m"] = p.filter.voxel_m;
  settings["in_plane"] = std::string(radar_gicp::to_string(p.covariance.in_plane));
  settings["surface_scale_m2"] = p.covariance.surface_scale_m2;
  return settings;
}

}  // namespace concord::cli
