// `concord match` — registration from putative 3D correspondences (DESIGN.md §6):
//   concord match (--correspondences FILE | --source-points A --target-points B |
//                  --teaser-benchmark DIR) [--strategy STR | --invariant I --solver S
//                  --epsilon E] [--noise-bound B] [--estimate-scale] [--gt FILE] [--json]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <iostream>
#include <limits>

#include "cli_common.h"
#include "concord/geometry/se3.h"
#include "concord/registration/correspondence_io.h"
#include "concord/registration/registration.h"
#include "table.h"

namespace concord::cli {
namespace {

struct MatchArgs {
  std::string correspondences, source_points, target_points, teaser_benchmark, gt;
  std::string strategy, invariant = "euclidean", solver = "exact";
  double epsilon = 0.0, tau = 0.0, noise_bound = 0.0, time_limit_s = 0.0;
  long long ransac_iterations = 10000;
  std::uint64_t seed = 0;
  int threads = 1;
  bool estimate_scale = false, no_covariance = false, json = false;
};

// The default strategy: the PCM stage built from --invariant/--solver/--epsilon|--tau, then
// GNC-TLS on the clique (a clique can hold a few outliers that agree with every inlier
// distance; GNC-TLS at the noise bound removes them, as TEASER++ does after its clique).
std::string default_strategy(const MatchArgs& args) {
  std::string text = "pcm:" + args.invariant + ":" + args.solver;
  const double threshold = args.invariant == "mahalanobis" ? args.tau : args.epsilon;
  if (threshold > 0.0) text += ":" + format_number(threshold);
  return text + "+gnc:tls";
}

// 1% of the target's bounding-box diagonal: a guess for data whose noise the user did not give.
double guessed_noise_bound(const CorrespondenceSet& set) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Eigen::Vector3d& q : set.target) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return std::max(0.01 * (hi - lo).norm(), 1e-9);
}

