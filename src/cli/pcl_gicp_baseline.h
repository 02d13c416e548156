// The `pcl-gicp` baseline for the CLI's commands: PCL's GICP plugin (radar_gicp/pcl_gicp_plugin.h)
// loaded from the executable's directory (build tree) or the install's plugin directory.
#pragma once

#include "concord/core/result.h"
#include "concord/radar_gicp/pcl_gicp_plugin.h"

namespace concord::cli {

Result<const radar_gicp::PclGicpPlugin*> pcl_gicp_baseline();

}  // namespace concord::cli
