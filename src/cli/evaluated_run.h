// What `concord compare` and `concord sweep` both do per cell of their matrix: one odometry run
// of one strategy on one realisation of a sequence, scored against its ground truth; the
// worker pool that runs the cells; and the summary statistics and CSV columns they share.
#pragma once

#include <atomic>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "concord/eval/trajectory_metrics.h"
#include "odometry_options.h"
#include "odometry_runner.h"

namespace CLI {
class App;
}

namespace concord::cli {

// The command line compare and sweep share: sequence, strategies, seeds, workers, output folder,
// segment lengths and the odometry options.
struct MatrixArgs {
  std::string sequence = "sim:open_pit";
  std::vector<std::string> strategies;  // empty: default_strategies()
  std::optional<std::uint64_t> seed;
  int repeat = 1;
  int jobs = 0;
  std::string out;
  std::vector<double> lengths{1, 10, 50, 100};
  OdometryOptions options;
  bool json = false;
};
// `what_runs` names the unit --jobs parallelises ("Strategies", "Cells"); `json_file` what
// --json prints.
void add_matrix_options(CLI::App& command, MatrixArgs& args, const std::string& what_runs,
                        const std::string& json_file);

// The default matrix of compare and sweep (issue #6): plain GICP, each M-estimator, PCM with
// both invariants and both clique solvers, PCL's GICP, and the label oracle (dropped when the
// sequence has no labels).
const std::vector<std::string>& default_strategies();

struct EvaluatedRun {
  OdometryRun odometry;
  std::vector<eval::SegmentErrors> rpe;  // one per length; empty without ground truth
  double ate_rmse_m = NAN;
};

// run_odometry, then the metrics when the sequence has ground truth.
Result<EvaluatedRun> run_and_evaluate(const LoadedSequence& sequence, const std::string& strategy,
                                      const radar_gicp::OdometryParams& params,
                                      const std::vector<double>& lengths,
                                      const std::atomic<bool>* cancel,
                                      const std::function<void(std::size_t)>& progress = {});

// Mean and sample standard deviation (0 for one value, NaN for none).
struct Stat {
  double mean = NAN, std = NAN;
};
Stat stat(const std::vector<double>& values);

// A strategy as a folder name ("pcm:mahalanobis:exact" -> "pcm_mahalanobis_exact").
std::string folder_name(const std::string& strategy);
// A CSV field, quoted when it holds a comma or a quote.
std::string csv_escape(const std::string& text);

// The metric columns of summary.csv / sweep.csv: per length trans RMSE, trans %, rot deg/m,
// then ATE, ms/scan, inlier ratio, failed scans, and per label (static, ghost, clutter,
// dynamic) the matches handed to the strategy and those it kept, summed over the scans. Fields
// start with a comma; missing metrics (no ground truth, no labels) are empty fields.
std::string metric_csv_header(const std::vector<double>& lengths);
std::string metric_csv_fields(const EvaluatedRun& run, const std::vector<double>& lengths);

}  // namespace concord::cli