int run_match(const MatchArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const int inputs = !args.correspondences.empty() + !args.teaser_benchmark.empty() +
                     (!args.source_points.empty() || !args.target_points.empty());
  if (inputs != 1) {
    return report_error(
        "give exactly one input: --correspondences FILE, --source-points A --target-points B, "
        "or --teaser-benchmark DIR");
  }
  if (args.source_points.empty() != args.target_points.empty()) {
    return report_error("--source-points and --target-points go together");
  }
  CorrespondenceSet set;
  std::optional<geometry::Similarity> truth;
  double noise_bound = args.noise_bound;
  std::string input;
  if (!args.correspondences.empty()) {
    Result<CorrespondenceSet> read = registration::read_correspondences(args.correspondences);
    if (!read.ok()) return report_error(read.status());
    set = std::move(*read);
    input = args.correspondences;
  } else if (!args.source_points.empty()) {
    Result<CorrespondenceSet> read =
        registration::read_point_pairs(args.source_points, args.target_points);
    if (!read.ok()) return report_error(read.status());
    set = std::move(*read);
    input = args.source_points + " + " + args.target_points;
  } else {
    Result<registration::TeaserBenchmark> bench =
        registration::read_teaser_benchmark(args.teaser_benchmark);
    if (!bench.ok()) return report_error(bench.status());
    set = std::move(bench->set);
    truth = bench->ground_truth;
    if (noise_bound <= 0.0) noise_bound = bench->noise_bound;
    input = args.teaser_benchmark;
  }
  if (!args.gt.empty()) {
    Result<geometry::Similarity> gt = registration::read_similarity(args.gt);
    if (!gt.ok()) return report_error(gt.status());
    truth = *gt;
  }
  const std::string strategy_text = args.strategy.empty() ? default_strategy(args) : args.strategy;
  Result<RejectionStrategy> strategy = RejectionStrategy::parse(strategy_text);
  if (!strategy.ok()) {
    return report_error(strategy.status().message() + "; registration accepts " +
                        registration::registration_strategy_forms());
  }
  if (noise_bound <= 0.0 && args.epsilon > 0.0) noise_bound = 0.5 * args.epsilon;
  if (noise_bound <= 0.0 && !set.empty()) {
    noise_bound = guessed_noise_bound(set);
    report_warning("no --noise-bound given: using " + format_number(noise_bound) +
                   " (1% of the target extent); pass the largest inlier residual you expect");
  }

  registration::RegistrationParams params;
  params.strategy = *strategy;
  params.noise_bound = noise_bound;
  params.estimate_scale = args.estimate_scale;
  if (args.tau > 0.0) params.mahalanobis_tau = args.tau;
  params.clique_time_limit_s = args.time_limit_s;
  params.ransac_max_iterations = args.ransac_iterations;
  params.seed = args.seed;
  params.threads = args.threads;
  params.compute_covariance = !args.no_covariance;
  const registration::RegistrationResult r = registration::register_correspondences(set, params);
  if (!r.status.ok()) return report_error(input + ": " + r.status.message());
  if (r.clique_time_limit_hit) {
    report_warning("the clique solver hit --time-limit: the clique is the best found, not proven");
  }
  if (r.ransac_hit_iteration_limit) {
    report_warning("ransac stopped at its iteration limit before reaching 99.9% confidence");
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Against ground truth: pose errors and the truth's inliers (residual within the bound).
  double rot_err = 0, trans_err = 0, scale_err = 0, precision = 0, recall = 0;
  std::size_t truth_inliers = 0;
  if (truth) {
    rot_err = geometry::rotation_distance(r.estimate.rotation, truth->rotation) * 180.0 / M_PI;
    trans_err = (r.estimate.translation - truth->translation).norm();
    scale_err = r.estimate.scale - truth->scale;
    std::vector<bool> is_inlier(set.size());
    for (std::size_t i = 0; i < set.size(); ++i) {
      is_inlier[i] = (set.target[i] - truth->apply(set.source[i])).norm() <= noise_bound;
      truth_inliers += is_inlier[i];
    }
    std::size_t hits = 0;
    for (const std::size_t i : r.inliers) hits += is_inlier[i];
    precision = r.inliers.empty() ? 0.0 : double(hits) / double(r.inliers.size());
    recall = truth_inliers == 0 ? 0.0 : double(hits) / double(truth_inliers);
  }

  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = r.estimate.rotation;
  m.topRightCorner<3, 1>() = r.estimate.translation;
  if (args.json) {
    io::Json out = io::Json::object();
    io::Json matrix = io::Json::array();
    for (int k = 0; k < 16; ++k) matrix.push_back(m(k / 4, k % 4));
    out["T_target_source"] = matrix;
    if (args.estimate_scale) out["scale"] = r.estimate.scale;
    out["inliers"] = io::Json::array_of(r.inliers);
    out["seconds"] = seconds;
    out["correspondences"] = set.size();
    out["strategy"] = params.strategy.to_string();
    out["noise_bound"] = noise_bound;
    if (r.covariance.size() > 0) {
      io::Json cov = io::Json::array();
      for (Eigen::Index i = 0; i < r.covariance.rows(); ++i) {
        for (Eigen::Index j = 0; j < r.covariance.cols(); ++j) cov.push_back(r.covariance(i, j));
      }
      out["covariance"] = cov;
    }
    if (params.strategy.pcm) {
      out["graph_density"] = r.graph_density;
      out["clique_proven_optimal"] = r.clique_proven_optimal;
    }
    if (params.strategy.ransac) out["ransac_iterations"] = r.ransac_iterations;
    if (args.estimate_scale && params.strategy.pcm) out["scale_hypotheses"] = r.scale_hypotheses;
    io::Json timings = io::Json::object();
    timings["scale"] = r.timings.scale_s;
    timings["graph"] = r.timings.graph_s;
    timings["clique"] = r.timings.clique_s;
    timings["ransac"] = r.timings.ransac_s;
    timings["gnc"] = r.timings.gnc_s;
    timings["refine"] = r.timings.refine_s;
    timings["total"] = r.timings.total_s;
    out["timings"] = timings;
    if (truth) {
      out["rotation_error_deg"] = rot_err;
      out["translation_error"] = trans_err;
      if (args.estimate_scale) out["scale_error"] = scale_err;
      out["truth_inliers"] = truth_inliers;
      out["inlier_precision"] = precision;
      out["inlier_recall"] = recall;
    }
    print_json(out);
    return kExitOk;
  }
  std::cout << params.strategy.to_string() << ": " << r.inliers.size() << " of " << set.size()
            << " correspondences kept, " << fixed(seconds * 1e3, 2) << " ms (registration "
            << fixed(r.timings.total_s * 1e3, 2) << " ms)\n";
  if (args.estimate_scale) std::cout << "scale " << fixed(r.estimate.scale, 6) << "\n";
  std::cout << "T_target_source (rotation and translation):\n";
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) std::cout << (col ? " " : "  ") << fixed(m(row, col), 6);
    std::cout << "\n";
  }
  if (truth) {
    std::cout << "vs ground truth: rotation " << fixed(rot_err, 4) << " deg, translation "
              << fixed(trans_err, 5);
    if (args.estimate_scale) std::cout << ", scale " << fixed(scale_err, 5);
    std::cout << "; inliers precision " << fixed(precision, 3) << " recall " << fixed(recall, 3)
              << " (" << truth_inliers << " within the noise bound)\n";
  }
  return kExitOk;
}

}  // namespace

