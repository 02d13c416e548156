// load_pcl_gicp_plugin (pcl_gicp_plugin.h): dlopen in the given directories, once per process.
#include <dlfcn.h>

#include <mutex>

#include "concord/radar_gicp/pcl_gicp_plugin.h"

namespace concord::radar_gicp {
namespace {

Result<const PclGicpPlugin*> load_once(const std::vector<std::string>& directories) {
  std::string tried;
  for (const std::string& directory : directories) {
    const std::string path =
        (directory.empty() ? std::string(".") : directory) + "/" + kPclGicpPluginFile;
    // RTLD_LOCAL: PCL's symbols stay out of the process's global scope. The handle is never
    // closed: aligners made by the plugin may live until exit.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* error = dlerror();  // names the path
      tried +=
          (tried.empty() ? " " : "; ") + (error ? std::string(error) : path + ": not loadable");
      continue;
    }
    using Entry = const PclGicpPlugin* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(handle, kPclGicpPluginSymbol));
    if (!entry) {
      tried += (tried.empty() ? " " : "; ") + path + ": no symbol " + kPclGicpPluginSymbol;
      continue;
    }
    return entry();
  }
  return io_error(std::string("pcl-gicp: cannot load the PCL GICP plugin ") + kPclGicpPluginFile +
                  "; tried:" + (tried.empty() ? std::string(" no directories") : tried));
}

}  // namespace

Result<const PclGicpPlugin*> load_pcl_gicp_plugin(const std::vector<std::string>& directories) {
  static std::mutex mutex;
  static const PclGicpPlugin* loaded = nullptr;
  const std::lock_guard<std::mutex> lock(mutex);
  if (loaded) return loaded;
  Result<const PclGicpPlugin*> result = load_once(directories);
  if (result.ok()) loaded = *result;
  return result;
}

}  // namespace concord::radar_gicp
