#include "odometry_options.h"

#include <CLI/CLI.hpp>

namespace concord::cli {

void add_odometry_options(CLI::App& command, OdometryOptions& o) {
  command.add_option("--mode", o.mode, "submap (scan-to-submap) | scan (scan-to-scan)")
      ->capture_default_str();
  command.add_flag("--remove-moving", o.remove_moving,
                   "Drop detections whose Doppler disagrees with the ego-velocity");
  command.add_flag("--doppler-prior", o.doppler_prior,
                   "Use the Doppler ego-velocity as a prior on the translation");
  command.add_option("--keyframes", o.keyframes, "Keyframes in the sliding submap")
      ->capture_default_str();
  command.add_option("--keyframe-distance", o.keyframe_distance_m, "Travel (m) between keyframes")
      ->capture_default_str();
  command.add_option("--gate", o.gate_m, "Association gate (m)")->capture_default_str();
  command.add_option("--max-iterations", o.max_iterations, "ICP iterations per scan")
      ->capture_default_str();
  command
      .add_option("--epsilon", o.euclidean_epsilon_m,
                  "Default threshold (m) of the euclidean invariant")
      ->capture_default_str();
  command
      .add_option("--tau", o.mahalanobis_tau,
                  "Default chi2(1) threshold of the mahalanobis invariant")
      ->capture_default_str();
  command
      .add_option("--association-sigma", o.association_sigma_m,
                  "Association std (m) added to the mahalanobis invariant's covariances")
      ->capture_default_str();
  command.add_option("--min-range", o.min_range_m, "Drop detections closer than this (m)")
      ->capture_default_str();
  command.add_option("--voxel", o.voxel_m, "Voxel grid leaf for scans (m, 0 = off)")
      ->capture_default_str();
}

Result<radar_gicp::OdometryParams> to_odometry_params(const OdometryOptions& o) {
  radar_gicp::OdometryParams params;
  Result<radar_gicp::OdometryMode> mode = radar_gicp::parse_odometry_mode(o.mode);
  if (!mode.ok()) return mode.status();
  params.mode = *mode;
  params.filter.remove_moving = o.remove_moving;
  params.doppler_prior = o.doppler_prior;
  params.filter.min_range_m = o.min_range_m;
  params.filter.voxel_m = o.voxel_m;
  params.submap_keyframes = o.keyframes;
  params.keyframe_distance_m = o.keyframe_distance_m;
  params.gicp.max_correspondence_distance_m = o.gate_m;
  params.gicp.max_iterations = o.max_iterations;
  params.gicp.euclidean_epsilon_m = o.euclidean_epsilon_m;
  params.gicp.mahalanobis_tau = o.mahalanobis_tau;
  params.gicp.association_sigma_m = o.association_sigma_m;
  if (Status s = params.validate(); !s.ok()) return s;
  return params;
}

}  // namespace concord::cli