void add_match_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("match", "Registration from putative 3D correspondences");
  auto args = std::make_shared<MatchArgs>();
  cmd->add_option("--correspondences", args->correspondences,
                  "File of rows xs ys zs xt yt zt [sigma_s sigma_t | 2 x 9 covariance entries]");
  cmd->add_option("--source-points", args->source_points,
                  "Row-matched source points (.ply, .pcd or x y z rows)");
  cmd->add_option("--target-points", args->target_points, "Row-matched target points");
  cmd->add_option("--teaser-benchmark", args->teaser_benchmark,
                  "TEASER++ benchmark folder (src.ply, dst.ply, parameters.txt, *_ref.csv)");
  cmd->add_option("--strategy", args->strategy,
                  "Rejection strategy (default: pcm:<invariant>:<solver>[:<threshold>]+gnc:tls)");
  cmd->add_option("--invariant", args->invariant, "euclidean | mahalanobis (default strategy)")
      ->check(CLI::IsMember({"euclidean", "mahalanobis"}))
      ->capture_default_str();
  cmd->add_option("--solver", args->solver, "Clique solver (default strategy)")
      ->capture_default_str();
  cmd->add_option("--epsilon", args->epsilon,
                  "Euclidean invariant threshold (default: 2 x noise bound)");
  cmd->add_option("--tau", args->tau, "Mahalanobis invariant threshold on z^2 (default 6.63)");
  cmd->add_option("--noise-bound", args->noise_bound,
                  "Largest inlier residual |q - (sRp + t)| (default: the benchmark's, epsilon/2, "
                  "or 1% of the target extent with a warning)");
  cmd->add_flag("--estimate-scale", args->estimate_scale,
                "Similarity registration: also estimate s in q = s R p + t");
  cmd->add_option("--gt", args->gt, "Ground truth: 3x4 or 4x4 matrix [sR | t], row-major");
  cmd->add_option("--time-limit", args->time_limit_s, "Clique time limit in s (0 = none)")
      ->capture_default_str();
  cmd->add_option("--ransac-iterations", args->ransac_iterations,
                  "RANSAC iteration cap when the strategy gives none")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "RANSAC seed")->capture_default_str();
  cmd->add_option("--threads", args->threads, "Threads for graph and clique (0 = all)")
      ->capture_default_str();
  cmd->add_flag("--no-covariance", args->no_covariance, "Skip the 6x6 (7x7) covariance");
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->callback([&action, args] { action = [args] { return run_match(*args); }; });
}

}  // namespace concord::cli
