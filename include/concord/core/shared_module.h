// Loading a symbol from a shared module found in a list of directories (dlopen).
//
// concord keeps heavy dependencies out of the processes that do not use them: the `concord`
// executable loads its full command line (libconcord_cli.so: Ceres, SuiteSparse, BLAS) only for
// commands other than `clique`, and the command line loads PCL's GICP baseline
// (libconcord_pcl_gicp_plugin.so) only when `pcl-gicp` is asked for. Both find their module here.
#pragma once

#include <string>
#include <vector>

#include "concord/core/result.h"

namespace concord {

// Opens `file` from the first of `directories` where it loads (RTLD_NOW | RTLD_LOCAL: the
// module's dependencies stay out of the process's global scope) and returns the address of its
// C symbol `symbol`. The module is never closed: what it returns may live until exit. Fails with
// kIoError "cannot load FILE; tried: PATH: REASON; ..." naming every path tried.
Result<void*> load_module_symbol(const std::string& file, const std::string& symbol,
                                 const std::vector<std::string>& directories);

// Where concord's executables look for modules: the running executable's own directory (the
// build tree) and `relative_to_bin` resolved from it (the install's module directory). Empty
// when /proc/self/exe cannot be read.
std::vector<std::string> executable_module_directories(const std::string& relative_to_bin);

}  // namespace concord
