#include "pcl_gicp_baseline.h"

#include <filesystem>
#include <system_error>

namespace concord::cli {

Result<const radar_gicp::PclGicpPlugin*> pcl_gicp_baseline() {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  std::vector<std::string> directories;
  if (!error) {
    const std::filesystem::path bin = exe.parent_path();
    directories.push_back(bin.string());
    directories.push_back((bin / CONCORD_PLUGIN_DIR_FROM_BIN).lexically_normal().string());
  }
  return radar_gicp::load_pcl_gicp_plugin(directories);
}

}  // namespace concord::cli
