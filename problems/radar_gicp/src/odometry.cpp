#include "concord/radar_gicp/odometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "concord/core/params.h"
#include "concord/geometry/voxel_grid.h"

namespace concord::radar_gicp {
namespace {

using Clock = std::chrono::steady_clock;

// The motion `delta` scaled to a different time interval (rotation angle and translation alike).
Eigen::Isometry3d scale_motion(const Eigen::Isometry3d& delta, double factor) {
  const Eigen::AngleAxisd aa(delta.linear());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(aa.angle() * factor, aa.axis()).toRotationMatrix();
  out.translation() = delta.translation() * factor;
  return out;
}

double rotation_angle(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

class GicpAligner final : public ScanAligner {
 public:
  explicit GicpAligner(const GicpParams& params) : params_(params) {}
  void set_target(const PreparedCloud& target) override { target_ = &target; }
  GicpResult align(const PreparedCloud& source, const Eigen::Isometry3d& guess,
                   const AlignmentPriors& priors) override {
    GicpParams params = params_;
    params.motion_prior = priors.translation;
    params.rotation_prior = priors.rotation;
    return radar_gicp::align(source, *target_, guess, params);
  }

 private:
  GicpParams params_;
  const PreparedCloud* target_ = nullptr;
};

// The registration's matched and kept source points as detections of the raw scan.
OdometryFrame::DetectionTrace trace_detections(const GicpResult& aligned,
                                               const std::vector<std::size_t>& scan_index) {
  const auto to_scan = [&](const std::vector<std::size_t>& points) {
    std::vector<std::size_t> out;
    out.reserve(points.size());
    for (const std::size_t p : points) out.push_back(scan_index[p]);
    std::sort(out.begin(), out.end());
    return out;
  };
  return {to_scan(aligned.matched), to_scan(aligned.inliers)};
}

}  // namespace

std::unique_ptr<ScanAligner> make_gicp_aligner(const GicpParams& params) {
  return std::make_unique<GicpAligner>(params);
}

Result<OdometryMode> parse_odometry_mode(const std::string& name) {
  if (name == "submap") return OdometryMode::kScanToSubmap;
  if (name == "scan") return OdometryMode::kScanToScan;
  return invalid_argument("unknown odometry mode '" + name + "' (valid: submap, scan)");
}

std::string to_string(OdometryMode mode) {
  return mode == OdometryMode::kScanToSubmap ? "submap" : "scan";
}

Status ScanFilterParams::validate() const {
  if (!(min_range_m >= 0.0) || !std::isfinite(min_range_m)) {
    return invalid_argument("filter min_range_m must be >= 0");
  }
  if (!(max_range_m >= 0.0) || !std::isfinite(max_range_m)) {
    return invalid_argument("filter max_range_m must be >= 0 (0: no limit)");
  }
  if (max_range_m > 0.0 && max_range_m <= min_range_m) {
    return invalid_argument("filter max_range_m must exceed min_range_m");
  }
  if (!(voxel_m >= 0.0) || !std::isfinite(voxel_m)) {
    return invalid_argument("filter voxel_m must be >= 0");
  }
  if (!(max_azimuth_deg > 0.0 && max_azimuth_deg <= 180.0)) {
    return invalid_argument("filter max_azimuth_deg must be in (0, 180]");
  }
  if (!(max_elevation_deg > 0.0 && max_elevation_deg <= 90.0)) {
    return invalid_argument("filter max_elevation_deg must be in (0, 90]");
  }
  return remove_moving ? ego_velocity.validate() : ok_status();
}

Status OdometryParams::validate() const {
  if (Status s = filter.validate(); !s.ok()) return s;
  if (Status s = covariance.validate(); !s.ok()) return s;
  if (Status s = gicp.validate(); !s.ok()) return s;
  if (submap_keyframes < 1) return invalid_argument("odometry submap_keyframes must be >= 1");
  if (!(keyframe_distance_m >= 0.0) || !std::isfinite(keyframe_distance_m)) {
    return invalid_argument("odometry keyframe_distance_m must be >= 0");
  }
  if (!(keyframe_angle_deg >= 0.0) || !std::isfinite(keyframe_angle_deg)) {
    return invalid_argument("odometry keyframe_angle_deg must be >= 0");
  }
  if (gicp.prediction_gate && !(doppler_prior && rotation_prior)) {
    // The gate's covariance is the priors': without either, nothing says how far to gate.
    return invalid_argument(
        "the prediction gate (gicp prediction_gate) needs both the doppler_prior and the "
        "rotation_prior");
  }
  if (rotation_prior) {
    if (Status s =
            validate_positive(angular_acceleration_radps2, "odometry angular_acceleration_radps2");
        !s.ok()) {
      return s;
    }
  }
  if (doppler_prior) {
    if (Status s = validate_positive(doppler_model_sigma_m, "odometry doppler_model_sigma_m");
        !s.ok()) {
      return s;
    }
    return filter.ego_velocity.validate();
  }
  return ok_status();
}

Result<FilteredScan> filter_scan(const PointCloud& scan, const ScanFilterParams& params,
                                 bool estimate_velocity,
                                 const std::optional<VelocityPrediction>& prediction) {
  if (Status s = params.validate(); !s.ok()) return s;
  if (estimate_velocity) {
    if (Status s = params.ego_velocity.validate(); !s.ok()) return s;
  }
  if (Status s = scan.validate("scan"); !s.ok()) return s;
  FilteredScan out;
  std::vector<bool> keep(scan.size(), true);
  if ((params.remove_moving || estimate_velocity) && scan.has_doppler()) {
    // A failed estimate (too few agreeing detections) keeps every detection: better a few
    // moving points than an empty scan.
    Result<EgoVelocity> ego = estimate_ego_velocity(scan, params.ego_velocity, prediction);
    if (ego.ok()) {
      if (params.remove_moving) keep = ego->is_static;
      out.ego_velocity = std::move(*ego);
    }
  }
  const bool crop_azimuth = params.max_azimuth_deg < 180.0;
  const bool crop_elevation = params.max_elevation_deg < 90.0;
  const double max_azimuth = params.max_azimuth_deg * std::numbers::pi / 180.0;
  const double max_elevation = params.max_elevation_deg * std::numbers::pi / 180.0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3d& p = scan.points[i];
    const double r = p.norm();
    if (r < params.min_range_m || (params.max_range_m > 0.0 && r > params.max_range_m)) {
      keep[i] = false;
    }
    if (crop_azimuth && std::abs(std::atan2(p.y(), p.x())) > max_azimuth) keep[i] = false;
    if (crop_elevation && std::abs(std::atan2(p.z(), p.head<2>().norm())) > max_elevation) {
      keep[i] = false;
    }
  }
  out.cloud = geometry::voxel_downsample(scan.selected(keep), params.voxel_m);
  if (!(params.voxel_m > 0.0)) {
    for (std::size_t i = 0; i < scan.size(); ++i) {
      if (keep[i]) out.scan_index.push_back(i);
    }
  }
  return out;
}

Result<RadarOdometry> RadarOdometry::create(const OdometryParams& params,
                                            const Eigen::Isometry3d& initial_pose,
                                            std::unique_ptr<ScanAligner> aligner) {
  if (Status s = params.validate(); !s.ok()) return s;
  if (!initial_pose.matrix().allFinite()) return invalid_argument("initial pose is not finite");
  RadarOdometry odometry(params);
  odometry.aligner_ = aligner ? std::move(aligner) : make_gicp_aligner(params.gicp);
  if (params.mode == OdometryMode::kScanToScan) {
    odometry.params_.submap_keyframes = 1;
    odometry.params_.keyframe_distance_m = 0.0;
    odometry.params_.keyframe_angle_deg = 0.0;
  }
  odometry.last_pose_ = odometry.previous_pose_ = initial_pose;
  return odometry;
}

Eigen::Isometry3d extrapolate_motion(const Eigen::Isometry3d& previous, double previous_time,
                                     const Eigen::Isometry3d& last, double last_time, double time) {
  const double dt_previous = last_time - previous_time;
  const double factor = dt_previous > 0.0 ? (time - last_time) / dt_previous : 1.0;
  return last * scale_motion(previous.inverse() * last, factor);
}

std::optional<MotionPrior> doppler_displacement_prior(
    const Eigen::Vector3d& last_position, const EgoVelocity& first, const Eigen::Matrix3d& r_first,
    const EgoVelocity& current, const Eigen::Matrix3d& r_current, double dt, double model_sigma_m) {
  const double half = 0.5 * dt;
  MotionPrior prior;
  prior.origin = last_position + r_first * first.velocity * half;
  prior.body_offset = current.velocity * half;
  const Eigen::Matrix3d covariance = half * half *
                                         (r_first * first.covariance * r_first.transpose() +
                                          r_current * current.covariance * r_current.transpose()) +
                                     model_sigma_m * model_sigma_m * Eigen::Matrix3d::Identity();
  // L = C^-1 for covariance = C C^T, so that L^T L = covariance^-1.
  const Eigen::Matrix3d c = covariance.llt().matrixL();
  prior.sqrt_information = c.inverse();
  if (!prior.sqrt_information.allFinite()) return std::nullopt;
  return prior;
}

RotationPrior constant_turn_prior(const Eigen::Matrix3d& predicted_rotation, double dt,
                                  double angular_acceleration_radps2) {
  const double sigma = 0.5 * angular_acceleration_radps2 * dt * dt;
  return RotationPrior{Eigen::Quaterniond(predicted_rotation).normalized(),
                       Eigen::Matrix3d::Identity() / sigma};
}

Eigen::Isometry3d RadarOdometry::predict(double time) const {
  if (frames_ < 2) return last_pose_;
  return extrapolate_motion(previous_pose_, previous_time_, last_pose_, last_time_, time);
}

std::optional<MotionPrior> RadarOdometry::motion_prior(const EgoVelocity& velocity,
                                                       const Eigen::Isometry3d& predicted,
                                                       double time) const {
  if (frames_ == 0) return std::nullopt;
  // Trapezoid over the interval with the previous scan's velocity; when that scan had none,
  // this scan's velocity for the whole interval.
  const bool previous = last_velocity_ && last_velocity_->time == last_time_;
  return doppler_displacement_prior(
      last_pose_.translation(), previous ? last_velocity_->estimate : velocity,
      previous ? last_velocity_->rotation : predicted.linear(), velocity, predicted.linear(),
      time - last_time_, params_.doppler_model_sigma_m);
}

std::size_t RadarOdometry::add_keyframe(const PreparedCloud& scan,
                                        const Eigen::Isometry3d& T_world_sensor,
                                        const std::vector<std::size_t>& left_out) {
  std::vector<unsigned char> skip(scan.size(), 0);
  for (const std::size_t i : left_out) skip[i] = 1;
  Keyframe keyframe;
  const Eigen::Matrix3d r = T_world_sensor.linear();
  keyframe.points.reserve(scan.size());
  const bool measured = !scan.measurement_covariances.empty();
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (skip[i]) continue;
    keyframe.points.push_back(T_world_sensor * scan.points[i]);
    if (measured) {
      keyframe.measurement.push_back(r * scan.measurement_covariances[i] * r.transpose());
    }
  }
  const std::size_t added = keyframe.points.size();
  keyframes_.push_back(std::move(keyframe));
  while (keyframes_.size() > static_cast<std::size_t>(params_.submap_keyframes)) {
    keyframes_.pop_front();
  }
  last_keyframe_pose_ = T_world_sensor;
  return added;
}

