// Radar scan pairs from the simulator with controlled outlier rates: each rejection strategy's
// relative-pose error against ground truth (issue #5: "with 0/30/60% gross outliers and
// anisotropic radar noise, gicp-pcm recovers the pose better than plain GICP and than the best
// M-estimator").
//
//   build/bin/radar_pairs [--seeds N] [--frames-apart K] [--strategies S1,S2,...] [--stages]
//                         [--repeat R] [--association-sigma S] [--target-scans N]
//                         [--guess-noise M,DEG] [--set name=value ...]
//
// --repeat R registers every pair R times and keeps each stage's fastest run (the result is the
// same every time: registration is deterministic), which takes most of a shared machine's noise
// out of the ms columns; the simulation, not the registration, is most of the run time otherwise.
//
// --target-scans N registers each scan against the N scans up to its target frame, moved there
// by the ground truth (the keyframe submap of radar odometry) instead of one scan.
//
// --guess-noise M,DEG scales the initial guess's perturbation (default 0.5 m, 1 deg, as norms in
// expectation); 0,0 starts at the ground truth, which shows where each cost's minimum lies.
//
// --set name=value overrides a simulator parameter (`concord simulate --list`) after the level's
// outlier rates, e.g. radar.sigma_elevation_deg=0.1.
//
// --association-sigma S sets GicpParams::association_sigma_m (the mahalanobis invariant's
// association term, default 0.25 m) for every strategy.
//
// --stages adds a table of where each strategy's time goes (medians over the pairs): preparing
// both clouds, association, consistency graph, clique, Ceres solves, ICP iterations, with the
// mean number of detections per scan.
//
// For each outlier level the simulator's ghost and clutter rates are set equal to
// r = f / (2 (1 - f)), which makes the expected outlier fraction f with no trucks; the levels
// with trucks add their moving detections on top. At 50% a scan has about 500 detections, the
// size issue #5's speed target names. Pairs (k, k + K) every 10 frames of a 60-frame
// drive per seed; initial guess = ground-truth relative pose perturbed by 0.5 m and 1 deg (an
// odometry prediction); clouds get k-NN plane covariances plus the radar measurement covariance.
// `ms median`: preparing both clouds (k-d trees, covariances) plus the registration, one thread
// (issue #5's speed target: GICP + PCM on one radar scan pair under 5 ms). Means are given with
// their standard error (±); the `initial guess` row is the perturbed guess's own error.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "concord/core/random.h"
#include "concord/geometry/se3.h"
#include "concord/radar/measurement_model.h"
#include "concord/radar_gicp/gicp.h"
#include "concord/sim/simulator.h"
#include "sim_support.h"

using namespace concord;

