// The odometry settings `concord odometry`, `compare` and `sweep` share, as command-line options
// mapped onto radar_gicp::OdometryParams (whose defaults they show).
#pragma once

#include <string>

#include "concord/core/result.h"
#include "concord/radar_gicp/odometry.h"

namespace CLI {
class App;
}

namespace concord::cli {

struct OdometryOptions {
  std::string mode = "submap";
  bool remove_moving = false;
  bool doppler_prior = false;
  int keyframes = 10;
  double keyframe_distance_m = 2.0;
  double gate_m = 1.0;
  int max_iterations = 30;
  double euclidean_epsilon_m = 0.5;
  double mahalanobis_tau = 6.63;
  double association_sigma_m = 0.25;
  double min_range_m = 1.0;
  double voxel_m = 0.0;
};

void add_odometry_options(CLI::App& command, OdometryOptions& options);
Result<radar_gicp::OdometryParams> to_odometry_params(const OdometryOptions& options);

}  // namespace concord::cli