Status RadarOdometry::rebuild_target() {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Matrix3d> measurement;
  bool all_measured = true;
  for (const Keyframe& k : keyframes_) {
    points.insert(points.end(), k.points.begin(), k.points.end());
    measurement.insert(measurement.end(), k.measurement.begin(), k.measurement.end());
    all_measured = all_measured && k.measurement.size() == k.points.size();
  }
  if (!all_measured) measurement.clear();
  Result<PreparedCloud> target =
      prepare_points(std::move(points), std::move(measurement), params_.covariance);
  if (!target.ok()) return target.status();
  target_ = std::make_unique<PreparedCloud>(std::move(*target));
  aligner_->set_target(*target_);
  return ok_status();
}

Result<OdometryFrame> RadarOdometry::process(const PointCloud& scan, double time) {
  const auto start = Clock::now();
  if (!std::isfinite(time)) return invalid_argument("scan time is not finite");
  if (frames_ > 0 && !(time > last_time_)) {
    return invalid_argument("scan times must increase (" + std::to_string(time) + " after " +
                            std::to_string(last_time_) + ")");
  }
  Eigen::Isometry3d predicted = predict(time);
  std::optional<VelocityPrediction> velocity_prediction;
  if (last_velocity_) {
    velocity_prediction =
        VelocityPrediction{predicted.linear().transpose() * last_velocity_->rotation *
                               last_velocity_->estimate.velocity,
                           time - last_velocity_->time};
  }
  Result<FilteredScan> filtered =
      filter_scan(scan, params_.filter, params_.doppler_prior, velocity_prediction);
  if (!filtered.ok()) return filtered.status();

  OdometryFrame frame;
  frame.time = time;
  frame.detections = scan.size();
  frame.points = filtered->cloud.size();
  if (filtered->ego_velocity) frame.ego_velocity = filtered->ego_velocity->velocity;
  AlignmentPriors priors;
  if (params_.doppler_prior && filtered->ego_velocity) {
    priors.translation = motion_prior(*filtered->ego_velocity, predicted, time);
    // The Doppler displacement is a better guess than constant velocity.
    if (priors.translation) {
      predicted.translation() =
          priors.translation->origin + predicted.linear() * priors.translation->body_offset;
    }
  }
  if (params_.rotation_prior && frames_ >= 2) {
    // Before the second scan there is no turn rate to predict from.
    priors.rotation = constant_turn_prior(predicted.linear(), time - last_time_,
                                          params_.angular_acceleration_radps2);
  }
  frame.T_world_sensor = predicted;

  Result<PreparedCloud> source = prepare_cloud(filtered->cloud, params_.covariance);
  if (!source.ok()) {
    frame.status = source.status();
  } else if (!target_) {
    frame.status = ok_status();  // the first usable scan starts the map at the initial pose
  }
  std::vector<std::size_t> rejected;
  if (source.ok() && target_) {
    GicpResult aligned = aligner_->align(*source, predicted, priors);
    frame.status = aligned.status;
    frame.correspondences = aligned.correspondences;
    frame.prediction_gated = aligned.prediction_gated;
    frame.body_gated = aligned.body_gated;
    frame.inliers = aligned.inliers.size();
    frame.iterations = aligned.iterations;
    frame.clique_time_limits_hit = aligned.clique_time_limits_hit;
    frame.degenerate = aligned.degenerate;
    frame.timings = aligned.timings;
    // Hitting the iteration limit still leaves a refined estimate; anything else keeps the
    // prediction.
    if (aligned.status.ok() || aligned.status.code() == StatusCode::kNotConverged) {
      frame.T_world_sensor = aligned.T_target_source;
      const Eigen::Matrix<double, 6, 1> variance = aligned.covariance.diagonal();
      if (!aligned.degenerate && variance.allFinite() && (variance.array() > 0.0).all()) {
        frame.sigma = variance.cwiseSqrt();
      }
      if (params_.clean_map) rejected = std::move(aligned.rejected);
      if (!filtered->scan_index.empty() && aligned.matched.size() == aligned.correspondences) {
        frame.trace = trace_detections(aligned, filtered->scan_index);
      }
    }
  }
  if (source.ok()) {
    const bool moved =
        !target_ ||
        (frame.T_world_sensor.translation() - last_keyframe_pose_.translation()).norm() >=
            params_.keyframe_distance_m ||
        rotation_angle(frame.T_world_sensor, last_keyframe_pose_) * 180.0 / std::numbers::pi >=
            params_.keyframe_angle_deg;
    if (moved) {
      frame.map_points = add_keyframe(*source, frame.T_world_sensor, rejected);
      if (Status s = rebuild_target(); !s.ok()) return s;
      frame.keyframe = true;
    }
  }
  if (filtered->ego_velocity) {
    last_velocity_ = VelocityFix{*filtered->ego_velocity, frame.T_world_sensor.linear(), time};
  }
  previous_pose_ = last_pose_;
  previous_time_ = last_time_;
  last_pose_ = frame.T_world_sensor;
  last_time_ = time;
  ++frames_;
  frame.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return frame;
}

}  // namespace concord::radar_gicp
