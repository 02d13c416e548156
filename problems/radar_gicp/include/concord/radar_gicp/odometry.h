// RadarOdometry: scan-to-submap (default) or scan-to-scan radar odometry on top of align().
//
// Per scan: preprocess (range crop, optional voxel grid, optional Doppler moving-detection
// removal) -> predict the pose (constant velocity) -> align the scan to the target (the last
// keyframes merged in the world frame, or the previous scan) with the configured rejection
// strategy -> accept the estimate (or keep the prediction when registration fails, flagged) ->
// add a keyframe when the vehicle moved or turned enough. Sparse radar scans need the submap:
// a single previous scan has too few detections per surface for its nearest neighbours to be
// the same physical points.
//
// Deterministic: the output depends only on the scans and the parameters.
#pragma once

#include <Eigen/Geometry>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include "concord/core/result.h"
#include "concord/geometry/point_cloud.h"
#include "concord/radar_gicp/ego_velocity.h"
#include "concord/radar_gicp/gicp.h"

namespace concord::radar_gicp {

enum class OdometryMode { kScanToSubmap, kScanToScan };
Result<OdometryMode> parse_odometry_mode(const std::string& name);  // submap | scan
std::string to_string(OdometryMode mode);

struct ScanFilterParams {
  double min_range_m = 1.0;  // closer returns are the vehicle itself and near-field clutter
  double max_range_m = 0.0;  // 0: no far limit
  // Field-of-view crop, sensor frame (x forward, z up): keep |azimuth| <= max_azimuth_deg and
  // |elevation| <= max_elevation_deg. The edges of a radar's field of view carry the worst
  // angular accuracy and the most sidelobe ghosts. 180 / 90: no crop.
  double max_azimuth_deg = 180.0;
  double max_elevation_deg = 90.0;
  double voxel_m = 0.0;        // 0: keep every detection (radar scans are already sparse)
  bool remove_moving = false;  // drop detections whose Doppler disagrees with the ego-velocity
                               // (off in the paper configuration)
  EgoVelocityParams ego_velocity;
  Status validate() const;
};

struct OdometryParams {
  OdometryMode mode = OdometryMode::kScanToSubmap;
  ScanFilterParams filter;
  CovarianceParams covariance{.add_measurement = true, .noise = {}};
  GicpParams gicp;
  // Doppler motion constraint (beyond the reference method, off in the paper configuration):
  // the ego-velocities of this and the previous scan, integrated over the frame interval,
  // become a prior on the translation (GicpParams::motion_prior) and the prediction.
  bool doppler_prior = false;
  // Per-frame error of the trapezoid integration and of velocity biases (2.5% of a 0.8 m step at
  // 8 m/s, 10 Hz). The simulator's, which has no velocity biases, measures 6-7 mm
  // (benchmarks/prior_calibration.cpp; docs/results.md session 22 on why the default stays).
  double doppler_model_sigma_m = 0.02;
  // Rotation prior (off in the paper configuration): the constant-angular-velocity prediction
  // of the rotation joins the Ceres problem with a per-axis spread of
  // angular_acceleration * dt^2 / 2 over the frame interval dt (how far an unforeseen angular
  // acceleration turns the sensor away from the prediction). Geometry outweighs it wherever it
  // constrains the rotation; where it does not (the yaw over a flat floor), it keeps the turn rate.
  bool rotation_prior = false;
  double angular_acceleration_radps2 = 2.0;
  int submap_keyframes = 10;         // sliding window of keyframes merged into the target
  double keyframe_distance_m = 2.0;  // a new keyframe after this much travel ...
  double keyframe_angle_deg = 5.0;   // ... or this much rotation
  // A keyframe leaves out the detections the strategy rejected when registering its scan (PCM:
  // outside the clique; GNC: weight below 0.5), so ghosts and movers it recognised do not
  // become map points the next scans match against. Detections without a match (new ground
  // entering the view) stay. Off by default (the paper configuration keeps every detection).
  bool clean_map = false;
  Status validate() const;
};

struct OdometryFrame {
  double time = 0.0;
  Eigen::Isometry3d T_world_sensor = Eigen::Isometry3d::Identity();
  Status status;               // of the registration; not ok: the prediction was kept
  std::size_t detections = 0;  // in the raw scan
  std::size_t points = 0;      // after filtering
  std::size_t correspondences = 0, inliers = 0;
  std::size_t prediction_gated = 0;  // GicpResult::prediction_gated
  std::size_t body_gated = 0;        // GicpResult::body_gated
  std::size_t map_points = 0;        // detections this scan added to the submap (keyframes only)
  int iterations = 0;
  int clique_time_limits_hit = 0;  // GicpResult::clique_time_limits_hit
  bool degenerate = false;
  // 1-sigma of the registration's estimate, sensor frame, from its Hessian covariance (priors
  // included): translation x, y, z (m), rotation about x, y, z (rad). Unset when the
  // registration failed or was degenerate.
  std::optional<Eigen::Matrix<double, 6, 1>> sigma;
  bool keyframe = false;
  std::optional<Eigen::Vector3d> ego_velocity;  // sensor frame, when estimated
  // Which detections of the raw scan (indices into the scan given to process()) the last ICP
  // iteration matched and handed to the strategy, and which of those it kept, both ascending:
  // what a labelled sequence scores the rejection by. Unset when the registration did not run,
  // failed (the prediction was kept) or did not report its matches, and when the voxel grid
  // merged detections (a merged point is no single detection).
  struct DetectionTrace {
    std::vector<std::size_t> matched, kept;
  };
  std::optional<DetectionTrace> trace;
  GicpTimings timings;
  double seconds = 0.0;  // everything for this scan, filtering included
};

// The preprocessing alone (also used by baselines that bring their own registration).
struct FilteredScan {
  PointCloud cloud;
  std::optional<EgoVelocity> ego_velocity;
  // For each point of `cloud`, the index of the scan detection it is; empty when the voxel grid
  // merged detections.
  std::vector<std::size_t> scan_index;
};
// The ego-velocity is estimated when params.remove_moving or `estimate_velocity` asks for it,
// gated around `prediction` when one is given (EgoVelocityParams::max_acceleration_mps2).
Result<FilteredScan> filter_scan(
    const PointCloud& scan, const ScanFilterParams& params, bool estimate_velocity = false,
    const std::optional<VelocityPrediction>& prediction = std::nullopt);

// The odometry's priors on one registration: the Doppler displacement on the translation and the
// constant-angular-velocity prediction on the rotation, each when enabled and available.
struct AlignmentPriors {
  std::optional<MotionPrior> translation;
  std::optional<RotationPrior> rotation;
};

// The odometry's motion model, one piece at a time, so that benchmarks can hold each against the
// ground truth (benchmarks/prior_calibration.cpp).
//
// Constant velocity: the motion from `previous` (at previous_time) to `last` (at last_time),
// scaled to the interval from last_time to `time` (rotation angle and translation alike) and
// applied after `last`.
Eigen::Isometry3d extrapolate_motion(const Eigen::Isometry3d& previous, double previous_time,
                                     const Eigen::Isometry3d& last, double last_time, double time);
// The Doppler displacement over an interval of `dt` seconds ending at this scan: the trapezoid of
// `first` (the previous scan's ego-velocity, its sensor's world rotation `r_first`; when that scan
// had none, pass this scan's for both) and `current` (this scan's, with the predicted rotation
// `r_current`), from `last_position`. Covariance: (dt/2)^2 times the two velocities' covariances
// rotated into the world, plus model_sigma_m^2 per axis. nullopt when it is not positive definite.
std::optional<MotionPrior> doppler_displacement_prior(
    const Eigen::Vector3d& last_position, const EgoVelocity& first, const Eigen::Matrix3d& r_first,
    const EgoVelocity& current, const Eigen::Matrix3d& r_current, double dt, double model_sigma_m);
// The constant-turn prediction as a prior: per-axis spread angular_acceleration * dt^2 / 2.
RotationPrior constant_turn_prior(const Eigen::Matrix3d& predicted_rotation, double dt,
                                  double angular_acceleration_radps2);

// The registration step, swappable: concord's align() by default; baselines such as PCL's GICP
// plug in here and run on the same filtered scans and the same submap.
class ScanAligner {
 public:
  virtual ~ScanAligner() = default;
  // Called whenever the target changes (a keyframe was added); `target` outlives the next
  // set_target call.
  virtual void set_target(const PreparedCloud& target) = 0;
  // `priors` are those enabled (baselines that cannot use them ignore them).
  virtual GicpResult align(const PreparedCloud& source, const Eigen::Isometry3d& guess,
                           const AlignmentPriors& priors) = 0;
};

// concord's GICP with the rejection strategy of `params`.
std::unique_ptr<ScanAligner> make_gicp_aligner(const GicpParams& params);

class RadarOdometry {
 public:
  // `params.covariance.noise` is the sensor's measurement model (from the sequence's meta.yaml);
  // `initial_pose` the world pose of the first scan (ground truth when known, else identity);
  // `aligner` replaces concord's GICP (params.gicp is then unused).
  static Result<RadarOdometry> create(const OdometryParams& params,
                                      const Eigen::Isometry3d& initial_pose,
                                      std::unique_ptr<ScanAligner> aligner = nullptr);

