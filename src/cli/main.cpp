// `concord`: the thin front end. It runs `concord clique` (and `--version`) itself, linking only
// concord's core, io and clique solvers, and loads the full command line (libconcord_cli.so:
// full_cli.cpp, with Ceres, SuiteSparse and BLAS behind it) for every other command. Mapping that
// solver stack is most of a process's start-up (docs/benchmarks.md: 8.7-9.2 ms for the full
// binary against 2.4-2.7 ms for a clique-only one), and clique runs are the ones that are often
// shorter than that.
#include <cstring>

#include "cli_common.h"
#include "concord/core/shared_module.h"

namespace {

constexpr const char* kFullCliModule = "libconcord_cli.so";

// Loads the full command line from the executable's directory (build tree) or the install's
// module directory and runs it.
int run_full_cli(int argc, char** argv) {
  const concord::Result<void*> entry = concord::load_module_symbol(
      kFullCliModule, "concord_cli_main",
      concord::executable_module_directories(CONCORD_PLUGIN_DIR_FROM_BIN));
  if (!entry.ok()) {
    return concord::cli::report_error("the concord command line: " + entry.status().message());
  }
  using Main = int (*)(int, char**);
  return reinterpret_cast<Main>(*entry)(argc, argv);
}

}  // namespace

int main(int argc, char** argv) {
  const bool clique = argc >= 2 && std::strcmp(argv[1], "clique") == 0;
  const bool version = argc == 2 && std::strcmp(argv[1], "--version") == 0;
  if (clique || version) {
    return concord::cli::run_command_line(argc, argv, {concord::cli::add_clique_command});
  }
  return run_full_cli(argc, argv);
}
