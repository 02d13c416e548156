// Radar GICP with a pluggable rejection strategy inside every ICP iteration (DESIGN.md §3):
//   associate (nearest target point under the current estimate, distance gate)
//   -> reject (RejectionStrategy: none / M-estimator / PCM max clique over the matches)
//   -> refine (Ceres, GicpFactor per kept match, with the strategy's robust loss)
//   -> converge (pose update below tolerance) or stop at the iteration limit.
// Problems never print: everything that happened is in GicpResult.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <vector>

#include "concord/core/consistency_graph.h"
#include "concord/core/rejection.h"
#include "concord/core/result.h"
#include "concord/geometry/kdtree.h"
#include "concord/geometry/point_cloud.h"
#include "concord/radar_gicp/point_covariance.h"
#include "concord/radar_gicp/registration_cost.h"

namespace concord::radar_gicp {

// A cloud made ready for registration: points, per-point covariances and a k-d tree. Prepare a
// scan once and reuse it as source or target.
struct PreparedCloud {
  std::vector<Eigen::Vector3d> points;
  // GICP covariances: surface (k-NN, plane-regularised) plus measurement when configured.
  std::vector<Eigen::Matrix3d> covariances;
  // The radar measurement covariance alone (empty unless CovarianceParams::add_measurement):
  // what the uncertainty-aware PCM invariant uses, since the surface covariance describes where
  // on a plane a point might be, not how far a detection is from where it was measured.
  std::vector<Eigen::Matrix3d> measurement_covariances;
  // Surface normals (zero where a point has no plane), for the point-to-plane cost.
  std::vector<Eigen::Vector3d> normals;
  geometry::KdTree tree;
  // The k-NN rows of the covariance estimation (SurfaceEstimate), for nearest().
  std::size_t k = 0;
  std::vector<std::uint32_t> neighbors;
  std::vector<double> neighbor_radius;
  std::vector<double> separation;
  std::size_t size() const { return points.size(); }

