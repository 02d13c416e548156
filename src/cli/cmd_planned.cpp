// Subcommands whose contract is fixed (DESIGN.md §6) but whose problem is not built yet. They
// parse their documented options, so `--help` already shows the interface, and fail with a clear
// message naming the issue that delivers them. Each moves to its own cmd_<name>.cpp when it lands.
#include <CLI/CLI.hpp>

#include "cli_common.h"

namespace concord::cli {
namespace {

struct PlannedArgs {
  std::vector<std::string> strings = std::vector<std::string>(8);
  bool json = false;
};

// The callback owns `args`, whose fields the options write into during parsing.
CLI::App* planned(CLI::App& app, Action& action, const std::shared_ptr<PlannedArgs>& args,
                  const std::string& name, const std::string& description,
                  const std::string& issue) {
  auto* cmd = app.add_subcommand(name, description + " [not implemented yet: " + issue + "]");
  cmd->callback([&action, args, name, issue] {
    action = [name, issue] {
      return report_error("'concord " + name + "' is not implemented yet (" + issue + ")");
    };
  });
  return cmd;
}

}  // namespace

void add_planned_commands(CLI::App& app, Action& action) {
  auto args = std::make_shared<PlannedArgs>();
  auto& s = args->strings;

  auto* posegraph = planned(app, action, args, "posegraph",
                            "Pose-graph optimisation with loop-closure rejection", "issue #7");
  posegraph->add_option("--g2o", s[0], "g2o or TORO pose graph");
  posegraph->add_option("--strategy", s[1], "Rejection strategy");
  posegraph->add_option("--out", s[2], "Optimised graph output");
  posegraph->add_flag("--json", args->json, "Print one JSON object");
}

}  // namespace concord::cli
