// The full `concord` command line, built as the module libconcord_cli.so that the thin `concord`
// executable (main.cpp) loads for every command it does not run itself. Each subcommand lives in
// its own cmd_*.cpp file; this file parses the command line, runs the chosen subcommand and maps
// failures to exit codes.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "cli_common.h"

extern "C" __attribute__((visibility("default"))) int concord_cli_main(int argc, char** argv) {
  using namespace concord::cli;
  CLI::App app{"concord: robust estimation by graph-theoretic outlier rejection (PCM)"};
  app.name("concord");
  app.require_subcommand(1);
  app.set_version_flag("--version", "concord 0.1.0");
  Action action;
  add_info_command(app, action);
  add_clique_command(app, action);
  add_bench_clique_command(app, action);
  add_simulate_command(app, action);
  add_eval_command(app, action);
  add_register_command(app, action);
  add_odometry_command(app, action);
  add_compare_command(app, action);
  add_sweep_command(app, action);
  add_match_command(app, action);
  add_bench_match_command(app, action);
  add_posegraph_command(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << " (run 'concord --help')\n";
    return kExitUsage;
  }
  if (!action) return report_error("no subcommand given (run 'concord --help')");
  try {
    return action();
  } catch (const std::exception& e) {
    return report_error(std::string("internal error: ") + e.what());
  }
}
