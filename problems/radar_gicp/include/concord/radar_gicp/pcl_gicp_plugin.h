// PCL's GICP baseline (pcl_gicp.h) as a plugin loaded at first use.
//
// PCL's shared libraries (search, kd-tree, octree and what they pull in) cost about half of a
// process's start-up when an executable links them, whether it runs the baseline or not:
// measured with `perf stat` on `concord --version`, 15 ms with them against 7 ms without on a
// busy machine. The `concord` CLI therefore does not link concord::pcl_gicp; it loads
// libconcord_pcl_gicp_plugin.so (the same code) with dlopen when a command asks for `pcl-gicp`.
// Library users who want the baseline link concord::pcl_gicp directly and need none of this.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "concord/core/result.h"
#include "concord/radar_gicp/pcl_gicp.h"

namespace concord::radar_gicp {

// The baseline's entry points, as the plugin exports them.
struct PclGicpPlugin {
  GicpResult (*align)(const std::vector<Eigen::Vector3d>& source,
                      const std::vector<Eigen::Vector3d>& target,
                      const Eigen::Isometry3d& initial_guess, const PclGicpParams& params);
  std::unique_ptr<ScanAligner> (*make_aligner)(const PclGicpParams& params);
};

// The plugin's file name and the C symbol that returns its PclGicpPlugin.
inline constexpr const char* kPclGicpPluginFile = "libconcord_pcl_gicp_plugin.so";
inline constexpr const char* kPclGicpPluginSymbol = "concord_pcl_gicp_plugin";

// Loads the plugin from the first of `directories` that holds it (once per process; later calls
// return the same entry points). Fails with kIoError naming every path tried and the loader's
// error.
Result<const PclGicpPlugin*> load_pcl_gicp_plugin(const std::vector<std::string>& directories);

}  // namespace concord::radar_gicp
