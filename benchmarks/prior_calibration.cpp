// Are odometry's motion priors as certain as they say? GICP's covariances have their check in
// covariance_calibration; this program holds the other terms of the fusion against the ground
// truth of simulated drives (every outlier of the default scene present: the ego-velocity must
// find the static scene among ghosts, clutter and trucks) or of a sequence folder with
// groundtruth.txt, each computed by the same functions RadarOdometry uses, from ground-truth poses
// so that only the term's own error is measured:
//
//   Doppler displacement doppler_displacement_prior from the previous pose, with the ego-velocities
//                        of this and the previous scan: its translation against the true one
//   constant turn        extrapolate_motion from the two previous poses: its rotation against the
//                        true one, with constant_turn_prior's spread
//
// The ego-velocity itself is not compared: a ground truth of poses gives chords, not the
// instantaneous velocity the Doppler measures (on the simulator's rough road the two differ by
// 0.09 m/s, more than the fit's own error). In odometry the constant-turn prediction starts from
// estimated poses, whose errors add to the model's: --estimate (an odometry trajectory of the
// sequence, one pose per scan) adds a row for the turn predicted from it, against the true turn.
//
// For each: the mean NEES e^T Sigma^-1 e (3 when the covariance describes the error; larger: the
// term is over-confident and outweighs the others, smaller: it is under-weighted), the share
// beyond chi2(3)'s 95% bound 7.81, and per sensor axis (x forward, y left, z up) the mean error (a
// bias drifts: it adds up over a drive instead of averaging out), the RMS error and the RMS of the
// predicted sigma.
//
//   build/bin/prior_calibration [--seeds N | --sequence DIR [--estimate TUM]]
//                               [--doppler-model-sigma M] [--angular-acceleration A]
//                               [--set name=value ...]
//
// Defaults are odometry's (OdometryParams); the scan filter is the default one. Simulated drives:
// seeds 1..N of the default scene after the --set overrides (simulator parameters, `concord
// simulate --list`).
#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "concord/geometry/se3.h"
#include "concord/io/sequence.h"
#include "concord/io/trajectory.h"
#include "concord/radar_gicp/odometry.h"
#include "concord/sim/simulator.h"
#include "sim_support.h"

using namespace concord;

