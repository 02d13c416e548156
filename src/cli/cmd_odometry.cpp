// `concord odometry --sequence DIR|sim:open_pit[?k=v...] --strategy STR --out DIR [--seed S]
//  [odometry options] [--json]`: radar odometry with one rejection strategy; writes
// trajectory.tum, trajectory.kitti and stats.json, and prints the metrics when the sequence has
// ground truth.
#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>

#include "cli_common.h"
#include "concord/eval/trajectory_metrics.h"
#include "interrupt.h"
#include "metrics_json.h"
#include "odometry_options.h"
#include "odometry_runner.h"
#include "progress.h"
#include "table.h"

namespace concord::cli {
namespace {

struct OdometryArgs {
  std::string sequence = "sim:open_pit";
  std::string strategy = "none";
  std::string out;
  std::optional<std::uint64_t> seed;
  OdometryOptions options;
  bool json = false;
};

int run_odometry_command(const OdometryArgs& args) {
  if (args.out.empty()) return report_error("--out DIR is required");
  Result<radar_gicp::OdometryParams> params = to_odometry_params(args.options);
  if (!params.ok()) return report_error(params.status());
  if (Status s = validate_strategy_name(args.strategy); !s.ok()) return report_error(s);
  const bool show = !args.json && stderr_is_terminal();
  Progress loading("loading", 0, show);
  Result<LoadedSequence> sequence = load_sequence_source(
      args.sequence, args.seed,
      [&](std::size_t done, std::size_t total) { loading.update(done, total); });
  loading.finish();
  if (!sequence.ok()) return report_error(sequence.status());
  if (Status s = validate_strategy_name(args.strategy, &*sequence); !s.ok()) {
    return report_error(s);
  }

  // What the Doppler alone says: without ground truth, the reference for the path length
  // (method.md); and whether its sign is concord's, before a Doppler prior drives backwards.
  const std::optional<radar_gicp::DopplerDistance> doppler = doppler_reference(*sequence, *params);
  warn_if_doppler_looks_reversed(doppler, *params);

  const InterruptGuard interrupt;
  Progress progress("odometry " + args.strategy, sequence->size(), show);
  Result<OdometryRun> run = run_odometry(*sequence, args.strategy, *params, &interrupt.flag(),
                                         [&](std::size_t done) { progress.update(done); });
  progress.finish();
  if (!run.ok()) return report_error(run.status());
  if (Status s = write_odometry_outputs(*run, *sequence, args.out); !s.ok()) return report_error(s);

  io::Json out = io::Json::object();
  out["sequence"] = args.sequence;
  out["strategy"] = args.strategy;
  out["out"] = args.out;
  out["scans"] = run->frames.size();
  out["ms_per_scan"] = run->ms_per_scan();
  out["failed_scans"] = run->failed_frames;
  out["degenerate_scans"] = run->degenerate_frames;
  out["clique_time_limit_scans"] = run->clique_time_limit_frames;
  out["inlier_ratio"] = run->mean_inlier_ratio();
  out["path_length_m"] = eval::path_length_m(run->trajectory);
  std::optional<TrajectoryMetrics> metrics;
  if (sequence->groundtruth) {
    // A failed evaluation (e.g. a drive shorter than every segment) omits the metrics.
    Result<TrajectoryMetrics> m =
        evaluate_trajectory(*sequence->groundtruth, run->trajectory, {1, 10, 50, 100});
    if (m.ok()) metrics = std::move(*m);
  }
  if (metrics) {
    out["rpe"] = rpe_to_json(metrics->rpe);
    out["ate_rmse_m"] = metrics->ate_rmse_m;
  }
  if (doppler && !sequence->groundtruth) out["doppler_distance_m"] = doppler->distance_m;
  if (args.json) {
    print_json(out);
    return kExitOk;
  }
  std::cout << run->frames.size() << " scans, " << fixed(run->ms_per_scan(), 2) << " ms/scan, "
            << run->failed_frames << " failed, " << run->degenerate_frames << " degenerate, "
            << "inlier ratio " << fixed(run->mean_inlier_ratio(), 3) << ", path "
            << fixed(eval::path_length_m(run->trajectory), 2) << " m\n";
  if (run->clique_time_limit_frames > 0) {
    report_warning(std::to_string(run->clique_time_limit_frames) +
                   " scans used a clique cut short by its time limit (best found so far)");
  }
  if (metrics) {
    Table table({"segment m", "segments", "trans RMSE m", "trans %", "rot deg/m"});
    for (const eval::SegmentErrors& s : metrics->rpe) {
      const bool has = s.segments > 0;
      table.add_row({format_length(s.length_m), std::to_string(s.segments),
                     fixed_if(has, s.trans_rmse_m, 4), fixed_if(has, s.trans_pct, 3),
                     fixed_if(has, s.rot_deg_per_m, 5)});
    }
    std::cout << table.to_string();
    std::cout << "ATE (SE(3) aligned) RMSE " << fixed(metrics->ate_rmse_m, 4) << " m\n";
  } else {
    std::cout << "no ground truth in " << args.sequence << ": metrics omitted\n";
    if (doppler) std::cout << doppler_reference_line(*doppler, sequence->size()) << "\n";
  }
  std::cout << "wrote " << args.out << "/trajectory.tum, trajectory.kitti, stats.json\n";
  return kExitOk;
}

}  // namespace

void add_odometry_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("odometry", "Radar odometry on a sequence with one strategy");
  auto args = std::make_shared<OdometryArgs>();
  cmd->add_option("--sequence", args->sequence,
                  "Sequence folder or sim:open_pit[?seed=S&frames=N&key=value...]")
      ->capture_default_str();
  cmd->add_option("--strategy", args->strategy,
                  "Rejection strategy (none, mest:tukey, pcm:mahalanobis:exact, ...), pcl-gicp "
                  "or oracle")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Output folder")->required();
  cmd->add_option("--seed", args->seed, "Simulator seed (sim: sequences)");
  add_odometry_options(*cmd, args->options);
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->callback([&action, args] { action = [args] { return run_odometry_command(*args); }; });
}

}  // namespace concord::cli
