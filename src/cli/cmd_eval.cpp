// `concord eval --gt FILE --est FILE [--format tum|kitti] [--lengths 1,10,50,100]
//  [--align none|se3|sim3] [--max-dt S] [--time-window T0,T1] [--json]`: RPE per segment length
//  and ATE.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>

#include "cli_common.h"
#include "concord/core/rejection.h"
#include "concord/eval/trajectory_metrics.h"
#include "metrics_json.h"
#include "table.h"

namespace concord::cli {
namespace {

struct EvalArgs {
  std::string gt, est, format = "tum", align = "se3";
  std::vector<double> lengths{1, 10, 50, 100};
  double max_dt = 0.01;
  std::vector<double> time_window;  // empty: the whole trajectory
  bool json = false;
};

// The poses of a matched pair of trajectories whose time lies in [t0, t1], as a pair again.
Result<std::pair<io::Trajectory, io::Trajectory>> crop_to_window(const io::Trajectory& g,
                                                                 const io::Trajectory& e,
                                                                 const std::vector<double>& w) {
  if (w.size() != 2 || !std::isfinite(w[0]) || !std::isfinite(w[1]) || !(w[0] < w[1])) {
    return invalid_argument("--time-window: expected T0,T1 with T0 < T1");
  }
  std::pair<io::Trajectory, io::Trajectory> out;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g[i].time >= w[0] && g[i].time <= w[1]) {
      out.first.push_back(g[i]);
      out.second.push_back(e[i]);
    }
  }
  if (out.first.size() < 2) {
    return invalid_argument("--time-window " + format_number(w[0]) + "," + format_number(w[1]) +
                            ": " + std::to_string(out.first.size()) +
                            " matched poses inside (need 2)");
  }
  return out;
}

int run_eval(const EvalArgs& args) {
  Result<eval::Alignment> alignment = eval::parse_alignment(args.align);
  if (!alignment.ok()) return report_error(alignment.status());
  Result<io::Trajectory> gt =
      args.format == "kitti" ? io::read_kitti(args.gt) : io::read_tum(args.gt);
  if (!gt.ok()) return report_error(gt.status());
  Result<io::Trajectory> est =
      args.format == "kitti" ? io::read_kitti(args.est) : io::read_tum(args.est);
  if (!est.ok()) return report_error(est.status());
  // KITTI files are frame-aligned; TUM files are matched by timestamp.
  io::Trajectory g = *gt, e = *est;
  if (args.format == "kitti") {
    if (g.size() != e.size()) {
      return report_error(args.est + ": " + std::to_string(e.size()) + " poses but " + args.gt +
                          " has " + std::to_string(g.size()));
    }
  } else {
    auto pairs = eval::associate(g, e, args.max_dt);
    if (!pairs.ok()) return report_error(pairs.status());
    g = pairs->first;
    e = pairs->second;
  }
  if (!args.time_window.empty()) {
    auto cropped = crop_to_window(g, e, args.time_window);
    if (!cropped.ok()) return report_error(cropped.status());
    g = std::move(cropped->first);
    e = std::move(cropped->second);
  }
  Result<std::vector<eval::SegmentErrors>> rpe = eval::relative_pose_error(g, e, args.lengths);
  if (!rpe.ok()) return report_error(rpe.status());
  Result<eval::AteResult> ate = eval::absolute_trajectory_error(g, e, *alignment);
  if (!ate.ok()) return report_error(ate.status());
  if (args.json) {
    io::Json out = io::Json::object();
    out["rpe"] = rpe_to_json(*rpe);
    out["ate_rmse_m"] = ate->rmse_m;
    out["ate_mean_m"] = ate->mean_m;
    out["ate_max_m"] = ate->max_m;
    out["alignment"] = args.align;
    out["poses"] = g.size();
    print_json(out);
    return kExitOk;
  }
  Table table({"segment m", "segments", "trans RMSE m", "trans %", "rot RMSE deg", "rot deg/m"});
  for (const eval::SegmentErrors& s : *rpe) {
    const bool has = s.segments > 0;
    table.add_row({format_length(s.length_m), std::to_string(s.segments),
                   fixed_if(has, s.trans_rmse_m, 4), fixed_if(has, s.trans_pct, 3),
                   fixed_if(has, s.rot_rmse_deg, 4), fixed_if(has, s.rot_deg_per_m, 5)});
  }
  std::cout << g.size() << " poses compared\n"
            << table.to_string() << "ATE (" << args.align << " alignment): RMSE "
            << fixed(ate->rmse_m, 4) << " m, max " << fixed(ate->max_m, 4) << " m\n";
  return kExitOk;
}

}  // namespace

// "1", "10", "0.5": segment lengths as JSON keys, shortest form without a trailing ".0".
std::string format_length(double length) {
  std::string text = format_number(length);
  if (text.size() > 2 && text.compare(text.size() - 2, 2, ".0") == 0) text.resize(text.size() - 2);
  return text;
}

void add_eval_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("eval", "Trajectory metrics: segment RPE (KITTI) and ATE");
  auto args = std::make_shared<EvalArgs>();
  cmd->add_option("--gt", args->gt, "Ground-truth trajectory")->required();
  cmd->add_option("--est", args->est, "Estimated trajectory")->required();
  cmd->add_option("--format", args->format, "tum | kitti")
      ->check(CLI::IsMember({"tum", "kitti"}))
      ->capture_default_str();
  cmd->add_option("--lengths", args->lengths, "Segment lengths in metres")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--align", args->align, "ATE alignment: none | se3 | sim3")
      ->capture_default_str();
  cmd->add_option("--max-dt", args->max_dt, "TUM timestamp association tolerance (s)")
      ->capture_default_str();
  cmd->add_option("--time-window", args->time_window,
                  "Evaluate only the poses with T0 <= time <= T1 (s; KITTI: frame indices)")
      ->delimiter(',')
      ->expected(2);
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->callback([&action, args] { action = [args] { return run_eval(*args); }; });
}

}  // namespace concord::cli