namespace {

struct Errors {
  std::vector<double> trans, rot, ms;  // ms: both clouds' preparation + the registration
  std::vector<double> prepare_ms, association_ms, graph_ms, clique_ms, solve_ms, iterations;
  std::vector<double> points;  // detections in the pair's two scans, mean
  int failures = 0;
};

std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    if (comma > start) out.push_back(list.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}

// Standard error of the mean: what tells two strategies' means apart over this many pairs.
double standard_error(const std::vector<double>& v) {
  if (v.size() < 2) return NAN;
  const double m = mean(v);
  double ss = 0.0;
  for (const double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
}

// The name of the reference row: the initial guess's own error, which registration must beat.
constexpr const char* kInitialGuess = "initial guess";

// Appends the translation (m) and rotation (deg) error of `estimate` against `truth`.
void add_pose_error(Errors& e, const Eigen::Isometry3d& truth, const Eigen::Isometry3d& estimate) {
  const Eigen::Isometry3d err = truth.inverse() * estimate;
  e.trans.push_back(err.translation().norm());
  e.rot.push_back(geometry::rotation_angle(err.linear()) * 180 / std::numbers::pi);
}

// One row of the error table; `failed` and `ms` are "-" for the initial guess.
void print_error_row(const char* level, double measured_pct, const std::string& name,
                     const Errors& e, const std::string& failed, const std::string& ms) {
  std::printf("| %s | %.0f%% | %s | %zu | %s | %.3f±%.3f | %.3f | %.3f±%.3f | %s |\n", level,
              measured_pct, name.c_str(), e.trans.size() + static_cast<std::size_t>(e.failures),
              failed.c_str(), mean(e.trans), standard_error(e.trans), median(e.trans), mean(e.rot),
              standard_error(e.rot), ms.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 5, apart = 3, repeat = 1, target_scans = 1;
  double guess_noise_m = 0.5, guess_noise_deg = 1.0;
  std::vector<std::pair<std::string, std::string>> sets;  // simulator overrides
  double association_sigma = radar_gicp::GicpParams{}.association_sigma_m;
  bool stages = false;
  std::string strategy_list;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--stages") {
      stages = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "error: %s needs a value\n", a.c_str());
      return 2;
    }
    if (a == "--seeds") {
      seeds = std::atoi(argv[++i]);
    } else if (a == "--frames-apart") {
      apart = std::atoi(argv[++i]);
    } else if (a == "--guess-noise") {
      const std::vector<std::string> v = split_list(argv[++i]);
      if (v.size() != 2) {
        std::fprintf(stderr, "error: --guess-noise takes M,DEG\n");
        return 2;
      }
      guess_noise_m = std::atof(v[0].c_str());
      guess_noise_deg = std::atof(v[1].c_str());
    } else if (a == "--set") {
      if (!bench::add_override(argv[++i], sets)) return 2;
    } else if (a == "--target-scans") {
      target_scans = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--repeat") {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--association-sigma") {
      association_sigma = std::atof(argv[++i]);
    } else if (a == "--strategies") {
      strategy_list = argv[++i];
    } else {
      std::fprintf(stderr, "error: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  std::vector<std::string> strategies{"none",
                                      "mest:huber",
                                      "mest:cauchy",
                                      "mest:gm",
                                      "mest:tukey",
                                      "pcm:euclidean:exact",
                                      "pcm:mahalanobis:exact",
                                      "pcm:mahalanobis:greedy",
                                      "pcm:mahalanobis:exact+mest:cauchy"};
  if (!strategy_list.empty()) strategies = split_list(strategy_list);
  for (const std::string& s : strategies) {
    if (const Result<RejectionStrategy> parsed = RejectionStrategy::parse(s); !parsed.ok()) {
      std::fprintf(stderr, "error: %s\n", parsed.status().message().c_str());
      return 2;
    }
  }
  std::string stage_rows;
  struct Level {
    const char* name;
    double fraction;
    int trucks;
  };
  const std::vector<Level> levels{
      {"0%", 0.0, 0}, {"30%", 0.3, 0}, {"50%", 0.5, 0}, {"60%", 0.6, 0}, {"30%+trucks", 0.3, 6}};
  std::printf(
      "| outliers | measured | strategy | pairs | failed | trans mean m | trans median m | "
      "rot mean deg | ms median |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const Level& level : levels) {
    std::map<std::string, Errors> errors;
    double outlier_sum = 0.0;
    for (int seed = 1; seed <= seeds; ++seed) {
      sim::SimParams p;
      p.seed = static_cast<std::uint64_t>(seed);
      p.frames = 60;
      const double r = level.fraction / (2.0 * (1.0 - level.fraction));
      p.radar.ghost_rate = r;
      p.radar.clutter_rate = r;
      p.radar.trucks = level.trucks;
      int exit_code = 0;
      const Result<sim::SimulatedSequence> seq =
          bench::simulate_with_overrides(p, sets, &exit_code);
      if (!seq.ok()) return exit_code;
      const sim::SimStats& st = seq->stats;
      outlier_sum += double(st.ghost_count + st.clutter_count + st.dynamic_count) / st.detections;
      radar_gicp::CovarianceParams cp;
      cp.add_measurement = true;
      cp.noise = radar::RadarNoise::from_degrees(p.radar.sigma_range_m, p.radar.sigma_azimuth_deg,
                                                 p.radar.sigma_elevation_deg);
      Rng rng(static_cast<std::uint64_t>(seed) * 7919);
      for (int k = target_scans - 1; k + apart < p.frames; k += 10) {
        // Both clouds, `repeat` times, keeping the fastest time and the last clouds.
        Result<radar_gicp::PreparedCloud> source = invalid_argument("not prepared");
        Result<radar_gicp::PreparedCloud> target = invalid_argument("not prepared");
        double prepare_ms = INFINITY;
        for (int r = 0; r < repeat; ++r) {
          const auto prepare_start = std::chrono::steady_clock::now();
          source = radar_gicp::prepare_cloud(seq->scans[static_cast<std::size_t>(k + apart)], cp);
          target = target_scans == 1
                       ? radar_gicp::prepare_cloud(seq->scans[static_cast<std::size_t>(k)], cp)
                       : bench::submap_target(*seq, k, target_scans, 1, cp);
          prepare_ms = std::min(prepare_ms, std::chrono::duration<double, std::milli>(
                                                std::chrono::steady_clock::now() - prepare_start)
                                                .count());
        }
        if (!source.ok() || !target.ok()) continue;
        const Eigen::Isometry3d truth =
            seq->groundtruth[static_cast<std::size_t>(k)].T_world_sensor.inverse() *
            seq->groundtruth[static_cast<std::size_t>(k + apart)].T_world_sensor;
        geometry::Vector6d noise;
        for (int d = 0; d < 3; ++d) noise[d] = guess_noise_m / std::sqrt(3.0) * rng.normal();
        for (int d = 3; d < 6; ++d)
          noise[d] = (guess_noise_deg * std::numbers::pi / 180) / std::sqrt(3.0) * rng.normal();
        const Eigen::Isometry3d guess = truth * geometry::se3_from_vector(noise);
        add_pose_error(errors[kInitialGuess], truth, guess);
        for (const std::string& s : strategies) {
          radar_gicp::GicpParams gp;
          gp.strategy = *RejectionStrategy::parse(s);
          gp.max_correspondence_distance_m = 2.0;
          gp.association_sigma_m = association_sigma;
          radar_gicp::GicpResult res = radar_gicp::align(*source, *target, guess, gp);
          for (int r = 1; r < repeat; ++r) {
            const radar_gicp::GicpTimings again =
                radar_gicp::align(*source, *target, guess, gp).timings;
            radar_gicp::GicpTimings& best = res.timings;
            best.total_s = std::min(best.total_s, again.total_s);
            best.association_s = std::min(best.association_s, again.association_s);
            best.graph_s = std::min(best.graph_s, again.graph_s);
            best.clique_s = std::min(best.clique_s, again.clique_s);
            best.solve_s = std::min(best.solve_s, again.solve_s);
          }
          Errors& e = errors[s];
          if (!res.status.ok() && res.status.code() != StatusCode::kNotConverged) {
            ++e.failures;
            continue;
          }
          add_pose_error(e, truth, res.T_target_source);
          e.ms.push_back(prepare_ms + 1e3 * res.timings.total_s);
          e.prepare_ms.push_back(prepare_ms);
          e.association_ms.push_back(1e3 * res.timings.association_s);
          e.graph_ms.push_back(1e3 * res.timings.graph_s);
          e.clique_ms.push_back(1e3 * res.timings.clique_s);
          e.solve_ms.push_back(1e3 * res.timings.solve_s);
          e.iterations.push_back(res.iterations);
          e.points.push_back(0.5 * double(source->size() + target->size()));
        }
      }
    }
    const double measured_pct = 100.0 * outlier_sum / seeds;
    print_error_row(level.name, measured_pct, kInitialGuess, errors[kInitialGuess], "-", "-");
    for (const std::string& s : strategies) {
      const Errors& e = errors[s];
      char ms[32];
      std::snprintf(ms, sizeof ms, "%.2f", median(e.ms));
      print_error_row(level.name, measured_pct, s, e, std::to_string(e.failures), ms);
      char row[512];
      std::snprintf(row, sizeof row,
                    "| %s | %s | %.0f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f |\n",
                    level.name, s.c_str(), mean(e.points), median(e.ms), median(e.prepare_ms),
                    median(e.association_ms), median(e.graph_ms), median(e.clique_ms),
                    median(e.solve_ms), mean(e.iterations));
      stage_rows += row;
    }
  }
  if (stages) {
    std::printf(
        "\n| outliers | strategy | points | ms | prepare | association | graph | clique | solve | "
        "iterations |\n|---|---|---|---|---|---|---|---|---|---|\n%s",
        stage_rows.c_str());
  }
  return 0;
}
