// The full `concord` command line, built as the module libconcord_cli.so that the thin `concord`
// executable (main.cpp) loads for every command it does not run itself. Each subcommand lives in
// its own cmd_*.cpp file; this file lists them for run_command_line (cli_common.h).
#include "cli_common.h"

extern "C" __attribute__((visibility("default"))) int concord_cli_main(int argc, char** argv) {
  using namespace concord::cli;
  return run_command_line(
      argc, argv,
      {add_info_command, add_clique_command, add_bench_clique_command, add_simulate_command,
       add_eval_command, add_register_command, add_odometry_command, add_compare_command,
       add_sweep_command, add_match_command, add_bench_match_command, add_posegraph_command,
       add_import_command});
}
