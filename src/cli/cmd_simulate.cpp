// `concord simulate --scenario open_pit --seed S --frames N --out DIR [--config FILE]
//  [--set key=value ...] [--plot] [--json]` and `concord simulate --list`.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "cli_common.h"
#include "concord/sim/scene_plot.h"
#include "concord/sim/simulator.h"
#include "progress.h"
#include "table.h"

namespace concord::cli {
namespace {

struct SimulateArgs {
  std::string scenario = "open_pit";
  std::optional<std::uint64_t> seed;
  std::optional<int> frames;
  std::string out;
  std::string config;
  std::vector<std::string> sets;
  bool list = false;
  bool plot = false;
  bool json = false;
};

int run_simulate(const SimulateArgs& args) {
  if (args.list) {
    Table table({"parameter", "default", "meaning"});
    for (const sim::SimParamInfo& p : sim::describe_sim_params()) {
      table.add_row({p.name, p.default_value, p.description});
    }
    std::cout << table.to_string();
    return kExitOk;
  }
  if (args.scenario != "open_pit") {
    return report_error("unknown scenario '" + args.scenario + "' (valid: open_pit)");
  }
  if (args.out.empty()) return report_error("--out DIR is required");
  sim::SimParams params;
  if (!args.config.empty()) {
    if (Status s = sim::apply_scenario_file(args.config, params); !s.ok()) return report_error(s);
  }
  for (const std::string& kv : args.sets) {
    const std::size_t eq = kv.find('=');
    if (eq == std::string::npos) return report_error("--set expects key=value, got '" + kv + "'");
    if (Status s = params.set(kv.substr(0, eq), kv.substr(eq + 1)); !s.ok()) {
      return report_error(s);
    }
  }
  if (args.seed) params.seed = *args.seed;
  if (args.frames) params.frames = *args.frames;
  if (Status s = params.validate(); !s.ok()) return report_error(s);

  Progress progress("simulating", static_cast<std::size_t>(params.frames),
                    !args.json && stderr_is_terminal());
  Result<sim::SimulatedSequence> sequence =
      sim::simulate_open_pit(params, [&](int frame) { progress.update(frame + 1); });
  progress.finish();
  if (!sequence.ok()) return report_error(sequence.status());
  if (Status s = sim::write_simulated_sequence(*sequence, params, args.out); !s.ok()) {
    return report_error(s);
  }
  std::string plot_path;
  if (args.plot) {
    plot_path = (std::filesystem::path(args.out) / "scene.svg").string();
    if (Status s = sim::write_scene_svg(*sequence, params, sequence->scans.size() / 2, plot_path);
        !s.ok()) {
      return report_error(s);
    }
  }
  io::Json stats = sequence->stats.to_json(params);
  if (args.json) {
    io::Json out = io::Json::object();
    out["sequence"] = args.out;
    out["seed"] = params.seed;
    out["stats"] = stats;
    if (!plot_path.empty()) out["plot"] = plot_path;
    print_json(out);
    return kExitOk;
  }
  const sim::SimStats& st = sequence->stats;
  const double total = std::max<double>(1.0, static_cast<double>(st.detections));
  std::cout << "wrote " << args.out << ": " << st.frames << " scans, " << fixed(st.path_length_m, 0)
            << " m drive, " << fixed(total / st.frames, 0) << " detections/scan ("
            << st.min_per_scan << ".." << st.max_per_scan << ")\n"
            << "labels: static " << fixed(100.0 * st.static_count / total, 1) << "%, ghost "
            << fixed(100.0 * st.ghost_count / total, 1) << "%, clutter "
            << fixed(100.0 * st.clutter_count / total, 1) << "%, dynamic "
            << fixed(100.0 * st.dynamic_count / total, 1) << "%\n";
  if (!plot_path.empty()) std::cout << "plot: " << plot_path << "\n";
  return kExitOk;
}

}  // namespace

void add_simulate_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("simulate", "Write a simulated open-pit-mine 4D radar sequence");
  auto args = std::make_shared<SimulateArgs>();
  cmd->add_option("--scenario", args->scenario, "Scenario (open_pit)")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Random seed (default 1)");
  std::string frames_help = "Number of scans (default ";
  frames_help += std::to_string(sim::SimParams{}.frames);
  frames_help += ")";
  cmd->add_option("--frames", args->frames, frames_help);
  cmd->add_option("--out", args->out, "Output sequence folder");
  cmd->add_option("--config", args->config, "Scenario file (JSON, or flat YAML as meta.yaml)");
  cmd->add_option("--set", args->sets, "Parameter override key=value (repeatable; see --list)");
  cmd->add_flag("--list", args->list, "List every simulator parameter with its default");
  cmd->add_flag("--plot", args->plot, "Also write DIR/scene.svg (mine, drive, one scan)");
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->callback([&action, args] { action = [args] { return run_simulate(*args); }; });
}

}  // namespace concord::cli
