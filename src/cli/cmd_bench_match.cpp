// `concord bench-match` — correspondence registration strategies on seeded synthetic problems:
// success rate, errors and time per strategy and outlier ratio (the table of issue #7).
//
// Each trial draws N correspondences in a unit cube (synthetic.h) with per-axis noise sigma and
// a random rigid motion (similarity with --scale); the noise bound handed to every strategy is
// 5.5 sigma (a 3-D Gaussian residual exceeds it with probability ~1e-6). A trial succeeds when
// the rotation error is below 1 degree and the translation error below 1% of the cloud size
// (1 cm for the unit cube), and, with scale, the scale error below 1%. The `oracle` row fits the
// true inliers only (least squares): what any rejection strategy can reach at that noise.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <map>

#include "cli_common.h"
#include "concord/geometry/se3.h"
#include "concord/registration/registration.h"
#include "concord/registration/synthetic.h"
#include "progress.h"
#include "table.h"

namespace concord::cli {
namespace {

struct BenchMatchArgs {
  std::size_t n = 1000;
  std::vector<double> outlier_ratios = {0.5, 0.8, 0.9, 0.95, 0.99};
  std::vector<std::string> strategies = {"pcm:euclidean:exact+gnc:tls",
                                         "pcm:euclidean:exact",
                                         "pcm:euclidean:greedy+gnc:tls",
                                         "gnc:tls",
                                         "ransac",
                                         "mest:tukey",
                                         "oracle"};
  int trials = 20;
  double noise_sigma = 0.01;
  double scale = 1.0;
  bool estimate_scale = false;
  std::uint64_t seed = 1;
  bool json = false;
};

struct Cell {
  int successes = 0, failures_with_status = 0;
  std::vector<double> rotation_deg, translation, milliseconds;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

int run_bench_match(const BenchMatchArgs& args) {
  std::vector<RejectionStrategy> strategies;
  std::vector<bool> is_oracle;
  for (const std::string& text : args.strategies) {
    is_oracle.push_back(text == "oracle");
    Result<RejectionStrategy> s = RejectionStrategy::parse(is_oracle.back() ? "none" : text);
    if (!s.ok()) return report_error(s.status());
    strategies.push_back(*s);
  }
  if (args.trials < 1) return report_error("--trials must be >= 1");
  const double extent = 1.0;
  std::map<std::pair<double, std::size_t>, Cell> cells;
  Progress progress("bench-match",
                    args.outlier_ratios.size() * static_cast<std::size_t>(args.trials),
                    !args.json && stderr_is_terminal());
  std::size_t done = 0;
  for (const double ratio : args.outlier_ratios) {
    for (int trial = 0; trial < args.trials; ++trial) {
      registration::SyntheticCorrespondenceParams gen;
      gen.num_correspondences = args.n;
      gen.outlier_ratio = ratio;
      gen.noise_sigma_m = args.noise_sigma;
      gen.cloud_extent_m = extent;
      gen.scale = args.scale;
      gen.seed = args.seed + static_cast<std::uint64_t>(trial);
      gen.attach_covariances = true;  // sigma^2 I targets: what the mahalanobis invariant needs
      Result<registration::SyntheticCorrespondences> data =
          registration::make_synthetic_correspondences(gen);
      if (!data.ok()) return report_error(data.status());
      for (std::size_t k = 0; k < strategies.size(); ++k) {
        registration::RegistrationParams params;
        params.strategy = strategies[k];
        params.noise_bound = 5.5 * args.noise_sigma;
        params.estimate_scale = args.estimate_scale;
        params.seed = gen.seed;
        params.compute_covariance = false;
        std::vector<std::size_t> inliers;
        for (std::size_t i = 0; i < data->set.size(); ++i) {
          if (data->is_inlier[i]) inliers.push_back(i);
        }
        const registration::RegistrationResult r = registration::register_correspondences(
            is_oracle[k] ? data->set.subset(inliers) : data->set, params);
        Cell& cell = cells[{ratio, k}];
        cell.milliseconds.push_back(r.timings.total_s * 1e3);
        if (!r.status.ok()) {
          ++cell.failures_with_status;
          continue;
        }
        const double rot =
            geometry::rotation_distance(r.estimate.rotation, data->T_target_source.linear()) *
            180.0 / M_PI;
        const double trans = (r.estimate.translation - data->T_target_source.translation()).norm();
        cell.rotation_deg.push_back(rot);
        cell.translation.push_back(trans);
        const bool scale_ok =
            !args.estimate_scale || std::abs(r.estimate.scale / args.scale - 1.0) < 0.01;
        if (rot < 1.0 && trans < 0.01 * extent && scale_ok) ++cell.successes;
      }
      progress.update(++done);
    }
  }
  progress.finish();

  if (args.json) {
    io::Json rows = io::Json::array();
    for (const double ratio : args.outlier_ratios) {
      for (std::size_t k = 0; k < strategies.size(); ++k) {
        const Cell& cell = cells[{ratio, k}];
        io::Json j = io::Json::object();
        j["outlier_ratio"] = ratio;
        j["strategy"] = is_oracle[k] ? std::string("oracle") : strategies[k].to_string();
        j["trials"] = args.trials;
        j["success_rate"] = double(cell.successes) / args.trials;
        j["failed_with_status"] = cell.failures_with_status;
        j["median_rotation_error_deg"] = median(cell.rotation_deg);
        j["median_translation_error"] = median(cell.translation);
        j["median_ms"] = median(cell.milliseconds);
        j["max_ms"] = *std::max_element(cell.milliseconds.begin(), cell.milliseconds.end());
        rows.push_back(j);
      }
    }
    io::Json out = io::Json::object();
    out["n"] = args.n;
    out["noise_sigma"] = args.noise_sigma;
    out["noise_bound"] = 5.5 * args.noise_sigma;
    out["scale"] = args.scale;
    out["rows"] = rows;
    print_json(out);
    return kExitOk;
  }
  std::cout << "N = " << args.n << ", sigma = " << args.noise_sigma << ", noise bound "
            << 5.5 * args.noise_sigma << ", " << args.trials << " trials per cell (seeds "
            << args.seed << ".." << args.seed + args.trials - 1 << ")"
            << (args.estimate_scale ? ", similarity (scale " + format_number(args.scale) + ")" : "")
            << "; success = rotation < 1 deg and translation < 1% of the cloud size\n";
  std::vector<std::string> header = {"strategy"};
  for (const double ratio : args.outlier_ratios) {
    header.push_back(fixed(100 * ratio, 0) + "% ok");
    header.push_back("ms");
  }
  Table table(header);
  for (std::size_t k = 0; k < strategies.size(); ++k) {
    std::vector<std::string> row = {is_oracle[k] ? std::string("oracle")
                                                 : strategies[k].to_string()};
    for (const double ratio : args.outlier_ratios) {
      const Cell& cell = cells[{ratio, k}];
      row.push_back(fixed(100.0 * cell.successes / args.trials, 0) + "%");
      row.push_back(fixed(median(cell.milliseconds), 2));
    }
    table.add_row(row);
  }
  std::cout << table.to_string();
  return kExitOk;
}

}  // namespace

void add_bench_match_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "bench-match", "Success rate and time of registration strategies vs outlier ratio");
  auto args = std::make_shared<BenchMatchArgs>();
  cmd->add_option("--n", args->n, "Correspondences per problem")->capture_default_str();
  cmd->add_option("--outlier-ratios", args->outlier_ratios, "Outlier ratios")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--strategies", args->strategies, "Strategies (comma-separated)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--trials", args->trials, "Seeded trials per cell")->capture_default_str();
  cmd->add_option("--noise", args->noise_sigma, "Per-axis noise sigma (unit cube)")
      ->capture_default_str();
  cmd->add_option("--scale", args->scale, "Similarity scale of the generated problems")
      ->capture_default_str();
  cmd->add_flag("--estimate-scale", args->estimate_scale, "Estimate the scale");
  cmd->add_option("--seed", args->seed, "First seed")->capture_default_str();
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->callback([&action, args] { action = [args] { return run_bench_match(*args); }; });
}

}  // namespace concord::cli
