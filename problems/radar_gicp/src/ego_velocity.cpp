#include "concord/radar_gicp/ego_velocity.h"

#include <Eigen/Dense>
#include <cmath>

#include "concord/core/params.h"
#include "concord/core/random.h"

namespace concord::radar_gicp {
namespace {

// The direction gate: at most 30 degrees between the predicted and the estimated velocity,
// checked only above 1 m/s (slower, the direction is noise).
constexpr double kMinDirectionCosine = 0.8660254037844387;
constexpr double kMinSpeedForDirection = 1.0;
// Refit rounds after RANSAC; the consensus set settles in 2-4.
constexpr int kMaxRefits = 10;

struct DopplerRow {
  Eigen::Vector3d u;  // unit direction; the model is  -u . v = d
  double d;
};

// Least squares over the rows flagged in `use`; false when the normal matrix is singular.
bool fit(const std::vector<DopplerRow>& rows, const std::vector<bool>& use, Eigen::Vector3d* v,
         Eigen::Matrix3d* normal) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!use[i]) continue;
    a += rows[i].u * rows[i].u.transpose();
    b -= rows[i].u * rows[i].d;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a);
  if (!(eig.eigenvalues()(0) > 1e-9 * std::max(1.0, eig.eigenvalues()(2)))) return false;
  *v = a.ldlt().solve(b);
  *normal = a;
  return v->allFinite();
}

}  // namespace

Status EgoVelocityParams::validate() const {
  if (Status s = validate_positive(inlier_threshold_mps, "ego_velocity inlier_threshold_mps");
      !s.ok()) {
    return s;
  }
  if (ransac_iterations < 1) return invalid_argument("ego_velocity ransac_iterations must be >= 1");
  if (!(min_inlier_fraction >= 0.0 && min_inlier_fraction <= 1.0)) {
    return invalid_argument("ego_velocity min_inlier_fraction must be in [0, 1]");
  }
  if (!(min_inlier_fraction_predicted >= 0.0 && min_inlier_fraction_predicted <= 1.0)) {
    return invalid_argument("ego_velocity min_inlier_fraction_predicted must be in [0, 1]");
  }
  if (!(min_range_m >= 0.0) || !std::isfinite(min_range_m)) {
    return invalid_argument("ego_velocity min_range_m must be >= 0");
  }
  if (Status s = validate_positive(max_acceleration_mps2, "ego_velocity max_acceleration_mps2");
      !s.ok()) {
    return s;
  }
  return ok_status();
}

