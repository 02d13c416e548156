// Are GICP's per-point covariances the size of the residuals they weigh? At the ground-truth pose,
// every match of a simulated scan against its keyframe submap (static scene only: no ghosts,
// clutter or trucks) has a residual e = q - p whose squared Mahalanobis distance
// d^2 = e^T (C_p + C_q)^-1 e follows chi2(3) when the covariances describe it: mean 3, and
// 5% / 0.1% beyond 7.81 / 16.27. Split along the target's normal (chi2(1), mean 1) and within its
// plane (chi2(2), mean 2), it shows which part of the covariance is too large or too small. This is
// what the priors' weights and the prediction gate's chi2 bound take for granted (method.md
// "In-plane variance"; docs/benchmarks.md).
//
// The second half registers each pair (plain GICP, initial guess the truth perturbed by 0.1 m and
// 0.5 deg) and compares the error with the covariance GICP reports from its Hessian: the mean of
// e^T Sigma^-1 e over the pairs is 6 when the matches' errors are independent and their
// covariances right, larger when neighbouring matches share their errors.
//
//   build/bin/covariance_calibration [--seeds N] [--keyframes N] [--keyframe-step K]
//                                    [--gate M] [--set name=value ...]
//
// Submap: N scans K frames apart up to the scan before the source (odometry: 10 keyframes 2 m
// apart, about 3 frames at the simulator's speed), moved by the ground truth. One row per in-plane
// variance model (CovarianceParams::in_plane), all with the radar measurement covariance added,
// as odometry does.
#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "concord/core/random.h"
#include "concord/geometry/se3.h"
#include "concord/radar/measurement_model.h"
#include "concord/radar_gicp/gicp.h"
#include "concord/radar_gicp/point_covariance.h"
#include "concord/sim/simulator.h"
#include "sim_support.h"

using namespace concord;

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

struct Calibration {
  double sum_nees = 0, sum_trans_error2 = 0;
  std::size_t poses = 0;
  double sum_total = 0, sum_normal = 0, sum_plane = 0;
  std::size_t matches = 0, beyond_95 = 0, beyond_999 = 0;
  void add(const Eigen::Vector3d& e, const Eigen::Matrix3d& s, const Eigen::Vector3d& normal) {
    const Eigen::LLT<Eigen::Matrix3d> llt(s);
    if (llt.info() != Eigen::Success) return;
    const double d2 = e.dot(llt.solve(e));
    ++matches;
    sum_total += d2;
    beyond_95 += d2 > 7.81 ? 1 : 0;
    beyond_999 += d2 > 16.27 ? 1 : 0;
    // Normal part: e_n^2 / (n^T S n); in-plane part: e's projection whitened by S's 2x2 block in
    // an orthonormal basis of the plane.
    const Eigen::Vector3d n = normal.normalized();
    const Eigen::Vector3d t1 = n.unitOrthogonal();
    const Eigen::Vector3d t2 = n.cross(t1);
    sum_normal += e.dot(n) * e.dot(n) / n.dot(s * n);
    Eigen::Matrix<double, 3, 2> basis;
    basis << t1, t2;
    const Eigen::Matrix2d s_plane = basis.transpose() * s * basis;
    const Eigen::Vector2d e_plane = basis.transpose() * e;
    sum_plane += e_plane.dot(s_plane.ldlt().solve(e_plane));
  }
  void print(const std::string& name) const {
    const double m = static_cast<double>(matches);
    std::printf("| %s | %zu | %.2f | %.2f | %.2f | %.2f%% | %.3f%% | %zu | %.1f | %.3f |\n",
                name.c_str(), matches, sum_total / m, sum_normal / m, sum_plane / m,
                100.0 * beyond_95 / m, 100.0 * beyond_999 / m, poses,
                sum_nees / static_cast<double>(poses),
                std::sqrt(sum_trans_error2 / static_cast<double>(poses)));
  }
};

}  // namespace