namespace {

struct TermCalibration {
  std::size_t samples = 0, beyond_95 = 0;
  double sum_nees = 0;
  Eigen::Vector3d sum_error = Eigen::Vector3d::Zero(), sum_error2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_variance = Eigen::Vector3d::Zero();
  // `e` and `covariance` in the scan's sensor frame.
  void add(const Eigen::Vector3d& e, const Eigen::Matrix3d& covariance) {
    const Eigen::LLT<Eigen::Matrix3d> llt(covariance);
    if (llt.info() != Eigen::Success) return;
    const double nees = e.dot(llt.solve(e));
    ++samples;
    sum_nees += nees;
    beyond_95 += nees > 7.81 ? 1 : 0;
    sum_error += e;
    sum_error2 += e.cwiseAbs2();
    sum_variance += covariance.diagonal();
  }
  void print(const char* name, const char* unit, double scale) const {
    if (samples == 0) {
      std::printf("| %s | 0 | - | - | - | - | - | %s |\n", name, unit);
      return;
    }
    const double n = static_cast<double>(samples);
    const Eigen::Vector3d mean = sum_error / n * scale;
    const Eigen::Vector3d rms = (sum_error2 / n).cwiseSqrt() * scale;
    const Eigen::Vector3d sigma = (sum_variance / n).cwiseSqrt() * scale;
    std::printf(
        "| %s | %zu | %.2f | %.1f%% | %.2g / %.2g / %.2g | %.2g / %.2g / %.2g | %.2g / %.2g / %.2g "
        "| %s |\n",
        name, samples, sum_nees / n, 100.0 * static_cast<double>(beyond_95) / n, mean.x(), mean.y(),
        mean.z(), rms.x(), rms.y(), rms.z(), sigma.x(), sigma.y(), sigma.z(), unit);
  }
};

Eigen::Matrix3d information_to_covariance(const Eigen::Matrix3d& sqrt_information) {
  return (sqrt_information.transpose() * sqrt_information).inverse();
}

struct Calibrations {
  TermCalibration displacement, turn, turn_estimated;
  std::size_t scans = 0, no_velocity = 0;
};

// One drive: scan(k) loads scan k (k < gt.size(), the ground truth one pose per scan); `estimate`
// (optional) an odometry trajectory at the same times.
template <typename LoadScan>
Status calibrate(const io::Trajectory& gt, const LoadScan& scan, const io::Trajectory* estimate,
                 const radar_gicp::OdometryParams& odometry, Calibrations& out) {
  std::optional<radar_gicp::EgoVelocity> previous;  // scan k - 1's estimate
  for (std::size_t k = 0; k < gt.size(); ++k) {
    const Result<PointCloud> cloud = scan(k);
    if (!cloud.ok()) return cloud.status();
    const Eigen::Isometry3d& pose = gt[k].T_world_sensor;
    const Eigen::Matrix3d r = pose.linear();
    std::optional<radar_gicp::VelocityPrediction> prediction;
    if (previous) {
      // As odometry gates it, with the rotation known.
      prediction = radar_gicp::VelocityPrediction{
          r.transpose() * gt[k - 1].T_world_sensor.linear() * previous->velocity,
          gt[k].time - gt[k - 1].time};
    }
    const Result<radar_gicp::FilteredScan> filtered =
        radar_gicp::filter_scan(*cloud, odometry.filter, true, prediction);
    ++out.scans;
    std::optional<radar_gicp::EgoVelocity> current;
    if (filtered.ok() && filtered->ego_velocity) current = filtered->ego_velocity;
    if (!current) ++out.no_velocity;
    if (k < 2) {
      previous = current;
      continue;
    }
    const Eigen::Isometry3d& last = gt[k - 1].T_world_sensor;
    const Eigen::Isometry3d predicted = radar_gicp::extrapolate_motion(
        gt[k - 2].T_world_sensor, gt[k - 2].time, last, gt[k - 1].time, gt[k].time);
    const double dt = gt[k].time - gt[k - 1].time;
    if (current) {
      const std::optional<radar_gicp::MotionPrior> prior = radar_gicp::doppler_displacement_prior(
          last.translation(), previous ? *previous : *current,
          previous ? last.linear() : predicted.linear(), *current, predicted.linear(), dt,
          odometry.doppler_model_sigma_m);
      if (prior) {
        // The residual at the truth, in the world frame, then in the scan's frame.
        const Eigen::Vector3d e = pose.translation() - prior->origin - r * prior->body_offset;
        out.displacement.add(
            r.transpose() * e,
            r.transpose() * information_to_covariance(prior->sqrt_information) * r);
      }
    }
    const radar_gicp::RotationPrior prior = radar_gicp::constant_turn_prior(
        predicted.linear(), dt, odometry.angular_acceleration_radps2);
    out.turn.add(geometry::so3_log(prior.rotation.toRotationMatrix().transpose() * r),
                 information_to_covariance(prior.sqrt_information));
    if (estimate) {
      // As odometry uses it: extrapolated from the estimated poses; its error is that of the
      // predicted turn since the last pose against the true one.
      const io::Trajectory& est = *estimate;
      const Eigen::Isometry3d from_estimate =
          radar_gicp::extrapolate_motion(est[k - 2].T_world_sensor, est[k - 2].time,
                                         est[k - 1].T_world_sensor, est[k - 1].time, est[k].time);
      const Eigen::Matrix3d turn_predicted =
          est[k - 1].T_world_sensor.linear().transpose() * from_estimate.linear();
      const Eigen::Matrix3d turn_true = last.linear().transpose() * r;
      out.turn_estimated.add(geometry::so3_log(turn_predicted.transpose() * turn_true),
                             information_to_covariance(prior.sqrt_information));
    }
    previous = current;
  }
  return ok_status();
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 5;
  std::string sequence_dir, estimate_path;
  radar_gicp::OdometryParams odometry;
  std::vector<std::pair<std::string, std::string>> sets;
  const bool parsed =
      bench::parse_options(argc, argv, sets, [&](const std::string& a, const std::string& v) {
        if (a == "--seeds") {
          seeds = std::atoi(v.c_str());
        } else if (a == "--sequence") {
          sequence_dir = v;
        } else if (a == "--estimate") {
          estimate_path = v;
        } else if (a == "--doppler-model-sigma") {
          odometry.doppler_model_sigma_m = std::atof(v.c_str());
        } else if (a == "--angular-acceleration") {
          odometry.angular_acceleration_radps2 = std::atof(v.c_str());
        } else {
          return false;
        }
        return true;
      });
  if (!parsed) return 2;
  if (seeds < 1 || !(odometry.doppler_model_sigma_m > 0.0) ||
      !(odometry.angular_acceleration_radps2 > 0.0)) {
    std::fprintf(stderr,
                 "error: --seeds, --doppler-model-sigma and --angular-acceleration must be > 0\n");
    return 2;
  }
  if (!estimate_path.empty() && sequence_dir.empty()) {
    std::fprintf(stderr, "error: --estimate needs --sequence\n");
    return 2;
  }
  Calibrations calibrations;
  if (!sequence_dir.empty()) {
    const Result<io::Sequence> seq = io::Sequence::open(sequence_dir);
    if (!seq.ok()) {
      std::fprintf(stderr, "error: %s\n", seq.status().message().c_str());
      return 1;
    }
    if (!seq->groundtruth()) {
      std::fprintf(stderr, "error: %s has no groundtruth.txt\n", sequence_dir.c_str());
      return 1;
    }
    std::optional<io::Trajectory> estimate;
    if (!estimate_path.empty()) {
      Result<io::Trajectory> read = io::read_scan_poses(estimate_path, seq->times());
      if (!read.ok()) {
        std::fprintf(stderr, "error: %s\n", read.status().message().c_str());
        return 1;
      }
      estimate = std::move(*read);
    }
    const Status st = calibrate(
        *seq->groundtruth(), [&](std::size_t k) { return seq->load_scan(k); },
        estimate ? &*estimate : nullptr, odometry, calibrations);
    if (!st.ok()) {
      std::fprintf(stderr, "error: %s\n", st.message().c_str());
      return 1;
    }
  }
  for (int seed = 1; sequence_dir.empty() && seed <= seeds; ++seed) {
    sim::SimParams p;
    p.seed = static_cast<std::uint64_t>(seed);
    int exit_code = 0;
    const Result<sim::SimulatedSequence> seq = bench::simulate_with_overrides(p, sets, &exit_code);
    if (!seq.ok()) return exit_code;
    const Status st = calibrate(
        seq->groundtruth, [&](std::size_t k) { return Result<PointCloud>(seq->scans[k]); }, nullptr,
        odometry, calibrations);
    if (!st.ok()) {
      std::fprintf(stderr, "error: %s\n", st.message().c_str());
      return 1;
    }
  }
  std::printf("%zu scans, %zu without an ego-velocity\n\n", calibrations.scans,
              calibrations.no_velocity);
  std::printf(
      "| term | samples | mean NEES (3) | > 7.81 (5%%) | mean error x / y / z "
      "| RMS error x / y / z | RMS sigma x / y / z | unit |\n|---|---|---|---|---|---|---|---|\n");
  calibrations.displacement.print("Doppler displacement", "m", 1.0);
  calibrations.turn.print("constant turn", "deg", 180.0 / std::numbers::pi);
  if (calibrations.turn_estimated.samples > 0) {
    calibrations.turn_estimated.print("constant turn from the estimate", "deg",
                                      180.0 / std::numbers::pi);
  }
  return 0;
}