Result<EgoVelocity> estimate_ego_velocity(const PointCloud& cloud, const EgoVelocityParams& params,
                                          const std::optional<VelocityPrediction>& prediction) {
  if (Status s = params.validate(); !s.ok()) return s;
  if (prediction && !(prediction->velocity.allFinite() && std::isfinite(prediction->dt) &&
                      prediction->dt >= 0.0)) {
    return invalid_argument("ego-velocity prediction is not finite");
  }
  // The speed is gated tightly (it needs no rotation estimate), the direction loosely: the
  // prediction's direction comes from the odometry's rotation, which may be off by a few degrees
  // on feature-poor stretches, and a gate on the full vector there rejects the true velocity
  // (measured: the floor straight of the simulated pit).
  const double gate =
      prediction ? params.max_acceleration_mps2 * prediction->dt + params.inlier_threshold_mps
                 : 0.0;
  const double predicted_speed = prediction ? prediction->velocity.norm() : 0.0;
  auto outside_gate = [&] {
    return Status(StatusCode::kTooFewCorrespondences,
                  "no ego-velocity within " + std::to_string(gate) +
                      " m/s of the prediction has enough agreeing detections");
  };
  bool check_direction = true;
  auto admissible = [&](const Eigen::Vector3d& v) {
    if (!prediction) return true;
    if (std::abs(v.norm() - predicted_speed) > gate) return false;
    if (!check_direction || predicted_speed < kMinSpeedForDirection ||
        v.norm() < kMinSpeedForDirection) {
      return true;
    }
    return v.dot(prediction->velocity) >= kMinDirectionCosine * v.norm() * predicted_speed;
  };
  if (!cloud.has_doppler()) {
    return Status(StatusCode::kInvalidInput, "the scan has no Doppler values");
  }
  std::vector<DopplerRow> rows;
  std::vector<std::size_t> row_point;  // rows[k] comes from point row_point[k]
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const double r = cloud.points[i].norm();
    if (!(r > params.min_range_m) || !std::isfinite(cloud.doppler[i])) continue;
    rows.push_back({cloud.points[i] / r, static_cast<double>(cloud.doppler[i])});
    row_point.push_back(i);
  }
  if (rows.size() < 3) {
    return Status(StatusCode::kTooFewCorrespondences,
                  std::to_string(rows.size()) + " detections with Doppler beyond " +
                      std::to_string(params.min_range_m) + " m (need 3)");
  }
  const double threshold = params.inlier_threshold_mps;
  auto consensus = [&](const Eigen::Vector3d& v, std::vector<bool>& in, double band) {
    std::size_t count = 0;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      in[k] = std::abs(rows[k].d + rows[k].u.dot(v)) <= band;
      count += in[k] ? 1 : 0;
    }
    return count;
  };
  // One robust fit under the current gate.
  auto attempt = [&]() -> Result<EgoVelocity> {
    Rng rng(params.seed);
    std::vector<bool> best(rows.size(), false), current(rows.size(), false);
    std::size_t best_count = 0;
    // The prediction is the first hypothesis, with the band widened by the gate (it may be off
    // by that much): near the truth it selects most static detections even when they are a
    // small minority of the scan, and the refit below narrows the band.
    if (prediction) best_count = consensus(prediction->velocity, best, threshold + gate);
    for (int it = 0; it < params.ransac_iterations; ++it) {
      std::vector<bool> sample(rows.size(), false);
      for (int picked = 0; picked < 3;) {
        const std::size_t k = rng.below(rows.size());
        if (!sample[k]) {
          sample[k] = true;
          ++picked;
        }
      }
      Eigen::Vector3d v;
      Eigen::Matrix3d normal;
      if (!fit(rows, sample, &v, &normal) || !admissible(v)) continue;
      const std::size_t count = consensus(v, current, threshold);
      if (count > best_count) {
        best_count = count;
        best.swap(current);
      }
    }
    if (best_count < 3) {
      if (prediction) {
        return outside_gate();
      }
      return Status(StatusCode::kDegenerate, "no three detections with Doppler span 3D directions");
    }
    // Refit on the consensus set and re-select until the set stops changing (local
    // optimisation), so the result does not depend on which minimal set or how rough a
    // prediction started it: a hypothesis 1 m/s off selects only part of the static detections.
    Eigen::Vector3d v;
    Eigen::Matrix3d normal;
    for (int round = 0; round < kMaxRefits; ++round) {
      if (!fit(rows, best, &v, &normal)) {
        return Status(StatusCode::kDegenerate,
                      "the static-looking detections do not span 3D directions");
      }
      current = best;
      best_count = consensus(v, best, threshold);
      if (best == current) break;
    }
    if (!fit(rows, best, &v, &normal)) {
      return Status(StatusCode::kDegenerate,
                    "the static-looking detections do not span 3D directions");
    }
    if (!admissible(v)) {
      return outside_gate();
    }
    const double fraction = static_cast<double>(best_count) / static_cast<double>(cloud.size());
    const double min_fraction =
        prediction ? params.min_inlier_fraction_predicted : params.min_inlier_fraction;
    if (best_count < 4 || fraction < min_fraction) {
      return Status(StatusCode::kTooFewCorrespondences,
                    std::to_string(best_count) + " of " + std::to_string(cloud.size()) +
                        " detections agree on one ego-velocity");
    }
    double sse = 0.0;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      if (best[k]) sse += std::pow(rows[k].d + rows[k].u.dot(v), 2);
    }
    const double variance = sse / static_cast<double>(best_count - 3);
    EgoVelocity out;
    out.velocity = v;
    out.covariance = variance * normal.inverse();
    out.inliers = best_count;
    out.is_static.assign(cloud.size(), false);
    for (std::size_t k = 0; k < rows.size(); ++k) out.is_static[row_point[k]] = best[k];
    return out;
  };
  Result<EgoVelocity> out = attempt();
  if (!out.ok() && prediction && out.status().code() == StatusCode::kTooFewCorrespondences) {
    // The direction gate uses the odometry's rotation; when that went wrong (a lost scan), the
    // speed gate alone still keeps other objects out in most geometries.
    check_direction = false;
    out = attempt();
  }
  return out;
}

Result<DopplerDistance> doppler_distance(const std::vector<PointCloud>& scans,
                                         const std::vector<double>& times,
                                         const EgoVelocityParams& params) {
  if (scans.size() != times.size()) {
    return invalid_argument("doppler_distance: " + std::to_string(times.size()) + " times for " +
                            std::to_string(scans.size()) + " scans");
  }
  DopplerDistance out;
  std::optional<double> last_speed;              // of the previous scan, when estimated
  std::optional<Eigen::Vector3d> last_velocity;  // the last estimate, to gate the next
  double last_velocity_time = 0.0;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    if (!scans[i].has_doppler() && !scans[i].empty()) {
      return invalid_input("scan " + std::to_string(i) + " has no Doppler");
    }
    std::optional<VelocityPrediction> prediction;
    if (last_velocity) {
      prediction = VelocityPrediction{*last_velocity, times[i] - last_velocity_time};
    }
    std::optional<double> speed;
    if (!scans[i].empty()) {
      Result<EgoVelocity> v = estimate_ego_velocity(scans[i], params, prediction);
      if (v.ok()) {
        speed = v->velocity.norm();
        out.velocities.push_back(v->velocity);
        last_velocity = v->velocity;
        last_velocity_time = times[i];
        ++out.scans_estimated;
      }
    }
    if (i > 0) {
      const double dt = times[i] - times[i - 1];
      if (speed && last_speed) {
        out.distance_m += 0.5 * (*speed + *last_speed) * dt;
      } else if (speed || last_speed) {
        out.distance_m += (speed ? *speed : *last_speed) * dt;
      } else {
        ++out.intervals_skipped;
      }
    }
    last_speed = speed;
  }
  return out;
}

}  // namespace concord::radar_gicp