int main(int argc, char** argv) {
  int seeds = 5, keyframes = 10, step = 3;
  double gate = 1.0;
  std::vector<std::pair<std::string, std::string>> sets;
  const bool parsed =
      bench::parse_options(argc, argv, sets, [&](const std::string& a, const std::string& v) {
        if (a == "--seeds") {
          seeds = std::atoi(v.c_str());
        } else if (a == "--keyframes") {
          keyframes = std::atoi(v.c_str());
        } else if (a == "--keyframe-step") {
          step = std::atoi(v.c_str());
        } else if (a == "--gate") {
          gate = std::atof(v.c_str());
        } else {
          return false;
        }
        return true;
      });
  if (!parsed) return 2;
  if (seeds < 1 || keyframes < 1 || step < 1 || !(gate > 0.0)) {
    std::fprintf(stderr, "error: --seeds, --keyframes, --keyframe-step and --gate must be > 0\n");
    return 2;
  }
  const std::vector<radar_gicp::InPlaneVariance> models{
      radar_gicp::InPlaneVariance::kNeighbourhoodSpread,
      radar_gicp::InPlaneVariance::kNearestSample};
  std::vector<Calibration> results(models.size());
  for (int seed = 1; seed <= seeds; ++seed) {
    sim::SimParams p;
    p.seed = static_cast<std::uint64_t>(seed);
    p.frames = 200;
    p.radar.ghost_rate = 0.0;
    p.radar.clutter_rate = 0.0;
    p.radar.trucks = 0;
    int exit_code = 0;
    const Result<sim::SimulatedSequence> seq = bench::simulate_with_overrides(p, sets, &exit_code);
    if (!seq.ok()) return exit_code;
    for (std::size_t m = 0; m < models.size(); ++m) {
      Rng rng(static_cast<std::uint64_t>(seed) * 7919);  // the same perturbations for every model
      radar_gicp::CovarianceParams cp;
      cp.add_measurement = true;
      cp.in_plane = models[m];
      cp.noise = radar::RadarNoise::from_degrees(p.radar.sigma_range_m, p.radar.sigma_azimuth_deg,
                                                 p.radar.sigma_elevation_deg);
      for (int k = (keyframes - 1) * step; k + 1 < p.frames; k += 5) {
        const auto source =
            radar_gicp::prepare_cloud(seq->scans[static_cast<std::size_t>(k + 1)], cp);
        const auto target = bench::submap_target(*seq, k, keyframes, step, cp);
        if (!source.ok() || !target.ok()) continue;
        const Eigen::Isometry3d truth =
            seq->groundtruth[static_cast<std::size_t>(k)].T_world_sensor.inverse() *
            seq->groundtruth[static_cast<std::size_t>(k + 1)].T_world_sensor;
        const Eigen::Matrix3d r = truth.linear();
        geometry::Vector6d perturbation;
        for (int d = 0; d < 3; ++d) perturbation[d] = 0.1 / std::sqrt(3.0) * rng.normal();
        for (int d = 3; d < 6; ++d)
          perturbation[d] = 0.5 * kRadPerDeg / std::sqrt(3.0) * rng.normal();
        const radar_gicp::GicpResult aligned =
            radar_gicp::align(*source, *target, truth * geometry::se3_from_vector(perturbation),
                              radar_gicp::GicpParams{});
        if (aligned.status.ok() && !aligned.degenerate) {
          // The error in GICP's tangent space: t <- t + R dt, R <- R exp(dtheta).
          geometry::Vector6d e;
          e.head<3>() =
              r.transpose() * (aligned.T_target_source.translation() - truth.translation());
          e.tail<3>() = geometry::so3_log(r.transpose() * aligned.T_target_source.linear());
          results[m].sum_nees += e.dot(aligned.covariance.ldlt().solve(e));
          results[m].sum_trans_error2 += e.head<3>().squaredNorm();
          ++results[m].poses;
        }
        for (std::size_t i = 0; i < source->size(); ++i) {
          const Eigen::Vector3d p_in_target = truth * source->points[i];
          const geometry::Neighbor nn = target->tree.nearest(p_in_target, gate);
          if (nn.index == UINT32_MAX || target->normals[nn.index].isZero()) continue;
          results[m].add(target->points[nn.index] - p_in_target,
                         r * source->covariances[i] * r.transpose() + target->covariances[nn.index],
                         target->normals[nn.index]);
        }
      }
    }
  }
  std::printf(
      "| in-plane variance | matches | mean d^2 (3) | normal (1) | in-plane (2) | > 7.81 (5%%) | "
      "> 16.27 (0.1%%) | pairs | pose NEES (6) | translation RMSE m |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  for (std::size_t m = 0; m < models.size(); ++m) {
    results[m].print(std::string(radar_gicp::to_string(models[m])));
  }
  return 0;
}
