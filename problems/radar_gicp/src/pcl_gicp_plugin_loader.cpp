// load_pcl_gicp_plugin (pcl_gicp_plugin.h): the shared module loader, once per process.
#include <mutex>

#include "concord/core/shared_module.h"
#include "concord/radar_gicp/pcl_gicp_plugin.h"

namespace concord::radar_gicp {

Result<const PclGicpPlugin*> load_pcl_gicp_plugin(const std::vector<std::string>& directories) {
  static std::mutex mutex;
  static const PclGicpPlugin* loaded = nullptr;
  const std::lock_guard<std::mutex> lock(mutex);
  if (loaded) return loaded;
  const Result<void*> symbol =
      load_module_symbol(kPclGicpPluginFile, kPclGicpPluginSymbol, directories);
  if (!symbol.ok()) return io_error("pcl-gicp: " + symbol.status().message());
  using Entry = const PclGicpPlugin* (*)();
  loaded = reinterpret_cast<Entry>(*symbol)();
  return loaded;
}

}  // namespace concord::radar_gicp
