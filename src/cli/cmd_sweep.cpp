// `concord sweep --sequence sim:open_pit --grid KEY=V1,V2,... [--grid ...] [--ablation]
//  [--strategies LIST] [--seed S] [--repeat K] [--jobs N] --out DIR [odometry options] [--json]`:
// the compare matrix over a grid of settings. One row per (setting, strategy, seed) in
// sweep.csv, a table and a plot (sweep_<key>.svg) of RPE at the longest segment length against
// each swept key, one line per strategy. Each finished cell is saved at once (cells/<id>.json,
// written atomically), so an interrupted sweep resumes where it stopped when run again.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>

#include "cli_common.h"
#include "concord/core/parallel_for.h"
#include "concord/core/params.h"
#include "concord/sim/sim_source.h"
#include "evaluated_run.h"
#include "interrupt.h"
#include "odometry_options.h"
#include "progress.h"
#include "sweep_grid.h"
#include "sweep_plot.h"
#include "table.h"

namespace concord::cli {
namespace {

struct SweepArgs : MatrixArgs {
  std::vector<std::string> grid;
  bool ablation = false;
};

struct SweepCell {
  std::size_t setting = 0, seed = 0, strategy = 0;
  std::string id;
  bool done = false;
  std::vector<double> rpe_trans;  // per length (NaN: no segment of that length)
  std::string csv_fields;         // metric_csv_fields of the run
  Status status;
};

std::optional<std::string> read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Reads a saved cell into `cell`; false when the file is missing or not one this sweep wrote
// (other lengths, or the CSV columns of another concord version: the cell is run again).
bool load_cell(const std::string& path, const std::vector<double>& lengths, SweepCell& cell) {
  const std::optional<std::string> text = read_text(path);
  if (!text) return false;
  const std::optional<io::Json> json = io::Json::parse(*text);
  if (!json || !json->find("csv") || !json->find("rpe_trans_rmse_m")) return false;
  const io::Json::Array& rpe = json->find("rpe_trans_rmse_m")->as_array();
  if (rpe.size() != lengths.size()) return false;
  const std::string header = metric_csv_header(lengths);
  const std::string& fields = json->find("csv")->as_string();
  if (std::count(fields.begin(), fields.end(), ',') !=
      std::count(header.begin(), header.end(), ',')) {
    return false;
  }
  cell.rpe_trans.clear();
  for (const io::Json& v : rpe) cell.rpe_trans.push_back(v.is_number() ? v.as_number() : NAN);
  cell.csv_fields = fields;
  cell.done = true;
  return true;
}

io::Json cell_json(const SweepCell& cell, const std::string& setting, const std::string& strategy,
                   const std::string& seed) {
  io::Json j = io::Json::object();
  j["setting"] = setting;
  j["strategy"] = strategy;
  j["seed"] = seed;
  j["rpe_trans_rmse_m"] = io::Json::array_of(cell.rpe_trans);
  j["csv"] = cell.csv_fields;
  return j;
}

int run_sweep(const SweepArgs& args) {
  if (args.out.empty()) return report_error("--out DIR is required");
  if (args.repeat < 1) return report_error("--repeat must be >= 1");
  if (args.lengths.empty()) return report_error("--lengths needs at least one length");
  if (Status s = validate_thread_count(args.jobs, "--jobs"); !s.ok()) return report_error(s);
  Result<radar_gicp::OdometryParams> base = to_odometry_params(args.options);
  if (!base.ok()) return report_error(base.status());
  const bool simulated = sim::is_sim_source(args.sequence);
  if (args.repeat > 1 && !simulated) {
    return report_error("--repeat needs a sim: sequence (a recording has one realisation)");
  }
  const bool show = !args.json && stderr_is_terminal();

  // The grid.
  std::vector<GridAxis> axes;
  std::vector<std::string> grid = args.grid;
  if (args.ablation) grid.push_back("outliers=all,ghosts,clutter,moving,none");
  for (const std::string& text : grid) {
    Result<GridAxis> axis = parse_grid_axis(text);
    if (!axis.ok()) return report_error(axis.status());
    for (const GridAxis& a : axes) {
      if (a.key == axis->key) {
        return report_error("--grid " + a.key + " is given twice" +
                            (args.ablation && a.key == "outliers" ? " (--ablation sets it)" : ""));
      }
    }
    axes.push_back(std::move(*axis));
  }
  if (axes.empty()) {
    return report_error(
        "nothing to sweep: give --grid KEY=V1,V2,... or --ablation (keys: concord sweep --help)");
  }
  const std::vector<Setting> settings = expand_grid(axes);
  std::vector<std::string> sequence_texts;
  std::vector<radar_gicp::OdometryParams> setting_params_list;
  for (const Setting& s : settings) {
    Result<std::string> text = setting_sequence(args.sequence, s);
    if (!text.ok()) return report_error(text.status());
    Result<radar_gicp::OdometryParams> p = setting_params(*base, s);
    if (!p.ok()) return report_error(p.status());
    sequence_texts.push_back(*text);
    setting_params_list.push_back(*p);
  }
  std::vector<std::string> strategies = args.strategies;
  if (strategies.empty()) {
    for (const std::string& s : default_strategies()) {
      // The oracle needs labels, which only simulated sequences carry.
      if (s != "oracle" || simulated) strategies.push_back(s);
    }
  }
  for (const std::string& s : strategies) {
    if (Status status = validate_strategy_name(s); !status.ok()) return report_error(status);
  }
  std::vector<std::optional<std::uint64_t>> seeds;
  for (int r = 0; r < args.repeat; ++r) {
    seeds.push_back(simulated ? std::optional<std::uint64_t>(args.seed.value_or(1) +
                                                             static_cast<std::uint64_t>(r))
                              : std::nullopt);
  }
  auto seed_text = [&](std::size_t r) {
    return seeds[r] ? std::to_string(*seeds[r]) : std::string();
  };

  // The manifest: what every cell shares. A resumed sweep must match it.
  const std::filesystem::path out(args.out);
  const std::filesystem::path cell_dir = out / "cells";
  std::error_code ec;
  std::filesystem::create_directories(cell_dir, ec);
  if (ec) return report_error(cell_dir.string() + ": cannot create (" + ec.message() + ")");
  io::Json manifest = io::Json::object();
  manifest["sequence"] = args.sequence;
  manifest["lengths"] = io::Json::array_of(args.lengths);
  manifest["odometry"] = odometry_settings_json(*base);
  const std::string manifest_path = (cell_dir / "config.json").string();
  if (const std::optional<std::string> old = read_text(manifest_path)) {
    if (*old != manifest.dump(1) + "\n") {
      return report_error(args.out + " holds a sweep with other base settings (" + manifest_path +
                          "); use another --out or the same sequence, lengths and options");
    }
  } else if (Status s = write_file_atomically(manifest_path, manifest.dump(1) + "\n"); !s.ok()) {
    return report_error(s);
  }

  // Cells, in output order; finished ones from an earlier run are loaded, not recomputed.
  std::vector<SweepCell> cells;
  std::size_t resumed = 0;
  for (std::size_t s = 0; s < settings.size(); ++s) {
    for (std::size_t r = 0; r < seeds.size(); ++r) {
      for (std::size_t k = 0; k < strategies.size(); ++k) {
        SweepCell c;
        c.setting = s;
        c.seed = r;
        c.strategy = k;
        c.id = settings[s].file_id() + "__" + folder_name(strategies[k]) +
               (seeds[r] ? "__seed" + seed_text(r) : "");
        resumed += load_cell((cell_dir / (c.id + ".json")).string(), args.lengths, c);
        cells.push_back(std::move(c));
      }
    }
  }
  if (resumed > 0 && !args.json) {
    std::cerr << "resuming: " << resumed << " of " << cells.size() << " cells already done in "
              << cell_dir.string() << "\n";
  }

  // Run the missing cells, one realisation (sequence text, seed) at a time: it is simulated or
  // read once and serves every strategy and odometry setting that uses it.
  const InterruptGuard interrupt;
  Progress progress("sweep cells", cells.size(), show);
  std::atomic<std::size_t> finished{resumed};
  std::mutex progress_mutex;
  bool warned_no_groundtruth = false;
  std::vector<bool> group_done(cells.size(), false);
  for (std::size_t first = 0; first < cells.size() && !interrupt.interrupted(); ++first) {
    if (group_done[first]) continue;
    const std::string& text = sequence_texts[cells[first].setting];
    const std::size_t seed_index = cells[first].seed;
    std::vector<std::size_t> pending;
    for (std::size_t i = first; i < cells.size(); ++i) {
      if (group_done[i] || sequence_texts[cells[i].setting] != text ||
          cells[i].seed != seed_index) {
        continue;
      }
      group_done[i] = true;
      if (!cells[i].done) pending.push_back(i);
    }
    if (pending.empty()) continue;
    Result<LoadedSequence> sequence = load_sequence_source(text, seeds[seed_index]);
    if (!sequence.ok()) return report_error(sequence.status());
    if (!sequence->groundtruth && !warned_no_groundtruth) {
      report_warning(text + " has no ground truth: metrics are omitted, sweep.csv has timings");
      warned_no_groundtruth = true;
    }
    for (const std::string& s : strategies) {
      if (Status status = validate_strategy_name(s, &*sequence); !status.ok()) {
        return report_error(status);
      }
    }
    parallel_for(pending.size(), resolve_thread_count(args.jobs), [&](std::size_t p, std::size_t) {
      SweepCell& cell = cells[pending[p]];
      Result<EvaluatedRun> run =
          run_and_evaluate(*sequence, strategies[cell.strategy], setting_params_list[cell.setting],
                           args.lengths, &interrupt.flag());
      if (!run.ok()) {
        cell.status = run.status();
        return;
      }
      cell.rpe_trans.assign(args.lengths.size(), NAN);
      for (std::size_t l = 0; l < run->rpe.size(); ++l) {
        if (run->rpe[l].segments > 0) cell.rpe_trans[l] = run->rpe[l].trans_rmse_m;
      }
      cell.csv_fields = metric_csv_fields(*run, args.lengths);
      const io::Json j = cell_json(cell, settings[cell.setting].label(), strategies[cell.strategy],
                                   seed_text(cell.seed));
      if (Status s =
              write_file_atomically((cell_dir / (cell.id + ".json")).string(), j.dump() + "\n");
          !s.ok()) {
        cell.status = s;
        return;
      }
      cell.done = true;
      const std::lock_guard lock(progress_mutex);
      progress.update(++finished);
    });
    for (const std::size_t i : pending) {
      const SweepCell& c = cells[i];
      if (!c.status.ok() && c.status.code() != StatusCode::kCancelled) {
        return report_error("setting '" + settings[c.setting].label() + "', strategy '" +
                            strategies[c.strategy] + "': " + c.status.message());
      }
    }
  }
  progress.finish();
  if (interrupt.interrupted()) {
    std::size_t done = 0;
    for (const SweepCell& c : cells) done += c.done;
    return report_error("interrupted: " + std::to_string(done) + " of " +
                        std::to_string(cells.size()) + " cells are saved in " + cell_dir.string() +
                        "; run the same command again to resume");
  }

  // sweep.csv: one row per (setting, seed, strategy).
  std::ostringstream csv;
  for (const GridAxis& a : axes) csv << csv_escape(a.key) << ",";
  csv << "strategy,seed" << metric_csv_header(args.lengths) << "\n";
  for (const SweepCell& c : cells) {
    for (const auto& kv : settings[c.setting].values) csv << csv_escape(kv.second) << ",";
    csv << csv_escape(strategies[c.strategy]) << "," << seed_text(c.seed) << c.csv_fields << "\n";
  }
  if (Status s = write_file_atomically((out / "sweep.csv").string(), csv.str()); !s.ok()) {
    return report_error(s);
  }

  // Per key: the mean RPE at the longest length with data, over seeds and every other key.
  std::size_t plot_length = args.lengths.size();
  for (std::size_t l = args.lengths.size(); l-- > 0 && plot_length == args.lengths.size();) {
    for (const SweepCell& c : cells) {
      if (std::isfinite(c.rpe_trans[l])) plot_length = l;
    }
  }
  io::Json summary = io::Json::object();
  summary["sequence"] = args.sequence;
  summary["settings"] = settings.size();
  summary["cells"] = cells.size();
  summary["strategies"] = io::Json::array_of(strategies);
  io::Json seed_list = io::Json::array();
  for (const auto& s : seeds) {
    if (s) seed_list.push_back(*s);
  }
  summary["seeds"] = seed_list;
  summary["csv"] = (out / "sweep.csv").string();
  io::Json axes_json = io::Json::array();
  std::vector<std::string> plots;
  std::ostringstream tables;
  if (plot_length < args.lengths.size()) {
    const std::string L = format_length(args.lengths[plot_length]);
    summary["rpe_length_m"] = args.lengths[plot_length];
    for (std::size_t a = 0; a < axes.size(); ++a) {
      std::vector<SweepSeries> series;
      for (std::size_t k = 0; k < strategies.size(); ++k) {
        SweepSeries s{strategies[k], {}};
        for (const std::string& v : axes[a].values) {
          std::vector<double> values;
          for (const SweepCell& c : cells) {
            if (c.strategy == k && settings[c.setting].values[a].second == v &&
                std::isfinite(c.rpe_trans[plot_length])) {
              values.push_back(c.rpe_trans[plot_length]);
            }
          }
          s.y.push_back(stat(values).mean);
        }
        series.push_back(std::move(s));
      }
      const std::string plot = (out / ("sweep_" + file_safe(axes[a].key) + ".svg")).string();
      const std::string averaged = settings.size() > axes[a].values.size() || seeds.size() > 1
                                       ? " (mean over seeds and the other keys)"
                                       : "";
      if (Status s = write_sweep_plot("RPE at " + L + " m against " + axes[a].key + averaged,
                                      axes[a].key, "translational RPE " + L + " m, RMSE (m)",
                                      axes[a].values, series, plot);
          !s.ok()) {
        return report_error(s);
      }
      plots.push_back(plot);
      // Table: strategy x value, best (lowest) per column marked.
      std::vector<std::string> header{"strategy"};
      for (const std::string& v : axes[a].values) header.push_back(axes[a].key + "=" + v);
      Table table(header);
      std::vector<double> best(axes[a].values.size(), INFINITY);
      for (const SweepSeries& s : series) {
        for (std::size_t i = 0; i < s.y.size(); ++i) {
          if (std::isfinite(s.y[i])) best[i] = std::min(best[i], s.y[i]);
        }
      }
      io::Json per_strategy = io::Json::object();
      for (const SweepSeries& s : series) {
        std::vector<std::string> row{s.name};
        for (std::size_t i = 0; i < s.y.size(); ++i) {
          row.push_back(std::isfinite(s.y[i]) ? fixed(s.y[i], 3) + (s.y[i] == best[i] ? "*" : " ")
                                              : "-");
        }
        table.add_row(row);
        per_strategy[s.name] = io::Json::array_of(s.y);
      }
      tables << "RPE " << L << " m (RMSE, m) by " << axes[a].key << averaged
             << "; * = best in column\n"
             << table.to_string() << "\n";
      io::Json axis = io::Json::object();
      axis["key"] = axes[a].key;
      axis["values"] = io::Json::array_of(axes[a].values);
      axis["rpe_trans_rmse_m"] = per_strategy;
      axis["plot"] = plot;
      axes_json.push_back(std::move(axis));
    }
  }
  summary["axes"] = axes_json;
  summary["plots"] = io::Json::array_of(plots);
  if (Status s = write_file_atomically((out / "sweep.json").string(), summary.dump(1) + "\n");
      !s.ok()) {
    return report_error(s);
  }
  if (args.json) {
    print_json(summary);
    return kExitOk;
  }
  std::cout << args.sequence << ": " << settings.size() << " settings x " << strategies.size()
            << " strategies x " << seeds.size() << " seed(s) = " << cells.size() << " cells\n"
            << tables.str() << "wrote " << (out / "sweep.csv").string() << ", "
            << (out / "sweep.json").string() << "\nplots:";
  for (const std::string& p : plots) std::cout << " " << p;
  std::cout << "\n";
  return kExitOk;
}

}  // namespace

void add_sweep_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "sweep", "Run the strategy matrix over a grid of settings (resumable), with plots");
  auto args = std::make_shared<SweepArgs>();
  add_matrix_options(*cmd, *args, "Cells", "sweep.json");
  cmd->add_option("--grid", args->grid,
                  "KEY=V1,V2,... (repeatable); keys:\n" + describe_grid_keys());
  cmd->add_flag("--ablation", args->ablation,
                "Ablation by outlier type: adds --grid outliers=all,ghosts,clutter,moving,none");
  cmd->callback([&action, args] { action = [args] { return run_sweep(*args); }; });
}

}  // namespace concord::cli
