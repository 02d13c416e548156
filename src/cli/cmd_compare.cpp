// `concord compare --sequence DIR|sim:open_pit [--strategies LIST] [--seed S] [--repeat K]
//  [--jobs N] --out DIR [odometry options] [--json]`: the main job. Runs every strategy (and seed)
// through the same odometry, evaluates each against ground truth, prints the table (best per
// column marked, change vs plain GICP in %) and writes summary.json, summary.csv, one folder of
// trajectories and stats per strategy, and trajectories.svg / rpe.svg / error_time.svg.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "cli_common.h"
#include "compare_plots.h"
#include "concord/core/parallel_for.h"
#include "concord/core/params.h"
#include "concord/eval/trajectory_metrics.h"
#include "concord/sim/sim_source.h"
#include "evaluated_run.h"
#include "interrupt.h"
#include "metrics_json.h"
#include "odometry_options.h"
#include "odometry_runner.h"
#include "progress.h"
#include "table.h"

namespace concord::cli {
namespace {

using CompareArgs = MatrixArgs;

// One (strategy, seed) cell of the matrix, evaluated.
struct Cell {
  std::size_t strategy = 0, run = 0;
  std::optional<EvaluatedRun> result;
  Status status;
};

struct StrategySummary {
  std::string name;
  std::vector<Stat> rpe_trans, rpe_rot;  // per length: trans RMSE m, rot deg/m
  std::vector<eval::SegmentErrors> mean_rpe;
  Stat ate, ms, inlier;
  Stat path_m;  // distance travelled by the estimate: a sanity check without ground truth
  std::size_t failed_scans = 0;
  bool has_metrics = false;
  std::optional<eval::RejectionByLabel> by_label;  // summed over the seeds; labelled sequences
};

StrategySummary summarise(const std::string& name, const std::vector<const Cell*>& cells,
                          const std::vector<double>& lengths) {
  StrategySummary s;
  s.name = name;
  std::vector<double> ate, ms, inlier, path;
  for (const Cell* c : cells) {
    ms.push_back(c->result->odometry.ms_per_scan());
    path.push_back(eval::path_length_m(c->result->odometry.trajectory));
    inlier.push_back(c->result->odometry.mean_inlier_ratio());
    s.failed_scans += c->result->odometry.failed_frames;
    if (const auto& tally = c->result->odometry.by_label_total) {
      if (!s.by_label) s.by_label.emplace();
      *s.by_label += *tally;
    }
    if (!c->result->rpe.empty()) ate.push_back(c->result->ate_rmse_m);
  }
  s.ms = stat(ms);
  s.inlier = stat(inlier);
  s.path_m = stat(path);
  s.has_metrics = !ate.empty();
  if (!s.has_metrics) return s;
  s.ate = stat(ate);
  for (std::size_t l = 0; l < lengths.size(); ++l) {
    std::vector<double> trans, rot;
    eval::SegmentErrors mean;
    mean.length_m = lengths[l];
    for (const Cell* c : cells) {
      const eval::SegmentErrors& e = c->result->rpe[l];
      if (e.segments == 0) continue;
      trans.push_back(e.trans_rmse_m);
      rot.push_back(e.rot_deg_per_m);
      mean.segments += e.segments;
      mean.trans_mean_m += e.trans_mean_m;
      mean.trans_median_m += e.trans_median_m;
      mean.trans_pct += e.trans_pct;
      mean.rot_rmse_deg += e.rot_rmse_deg;
      mean.rot_mean_deg += e.rot_mean_deg;
      mean.rot_median_deg += e.rot_median_deg;
    }
    const double n = static_cast<double>(std::max<std::size_t>(1, trans.size()));
    s.rpe_trans.push_back(stat(trans));
    s.rpe_rot.push_back(stat(rot));
    mean.trans_rmse_m = s.rpe_trans.back().mean;
    mean.rot_deg_per_m = s.rpe_rot.back().mean;
    mean.trans_mean_m /= n;
    mean.trans_median_m /= n;
    mean.trans_pct /= n;
    mean.rot_rmse_deg /= n;
    mean.rot_mean_deg /= n;
    mean.rot_median_deg /= n;
    if (trans.empty()) mean = eval::SegmentErrors{.length_m = lengths[l]};
    s.mean_rpe.push_back(mean);
  }
  return s;
}

std::string cell_text(const Stat& s, int digits, bool repeated) {
  if (std::isnan(s.mean)) return "-";
  return repeated ? fixed(s.mean, digits) + "±" + fixed(s.std, digits) : fixed(s.mean, digits);
}

std::string percent_change(double value, double reference) {
  if (std::isnan(value) || std::isnan(reference) || reference <= 0.0) return "-";
  const double change = 100.0 * (value - reference) / reference;
  return (change > 0 ? "+" : "") + fixed(change, 1) + "%";
}

std::string share_text(double share) {
  return std::isnan(share) ? "-" : fixed(100.0 * share, 1) + "%";
}

// How each strategy treated each kind of detection, where the sequence has labels.
std::string by_label_table(const std::vector<StrategySummary>& summaries, bool repeated) {
  Table table({"strategy", "outliers in matches", "outliers in kept", "static kept", "ghost kept",
               "clutter kept", "dynamic kept"});
  for (const StrategySummary& s : summaries) {
    if (!s.by_label) {
      table.add_row({s.name, "-", "-", "-", "-", "-", "-"});
      continue;
    }
    const eval::RejectionByLabel& t = *s.by_label;
    std::vector<std::string> row{s.name, share_text(t.outlier_share_matched()),
                                 share_text(t.outlier_share_kept())};
    for (const io::DetectionLabel label : eval::RejectionByLabel::kAllLabels) {
      row.push_back(share_text(t.kept_share(label)));
    }
    table.add_row(row);
  }
  return std::string(
             "Against the labels: of the matches handed to each strategy (last ICP "
             "iteration, every scan") +
         (repeated ? " and seed" : "") +
         "), the share on outliers (ghost, clutter, dynamic),\nthe share on outliers of those it "
         "kept, and per label the share it kept (none and M-estimators keep all: they weigh)\n" +
         table.to_string();
}

int run_compare(const CompareArgs& args) {
  if (args.out.empty()) return report_error("--out DIR is required");
  if (args.repeat < 1) return report_error("--repeat must be >= 1");
  if (Status s = validate_thread_count(args.jobs, "--jobs"); !s.ok()) return report_error(s);
  Result<radar_gicp::OdometryParams> params = to_odometry_params(args.options);
  if (!params.ok()) return report_error(params.status());
  const bool show = !args.json && stderr_is_terminal();
  const bool simulated = sim::is_sim_source(args.sequence);
  if (args.repeat > 1 && !simulated) {
    return report_error("--repeat needs a sim: sequence (a recording has one realisation)");
  }

  for (const std::string& s : args.strategies) {
    if (Status status = validate_strategy_name(s); !status.ok()) return report_error(status);
  }
  // Load every realisation (one per seed).
  std::vector<LoadedSequence> sequences;
  std::vector<std::optional<std::uint64_t>> seeds;
  const std::uint64_t first_seed = args.seed.value_or(1);
  for (int r = 0; r < args.repeat; ++r) {
    const std::optional<std::uint64_t> seed =
        simulated && (args.seed || args.repeat > 1)
            ? std::optional<std::uint64_t>(first_seed + static_cast<std::uint64_t>(r))
            : std::nullopt;
    Progress loading(simulated ? "simulating seed " + std::to_string(seed.value_or(1)) : "loading",
                     0, show);
    Result<LoadedSequence> sequence = load_sequence_source(
        args.sequence, seed,
        [&](std::size_t done, std::size_t total) { loading.update(done, total); });
    loading.finish();
    if (!sequence.ok()) return report_error(sequence.status());
    sequences.push_back(std::move(*sequence));
    seeds.push_back(seed);
  }
  const LoadedSequence& reference = sequences.front();
  std::vector<std::string> strategies = args.strategies;
  if (strategies.empty()) {
    for (const std::string& s : default_strategies()) {
      if (s == "oracle" && reference.labels.empty()) continue;
      strategies.push_back(s);
    }
  }
  for (const std::string& s : strategies) {
    if (Status status = validate_strategy_name(s, &reference); !status.ok()) {
      return report_error(status);
    }
  }
  const bool has_groundtruth = reference.groundtruth.has_value();
  if (!has_groundtruth) {
    report_warning(args.sequence +
                   " has no ground truth: metrics are omitted, only timings, inlier ratios and "
                   "path lengths are reported");
  }
  // Without ground truth the Doppler alone, with no scan matching, says how far the sensor went;
  // and before a Doppler prior drives backwards, whether its sign is concord's.
  const std::optional<radar_gicp::DopplerDistance> doppler = doppler_reference(reference, *params);
  warn_if_doppler_looks_reversed(doppler, *params);

  // Run the matrix: cells pulled by workers; each result lands in its own slot, so the output
  // does not depend on --jobs.
  std::vector<Cell> cells;
  for (std::size_t r = 0; r < sequences.size(); ++r) {
    for (std::size_t s = 0; s < strategies.size(); ++s) cells.push_back({s, r, {}, {}});
  }
  const InterruptGuard interrupt;
  std::atomic<std::size_t> scans_done{0};
  std::size_t scans_total = 0;
  for (const Cell& c : cells) scans_total += sequences[c.run].size();
  std::mutex progress_mutex;
  Progress progress("compare", scans_total, show);
  parallel_for(cells.size(), resolve_thread_count(args.jobs), [&](std::size_t i, std::size_t) {
    Cell& cell = cells[i];
    const LoadedSequence& sequence = sequences[cell.run];
    std::size_t reported = 0;
    Result<EvaluatedRun> run =
        run_and_evaluate(sequence, strategies[cell.strategy], *params, args.lengths,
                         &interrupt.flag(), [&](std::size_t done) {
                           const std::size_t total = scans_done += done - reported;
                           reported = done;
                           if (done % 25 == 0) {
                             const std::lock_guard lock(progress_mutex);
                             progress.update(total);
                           }
                         });
    if (!run.ok()) {
      cell.status = run.status();
      return;
    }
    // Per-strategy files are complete or absent: written (atomically) only after the run.
    std::string dir =
        (std::filesystem::path(args.out) / folder_name(strategies[cell.strategy])).string();
    if (sequences.size() > 1) {
      dir = (std::filesystem::path(dir) / ("seed" + std::to_string(*seeds[cell.run]))).string();
    }
    if (Status s = write_odometry_outputs(run->odometry, sequence, dir); !s.ok()) {
      cell.status = s;
      return;
    }
    cell.result = std::move(*run);
  });
  progress.finish();
  if (interrupt.interrupted()) {
    return report_error("interrupted: completed strategies' folders are in " + args.out +
                        "; no summary was written");
  }
  for (const Cell& c : cells) {
    if (!c.status.ok()) {
      return report_error("strategy '" + strategies[c.strategy] + "': " + c.status.message());
    }
  }

  // Summaries, in the order of the strategy list.
  std::vector<StrategySummary> summaries;
  for (std::size_t s = 0; s < strategies.size(); ++s) {
    std::vector<const Cell*> mine;
    for (const Cell& c : cells) {
      if (c.strategy == s) mine.push_back(&c);
    }
    summaries.push_back(summarise(strategies[s], mine, args.lengths));
  }
  const bool repeated = sequences.size() > 1;
  const auto none = std::find(strategies.begin(), strategies.end(), "none");
  const StrategySummary* baseline =
      none == strategies.end() ? nullptr
                               : &summaries[static_cast<std::size_t>(none - strategies.begin())];

  // summary.json
  io::Json summary = io::Json::object();
  summary["sequence"] = args.sequence;
  io::Json seed_list = io::Json::array();
  for (const auto& s : seeds) {
    if (s) seed_list.push_back(*s);
  }
  summary["seeds"] = seed_list;
  summary["scans"] = reference.size();
  if (doppler && !has_groundtruth) summary["doppler_distance_m"] = doppler->distance_m;
  summary["lengths"] = io::Json::array_of(args.lengths);
  summary["odometry"] = odometry_settings_json(*params);
  io::Json list = io::Json::array();
  for (const StrategySummary& s : summaries) {
    io::Json j = io::Json::object();
    j["name"] = s.name;
    if (s.has_metrics) {
      j["rpe"] = rpe_to_json(s.mean_rpe);
      j["ate_rmse_m"] = s.ate.mean;
      if (repeated) {
        io::Json stds = io::Json::object();
        for (std::size_t l = 0; l < args.lengths.size(); ++l) {
          stds[format_length(args.lengths[l])] = s.rpe_trans[l].std;
        }
        j["rpe_trans_rmse_std_m"] = stds;
        j["ate_rmse_std_m"] = s.ate.std;
      }
    }
    j["ms_per_scan"] = s.ms.mean;
    j["inlier_ratio"] = s.inlier.mean;
    j["failed_scans"] = s.failed_scans;
    j["path_length_m"] = s.path_m.mean;
    if (s.by_label) j["labels"] = by_label_to_json(*s.by_label);
    j["folder"] = folder_name(s.name);
    list.push_back(std::move(j));
  }
  summary["strategies"] = list;

  // summary.csv: one row per (strategy, seed).
  std::ostringstream csv;
  csv << "strategy,seed" << metric_csv_header(args.lengths) << "\n";
  for (const Cell& c : cells) {
    csv << csv_escape(strategies[c.strategy]) << ","
        << (seeds[c.run] ? std::to_string(*seeds[c.run]) : "")
        << metric_csv_fields(*c.result, args.lengths) << "\n";
  }

  // Plots from the first realisation (RPE curves use the mean over seeds).
  std::vector<PlotSeries> series;
  for (std::size_t s = 0; s < strategies.size(); ++s) {
    const Cell& first = cells[s];  // run 0 comes first in `cells`
    series.push_back({strategies[s], first.result->odometry.trajectory, summaries[s].mean_rpe});
  }
  const std::filesystem::path out(args.out);
  std::vector<std::string> plots;
  const io::Trajectory* gt = has_groundtruth ? &*reference.groundtruth : nullptr;
  if (Status s = write_trajectory_plot(gt, series, (out / "trajectories.svg").string()); !s.ok()) {
    return report_error(s);
  }
  plots.push_back((out / "trajectories.svg").string());
  if (has_groundtruth) {
    if (Status s = write_rpe_plot(series, (out / "rpe.svg").string()); !s.ok()) {
      return report_error(s);
    }
    if (Status s = write_error_time_plot(*gt, series, (out / "error_time.svg").string()); !s.ok()) {
      return report_error(s);
    }
    plots.push_back((out / "rpe.svg").string());
    plots.push_back((out / "error_time.svg").string());
  }
  if (Status s = write_file_atomically((out / "summary.csv").string(), csv.str()); !s.ok()) {
    return report_error(s);
  }
  if (Status s = write_file_atomically((out / "summary.json").string(), summary.dump(1) + "\n");
      !s.ok()) {
    return report_error(s);
  }
  summary["plots"] = io::Json::array_of(plots);
  summary["out"] = args.out;
  if (args.json) {
    print_json(summary);
    return kExitOk;
  }

  // The table: best value per column marked '*'.
  std::vector<std::string> header{"strategy"};
  if (has_groundtruth) {
    for (const double l : args.lengths) header.push_back("RPE " + format_length(l) + "m");
    header.push_back("rot deg/m@" + format_length(args.lengths.back()));
    header.push_back("ATE m");
  }
  header.push_back("ms/scan");
  header.push_back("inliers");
  if (!has_groundtruth) {
    header.push_back("path m");
    header.push_back("failed");
  }
  if (has_groundtruth && baseline) {
    header.push_back("vs none @" + format_length(args.lengths.front()));
    header.push_back("vs none @" + format_length(args.lengths.back()));
  }
  auto column_best = [&](auto value) {
    double best = INFINITY;
    for (const StrategySummary& s : summaries) {
      const double v = value(s);
      if (!std::isnan(v)) best = std::min(best, v);
    }
    return best;
  };
  const std::size_t nl = args.lengths.size();
  std::vector<double> best_trans(nl);
  for (std::size_t l = 0; l < nl; ++l) {
    best_trans[l] = column_best(
        [&](const StrategySummary& s) { return s.has_metrics ? s.rpe_trans[l].mean : NAN; });
  }
  const double best_rot = column_best(
      [&](const StrategySummary& s) { return s.has_metrics ? s.rpe_rot[nl - 1].mean : NAN; });
  const double best_ate =
      column_best([&](const StrategySummary& s) { return s.has_metrics ? s.ate.mean : NAN; });
  const double best_ms = column_best([](const StrategySummary& s) { return s.ms.mean; });
  auto mark = [](std::string text, double v, double best) {
    return v == best ? text + "*" : text + " ";
  };
  Table table(header);
  for (const StrategySummary& s : summaries) {
    std::vector<std::string> row{s.name};
    if (has_groundtruth) {
      for (std::size_t l = 0; l < nl; ++l) {
        row.push_back(
            mark(cell_text(s.rpe_trans[l], 3, repeated), s.rpe_trans[l].mean, best_trans[l]));
      }
      row.push_back(
          mark(cell_text(s.rpe_rot[nl - 1], 4, repeated), s.rpe_rot[nl - 1].mean, best_rot));
      row.push_back(mark(cell_text(s.ate, 2, repeated), s.ate.mean, best_ate));
    }
    row.push_back(mark(fixed(s.ms.mean, 1), s.ms.mean, best_ms));
    row.push_back(s.name == "pcl-gicp" ? "-" : fixed(100.0 * s.inlier.mean, 1) + "%");
    if (!has_groundtruth) {
      row.push_back(cell_text(s.path_m, 2, repeated));
      row.push_back(std::to_string(s.failed_scans));
    }
    if (has_groundtruth && baseline) {
      row.push_back(percent_change(s.rpe_trans[0].mean, baseline->rpe_trans[0].mean));
      row.push_back(percent_change(s.rpe_trans[nl - 1].mean, baseline->rpe_trans[nl - 1].mean));
    }
    table.add_row(row);
  }
  std::cout << args.sequence << ": " << reference.size() << " scans";
  if (repeated) std::cout << ", mean±std over " << sequences.size() << " seeds";
  std::cout << "; odometry " << radar_gicp::to_string(params->mode)
            << (params->doppler_prior ? " + Doppler prior" : "")
            << (params->rotation_prior ? " + rotation prior" : "")
            << (params->gicp.prediction_gate ? " + prediction gate" : "")
            << (params->gicp.body_gate ? " + body gate" : "")
            << (params->filter.remove_moving ? " + moving removal" : "")
            << (params->clean_map ? " + clean map" : "") << "\n";
  if (has_groundtruth) {
    std::cout << "RPE = translational RMSE (m) over segments of that length; * = best in column\n";
  }
  std::cout << table.to_string();
  if (std::any_of(summaries.begin(), summaries.end(),
                  [](const StrategySummary& s) { return s.by_label.has_value(); })) {
    std::cout << "\n" << by_label_table(summaries, repeated);
  }
  if (doppler && !has_groundtruth) {
    std::cout << doppler_reference_line(*doppler, reference.size()) << "\n";
  }
  std::cout << "wrote " << (out / "summary.json").string() << ", " << (out / "summary.csv").string()
            << "\nplots:";
  for (const std::string& p : plots) std::cout << " " << p;
  std::cout << "\n";
  return kExitOk;
}

}  // namespace

void add_compare_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("compare",
                                 "Run every strategy on a sequence and print the comparison table");
  auto args = std::make_shared<CompareArgs>();
  add_matrix_options(*cmd, *args, "Strategies", "summary.json");
  cmd->callback([&action, args] { action = [args] { return run_compare(*args); }; });
}

}  // namespace concord::cli
