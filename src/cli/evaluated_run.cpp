#include "evaluated_run.h"

#include <CLI/CLI.hpp>
#include <algorithm>

#include "cli_common.h"
#include "concord/core/rejection.h"
#include "metrics_json.h"

namespace concord::cli {

const std::vector<std::string>& default_strategies() {
  static const std::vector<std::string> strategies{"none",
                                                   "mest:huber",
                                                   "mest:cauchy",
                                                   "mest:gm",
                                                   "mest:tukey",
                                                   "gnc:tls",
                                                   "pcm:euclidean:exact",
                                                   "pcm:euclidean:greedy",
                                                   "pcm:mahalanobis:exact",
                                                   "pcm:mahalanobis:greedy",
                                                   "pcl-gicp",
                                                   "oracle"};
  return strategies;
}

void add_matrix_options(CLI::App& cmd, MatrixArgs& args, const std::string& what_runs,
                        const std::string& json_file) {
  cmd.add_option("--sequence", args.sequence,
                 "Sequence folder or sim:open_pit[?seed=S&frames=N&key=value...]")
      ->capture_default_str();
  std::string defaults;
  for (const std::string& s : default_strategies()) defaults += (defaults.empty() ? "" : ",") + s;
  cmd.add_option("--strategies", args.strategies,
                 "Comma-separated strategies (default: " + defaults + ")")
      ->delimiter(',');
  cmd.add_option("--seed", args.seed, "First simulator seed (sim: sequences; default 1)");
  cmd.add_option("--repeat", args.repeat, "Seeds seed..seed+K-1: mean ± std over K runs")
      ->capture_default_str();
  cmd.add_option("--jobs", args.jobs,
                 what_runs + " run in parallel (0 = all cores); results do not depend on it")
      ->capture_default_str();
  cmd.add_option("--out", args.out, "Output folder")->required();
  cmd.add_option("--lengths", args.lengths, "Segment lengths in metres")
      ->delimiter(',')
      ->capture_default_str();
  add_odometry_options(cmd, args.options);
  cmd.add_flag("--json", args.json, "Print " + json_file + " on stdout");
}

Result<EvaluatedRun> run_and_evaluate(const LoadedSequence& sequence, const std::string& strategy,
                                      const radar_gicp::OdometryParams& params,
                                      const std::vector<double>& lengths,
                                      const std::atomic<bool>* cancel,
                                      const std::function<void(std::size_t)>& progress) {
  Result<OdometryRun> run = run_odometry(sequence, strategy, params, cancel, progress);
  if (!run.ok()) return run.status();
  EvaluatedRun out;
  out.odometry = std::move(*run);
  if (sequence.groundtruth) {
    Result<TrajectoryMetrics> metrics =
        evaluate_trajectory(*sequence.groundtruth, out.odometry.trajectory, lengths);
    if (!metrics.ok()) return metrics.status();
    out.rpe = std::move(metrics->rpe);
    out.ate_rmse_m = metrics->ate_rmse_m;
  }
  return out;
}

Stat stat(const std::vector<double>& values) {
  Stat s;
  if (values.empty()) return s;
  double sum = 0.0;
  for (const double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  double sq = 0.0;
  for (const double v : values) sq += (v - s.mean) * (v - s.mean);
  s.std = values.size() > 1 ? std::sqrt(sq / static_cast<double>(values.size() - 1)) : 0.0;
  return s;
}

std::string folder_name(const std::string& strategy) {
  std::string out;
  for (const char c : strategy) out += (c == ':' || c == '+' || c == '/') ? '_' : c;
  return out;
}

std::string csv_escape(const std::string& text) {
  return text.find_first_of(",\"") == std::string::npos ? text : "\"" + text + "\"";
}

std::string metric_csv_header(const std::vector<double>& lengths) {
  std::string out;
  for (const double l : lengths) {
    const std::string L = format_length(l);
    out += ",rpe" + L + "_trans_rmse_m,rpe" + L + "_trans_pct,rpe" + L + "_rot_deg_per_m";
  }
  out += ",ate_rmse_m,ms_per_scan,inlier_ratio,failed_scans";
  for (const io::DetectionLabel label : eval::RejectionByLabel::kAllLabels) {
    const std::string name(io::to_string(label));
    out += "," + name + "_matched," + name + "_kept";
  }
  return out;
}

std::string metric_csv_fields(const EvaluatedRun& run, const std::vector<double>& lengths) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on chains of string '+'.
  std::string out;
  auto field = [&out](const std::string& text) {
    out += ',';
    out += text;
  };
  for (std::size_t l = 0; l < lengths.size(); ++l) {
    const bool has = !run.rpe.empty() && run.rpe[l].segments > 0;
    field(has ? format_number(run.rpe[l].trans_rmse_m) : "");
    field(has ? format_number(run.rpe[l].trans_pct) : "");
    field(has ? format_number(run.rpe[l].rot_deg_per_m) : "");
  }
  field(run.rpe.empty() ? "" : format_number(run.ate_rmse_m));
  field(format_number(run.odometry.ms_per_scan()));
  field(format_number(run.odometry.mean_inlier_ratio()));
  field(std::to_string(run.odometry.failed_frames));
  const std::optional<eval::RejectionByLabel>& tally = run.odometry.by_label_total;
  for (const io::DetectionLabel label : eval::RejectionByLabel::kAllLabels) {
    field(tally ? std::to_string(tally->matched_of(label)) : "");
    field(tally ? std::to_string(tally->kept_of(label)) : "");
  }
  return out;
}

}  // namespace concord::cli
