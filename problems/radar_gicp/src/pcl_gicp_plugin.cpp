// The plugin's one export (pcl_gicp_plugin.h): the baseline's entry points.
#include "concord/radar_gicp/pcl_gicp_plugin.h"

namespace {

const concord::radar_gicp::PclGicpPlugin kPlugin{&concord::radar_gicp::pcl_gicp_align,
                                                 &concord::radar_gicp::make_pcl_gicp_aligner};

}  // namespace

extern "C" __attribute__((visibility("default"))) const concord::radar_gicp::PclGicpPlugin*
concord_pcl_gicp_plugin() {
  return &kPlugin;
}
