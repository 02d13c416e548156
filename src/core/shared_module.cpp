#include "concord/core/shared_module.h"

#include <dlfcn.h>

#include <filesystem>
#include <system_error>

namespace concord {

Result<void*> load_module_symbol(const std::string& file, const std::string& symbol,
                                 const std::vector<std::string>& directories) {
  std::string tried;
  const auto note = [&tried](const std::string& failure) {
    tried += (tried.empty() ? " " : "; ") + failure;
  };
  for (const std::string& directory : directories) {
    const std::string path = (directory.empty() ? std::string(".") : directory) + "/" + file;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* error = dlerror();  // names the path and the reason
      note(error ? std::string(error) : path + ": not loadable");
      continue;
    }
    dlerror();  // clear, so that a failed dlsym is told from a null symbol
    void* address = dlsym(handle, symbol.c_str());
    if (!address) {
      note(path + ": no symbol " + symbol);
      continue;
    }
    return address;
  }
  return io_error("cannot load " + file +
                  "; tried:" + (tried.empty() ? std::string(" no directories") : tried));
}

std::vector<std::string> executable_module_directories(const std::string& relative_to_bin) {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return {};
  const std::filesystem::path bin = exe.parent_path();
  return {bin.string(), (bin / relative_to_bin).lexically_normal().string()};
}

}  // namespace concord
