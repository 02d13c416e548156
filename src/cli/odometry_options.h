// The odometry settings `concord odometry`, `compare` and `sweep` share, as command-line options
// mapped onto radar_gicp::OdometryParams (whose defaults they show).
#pragma once

#include <string>

#include "concord/core/result.h"
#include "concord/io/json.h"
#include "concord/radar_gicp/odometry.h"

namespace CLI {
class App;
}

namespace concord::cli {

// The command-line options write straight into `params`, so its defaults are the only ones and
// `--help` shows them; only the mode, the cost and the in-plane variance pass through text.
struct OdometryOptions {
  std::string mode = radar_gicp::to_string(radar_gicp::OdometryParams{}.mode);
  std::string cost{radar_gicp::to_string(radar_gicp::OdometryParams{}.gicp.cost)};
  std::string in_plane{radar_gicp::to_string(radar_gicp::OdometryParams{}.covariance.in_plane)};
  radar_gicp::OdometryParams params;
};

void add_odometry_options(CLI::App& command, OdometryOptions& options);
Result<radar_gicp::OdometryParams> to_odometry_params(const OdometryOptions& options);

// The settings these options control, as recorded in summary.json (compare) and the sweep
// manifest (a resumed sweep must run with the same ones).
io::Json odometry_settings_json(const radar_gicp::OdometryParams& params);

}  // namespace concord::cli
