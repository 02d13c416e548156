// PclGicpParams::validate, apart from pcl_gicp.cpp so that callers can check the baseline's
// settings without loading PCL (the CLI loads the baseline as a plugin, pcl_gicp_plugin.h).
#include "concord/core/params.h"
#include "concord/radar_gicp/pcl_gicp.h"

namespace concord::radar_gicp {

Status PclGicpParams::validate() const {
  if (max_iterations < 1) return invalid_argument("pcl-gicp max_iterations must be >= 1");
  if (Status s = validate_positive(max_correspondence_distance_m,
                                   "pcl-gicp max_correspondence_distance_m");
      !s.ok()) {
    return s;
  }
  if (k_neighbors < 3) return invalid_argument("pcl-gicp k_neighbors must be >= 3");
  return validate_positive(transformation_epsilon, "pcl-gicp transformation_epsilon");
}

}  // namespace concord::radar_gicp
