#include "pcl_gicp_baseline.h"

#include "concord/core/shared_module.h"

namespace concord::cli {

Result<const radar_gicp::PclGicpPlugin*> pcl_gicp_baseline() {
  return radar_gicp::load_pcl_gicp_plugin(
      executable_module_directories(CONCORD_PLUGIN_DIR_FROM_BIN));
}

}  // namespace concord::cli