  // Processes the next scan (times strictly increasing). Fails only on invalid input (NaN
  // points, time going backwards); registration failures are reported in the frame.
  Result<OdometryFrame> process(const PointCloud& scan, double time);

 private:
  struct Keyframe {
    std::vector<Eigen::Vector3d> points;       // world frame
    std::vector<Eigen::Matrix3d> measurement;  // world frame (empty without the radar model)
  };
  explicit RadarOdometry(const OdometryParams& params) : params_(params) {}
  Eigen::Isometry3d predict(double time) const;
  std::optional<MotionPrior> motion_prior(const EgoVelocity& velocity,
                                          const Eigen::Isometry3d& predicted, double time) const;
  // `left_out`: scan indices not to map (clean_map). Returns the number of points added.
  std::size_t add_keyframe(const PreparedCloud& scan, const Eigen::Isometry3d& T_world_sensor,
                           const std::vector<std::size_t>& left_out);
  Status rebuild_target();

  OdometryParams params_;
  std::unique_ptr<ScanAligner> aligner_;
  std::size_t frames_ = 0;
  double last_time_ = 0.0, previous_time_ = 0.0;
  Eigen::Isometry3d last_pose_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d previous_pose_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d last_keyframe_pose_ = Eigen::Isometry3d::Identity();
  // The last ego-velocity estimate, the sensor's world rotation then and its time: the previous
  // scan's half of the Doppler prior, and the prediction that gates the next estimate.
  struct VelocityFix {
    EgoVelocity estimate;
    Eigen::Matrix3d rotation;
    double time;
  };
  std::optional<VelocityFix> last_velocity_;
  std::deque<Keyframe> keyframes_;
  std::unique_ptr<PreparedCloud> target_;  // world frame; on the heap so ScanAligner pointers
                                           // survive moving the odometry
};

}  // namespace concord::radar_gicp