  // The nearest point within max_distance, exactly as tree.nearest finds it. With `hint`, a
  // point index near the query (the previous ICP iteration's match), the hint itself is the
  // answer when |query - hint| < separation(hint) / 2; else the hint's neighbour row is tried:
  // when the best of it is closer than radius(hint) - |query - hint|, no point outside the row
  // can be as close (triangle inequality), and the tree is not searched.
  geometry::Neighbor nearest(const Eigen::Vector3d& query, double max_distance,
                             std::uint32_t hint = UINT32_MAX) const;
};

// Points in the sensor frame (the measurement covariance is computed from their direction).
Result<PreparedCloud> prepare_cloud(const PointCloud& cloud, const CovarianceParams& params);

// Points in any frame with their measurement covariances already expressed in it (empty when
// there are none), e.g. a submap merged from keyframes. Surface covariances come from these
// points; `params.add_measurement` says whether the given measurement covariances are added.
Result<PreparedCloud> prepare_points(std::vector<Eigen::Vector3d> points,
                                     std::vector<Eigen::Matrix3d> measurement_covariances,
                                     const CovarianceParams& params);

// A prior on where the source origin lands in the target frame, from Doppler ego-velocity
// (odometry): the residual  L (t - origin - R body_offset)  with t, R the estimate. With
// trapezoidal integration over one frame interval dt, origin = t_prev + R_prev v_prev dt / 2 and
// body_offset = v dt / 2 (v in the source sensor frame). It constrains the along-track motion
// that geometry alone leaves free on long uniform walls and in tunnels.
struct MotionPrior {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d body_offset = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sqrt_information = Eigen::Matrix3d::Identity();  // L, with L^T L = Sigma^-1
};

// A prior on the rotation of T_target_source from a motion model (odometry: the constant
// angular velocity prediction): the residual  L log(R_prior^T R), the rotation vector of the
// difference in the source frame. It holds the rotation where geometry leaves it nearly free,
// such as the yaw over a flat, featureless floor, where how two sparse samplings of the floor
// pair up would otherwise turn the estimate by degrees per scan.
struct RotationPrior {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Matrix3d sqrt_information = Eigen::Matrix3d::Identity();  // L, with L^T L = Sigma^-1
};

// What one ICP iteration's PCM stage saw and chose (GicpParams::pcm_observer): the consistency
// graph over the tested matches, the warm start handed to the clique solver and the clique it
// returned (vertex indices of `graph`, ascending). Valid only during the call.
struct PcmIterationView {
  int iteration = 0;  // 0-based ICP iteration
  const ConsistencyGraph* graph = nullptr;
  const std::vector<std::size_t>* warm_start = nullptr;
  const std::vector<std::size_t>* clique = nullptr;
  bool proven_optimal = false;  // the solver proved the clique maximum
};

struct GicpParams {
  int max_iterations = 30;
  double max_correspondence_distance_m = 1.0;  // association gate
  double translation_tolerance_m = 1e-4;       // converged when the update is below both
  double rotation_tolerance_rad = 1e-5;
  int min_correspondences = 6;
  // The per-match cost (registration_cost.h): GICP by default; point-to-plane and
  // point-to-point for comparison.
  RegistrationCost cost = RegistrationCost::kGicp;
  RejectionStrategy strategy;  // default: none (plain GICP)
  // PCM settings used when the strategy has a pcm stage.
  // Default threshold of the euclidean invariant: 0.5 m. The reference method's 0.25 m is as good
  // in scan-to-submap odometry but much worse on sparse scan-to-scan pairs and on the Velodyne
  // pair (method.md "Thresholds"); use pcm:euclidean:<solver>:0.25 or --epsilon 0.25 for it.
  double euclidean_epsilon_m = 0.5;
  double mahalanobis_tau = 6.63;  // default threshold of the mahalanobis invariant (chi2(1) 0.99)
  // The mahalanobis invariant's per-point covariance is the measurement covariance plus
  // association_sigma_m^2 I: a nearest neighbour is another detection of the same surface, off
  // from the true point by up to half the target's point spacing. 0.25 m is half the spacing of
  // a radar submap at 30-50 m (1 deg rays, several keyframes); lower it for dense lidar targets.
  double association_sigma_m = 0.25;
  std::size_t max_graph_size = 600;  // matches tested pairwise at most (deterministic stride)
  // Each ICP iteration's clique search starts from the last iteration's clique among the matches
  // that persist, and keeps it unless a larger one exists (fewer ICP iterations: ties no longer
  // flip between equally large cliques). false: every iteration picks afresh among the maximum
  // cliques (docs/results.md "Warm start or not" measures both).
  bool pcm_warm_start = true;
  double clique_time_limit_s = 0.05;            // per iteration; the best clique so far is used
  std::optional<MotionPrior> motion_prior;      // unset: geometry only (the paper configuration)
  std::optional<RotationPrior> rotation_prior;  // unset: geometry only
  // Validation gate around the priors' prediction (off by default and in the paper
  // configuration; applies only when both priors are given): before the rejection strategy,
  // every ICP iteration keeps only the matches whose residual at the predicted pose (the priors'
  // rotation, and the translation the motion prior gives with it) has a squared Mahalanobis norm
  // of at most prediction_gate_chi2, under the GICP covariances of both points plus the
  // prediction's own uncertainty (the priors' covariances carried to the source point). A match
  // on a moving object is off the prediction by how far the object moved; a static one only by
  // the noise. 16.27 = chi2(3) at 0.999: a correct match fails the gate once in a thousand when
  // the covariances are right.
  bool prediction_gate = false;
  double prediction_gate_chi2 = 16.27;
  // Body gate (with the prediction gate; off by default and in the paper configuration): the
  // matches the prediction gate admits are grouped into bodies, their source points linked by
  // chains of neighbours at most body_gate_radius_m apart, and a body of three or more matches
  // whose mean residual at the prediction exceeds prediction_gate_chi2 (under the mean's own
  // covariance plus the prediction's uncertainty at the body) is held back whole. A mover whose
  // matches each pass the prediction gate (moving mostly within its own surfaces, or far away
  // where the points' covariances are wide) is still off the prediction by one common motion,
  // which the mean of many matches shows. A source point held back once stays held back for
  // the rest of the registration; when every body is off, nothing is (the prediction is then
  // wrong). 1 m: a 1-degree radar's neighbouring detections on one object are 1 m apart at
  // 57 m, so one object's detections link up out to there, while a gap of more than 1 m (a
  // vehicle and the bench wall beside the road, or the ground beyond its wheels) keeps a mover
  // from merging with static structure (docs/method.md "Body gate"; results.md measures 0.5-3 m).
  bool body_gate = false;
  double body_gate_radius_m = 1.0;
  // Called after every ICP iteration's PCM stage, e.g. to export the graphs for benchmarking
  // clique solvers on them (`concord register --export-graphs`); unset: nothing is called.
  std::function<void(const PcmIterationView&)> pcm_observer;
  Status validate() const;
};

struct GicpTimings {
  double association_s = 0.0, graph_s = 0.0, clique_s = 0.0, solve_s = 0.0, total_s = 0.0;
};

struct GicpResult {
  Status status;  // ok, kTooFewCorrespondences, kNotConverged (estimate still given), ...
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  // Covariance of the estimate in the tangent space [translation; rotation] (right perturbation
  // T * exp(delta)), from the Gauss-Newton Hessian of the whitened residuals at the solution.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  // Eigenvalues of that Hessian, ascending: a near-zero one is an unconstrained direction.
  Eigen::Matrix<double, 6, 1> hessian_eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();
  bool degenerate = false;
  std::vector<std::size_t> inliers;  // source indices kept in the last iteration
  // Source indices the strategy judged and rejected in the last iteration (PCM: tested and not
  // in the clique; GNC: weight below 0.5); empty for none and M-estimators, which reject nothing.
  std::vector<std::size_t> rejected;
  // Matches handed to the rejection strategy in the last iteration: within the distance gate
  // and, when on, the prediction gate.
  std::size_t correspondences = 0;
  // Their source indices, ascending, in the last iteration that went on to the strategy: the
  // matches `inliers` were chosen from (when the last iteration stopped for too few matches,
  // the one before; its count is then not `correspondences`).
  std::vector<std::size_t> matched;
  std::size_t prediction_gated = 0;  // matches the prediction gate held back, last iteration
  std::size_t body_gated = 0;        // matches the body gate held back, last iteration
  int iterations = 0;
  // ICP iterations whose clique search stopped at clique_time_limit_s (the best clique found
  // was used; a faster or slower machine may then find another).
  int clique_time_limits_hit = 0;
  GicpTimings timings;
};

GicpResult align(const PreparedCloud& source, const PreparedCloud& target,
                 const Eigen::Isometry3d& initial_guess, const GicpParams& params);

}  // namespace concord::radar_gicp
