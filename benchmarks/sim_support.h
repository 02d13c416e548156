// What the benchmarks on simulated radar scans share: a simulated drive with `--set` overrides,
// and the keyframe submap radar odometry matches against, built from the ground truth.
#pragma once

#include <Eigen/Geometry>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "concord/radar/measurement_model.h"
#include "concord/radar_gicp/gicp.h"
#include "concord/sim/simulator.h"

namespace concord::bench {

// One `--set name=value` argument appended to `sets`; false (after printing why) when it has no
// '='.
inline bool add_override(const std::string& name_value,
                         std::vector<std::pair<std::string, std::string>>& sets) {
  const std::size_t eq = name_value.find('=');
  if (eq == std::string::npos) {
    std::fprintf(stderr, "error: --set takes name=value\n");
    return false;
  }
  sets.emplace_back(name_value.substr(0, eq), name_value.substr(eq + 1));
  return true;
}

// Arguments that are all "--name value" pairs: `--set name=value` goes to `sets` (add_override),
// every other pair to handle(name, value), which returns false for a name it does not know. False,
// after printing why, when an option has no value, is unknown, or a --set has no '='.
template <typename Handle>
bool parse_options(int argc, char** argv, std::vector<std::pair<std::string, std::string>>& sets,
                   const Handle& handle) {
  for (int i = 1; i < argc; i += 2) {
    const std::string name = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "error: %s needs a value\n", name.c_str());
      return false;
    }
    const std::string value = argv[i + 1];
    if (name == "--set") {
      if (!add_override(value, sets)) return false;
    } else if (!handle(name, value)) {
      std::fprintf(stderr, "error: unknown option %s\n", name.c_str());
      return false;
    }
  }
  return true;
}

// simulate_open_pit after the `--set name=value` overrides; on failure prints the error and
// returns the exit code (2: a bad override, 1: the simulation failed) in *exit_code.
inline Result<sim::SimulatedSequence> simulate_with_overrides(
    sim::SimParams params, const std::vector<std::pair<std::string, std::string>>& sets,
    int* exit_code) {
  for (const auto& [name, value] : sets) {
    if (Status st = params.set(name, value); !st.ok()) {
      std::fprintf(stderr, "error: %s\n", st.message().c_str());
      *exit_code = 2;
      return st;
    }
  }
  Result<sim::SimulatedSequence> seq = sim::simulate_open_pit(params);
  if (!seq.ok()) {
    std::fprintf(stderr, "error: %s\n", seq.status().message().c_str());
    *exit_code = 1;
  }
  return seq;
}

// Scans k - (n - 1) step, ..., k - step, k (those that exist, oldest first) moved into scan k's
// frame by the ground truth, each detection with its measurement covariance rotated along.
inline Result<radar_gicp::PreparedCloud> submap_target(const sim::SimulatedSequence& seq, int k,
                                                       int n, int step,
                                                       const radar_gicp::CovarianceParams& cp) {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Matrix3d> covariances;
  const Eigen::Isometry3d world_to_k =
      seq.groundtruth[static_cast<std::size_t>(k)].T_world_sensor.inverse();
  for (int m = n - 1; m >= 0; --m) {
    if (k - m * step < 0) continue;
    const std::size_t j = static_cast<std::size_t>(k - m * step);
    const Eigen::Isometry3d k_from_j = world_to_k * seq.groundtruth[j].T_world_sensor;
    for (const Eigen::Vector3d& q : seq.scans[j].points) {
      points.push_back(k_from_j * q);
      covariances.push_back(k_from_j.linear() * radar::measurement_covariance(q, cp.noise) *
                            k_from_j.linear().transpose());
    }
  }
  return radar_gicp::prepare_points(std::move(points), std::move(covariances), cp);
}

}  // namespace concord::bench
