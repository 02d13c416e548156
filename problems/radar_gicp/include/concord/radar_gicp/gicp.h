// Radar GICP with a pluggable rejection strategy inside every ICP iteration (DESIGN.md §3):
//   associate (nearest target point under the current estimate, distance gate)
//   -> reject (RejectionStrategy: none / M-estimator / PCM max clique over the matches)
//   -> refine (Ceres, GicpFactor per kept match, with the strategy's robust loss)
//   -> converge (pose update below tolerance) or stop at the iteration limit.
// Problems never print: everything that happened is in GicpResult.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "concord/core/rejection.h"
#include "concord/core/result.h"
#include "concord/geometry/kdtree.h"
#include "concord/geometry/point_cloud.h"
#include "concord/radar_gicp/point_covariance.h"

namespace concord::radar_gicp {

// A cloud made ready for registration: points, per-point covariances and a k-d tree. Prepare a
// scan once and reuse it as source or target.
struct PreparedCloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Matrix3d> covariances;
  geometry::KdTree tree;
  std::size_t size() const { return points.size(); }
};

Result<PreparedCloud> prepare_cloud(const PointCloud& cloud, const CovarianceParams& params);

struct GicpParams {
  int max_iterations = 30;
  double max_correspondence_distance_m = 1.0;  // association gate
  double translation_tolerance_m = 1e-4;       // converged when the update is below both
  double rotation_tolerance_rad = 1e-5;
  int min_correspondences = 6;
  RejectionStrategy strategy;  // default: none (plain GICP)
  // PCM settings used when the strategy has a pcm stage.
  double euclidean_epsilon_m = 0.5;  // default threshold of the euclidean invariant
  double mahalanobis_tau = 6.63;     // default threshold of the mahalanobis invariant (chi2(1) 0.99)
  std::size_t max_graph_size = 600;  // matches tested pairwise at most (deterministic stride)
  double clique_time_limit_s = 0.05; // per iteration; the best clique so far is used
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
  std::size_t correspondences = 0;   // matches within the gate in the last iteration
  int iterations = 0;
  GicpTimings timings;
};

GicpResult align(const PreparedCloud& source, const PreparedCloud& target,
                 const Eigen::Isometry3d& initial_guess, const GicpParams& params);

}  // namespace concord::radar_gicp
