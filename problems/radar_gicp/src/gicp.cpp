#include "concord/radar_gicp/gicp.h"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>

#include "concord/geometry/se3.h"
#include "concord/radar_gicp/gicp_factor.h"
#include "concord/solvers/ceres_loss.h"
#include "concord/solvers/pcm.h"

namespace concord::radar_gicp {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct Match {
  std::size_t source, target;
};

// The Doppler motion prior as a Ceres residual on (q, t), differentiated automatically.
struct MotionPriorCost {
  explicit MotionPriorCost(const MotionPrior& prior) : prior_(prior) {}
  template <typename T>
  bool operator()(const T* q, const T* t, T* residual) const {
    const Eigen::Quaternion<T> rotation(q[3], q[0], q[1], q[2]);
    const Eigen::Matrix<T, 3, 1> predicted =
        prior_.origin.cast<T>() + rotation * prior_.body_offset.cast<T>();
    const Eigen::Matrix<T, 3, 1> error = Eigen::Map<const Eigen::Matrix<T, 3, 1>>(t) - predicted;
    Eigen::Map<Eigen::Matrix<T, 3, 1>> out(residual);
    out = prior_.sqrt_information.cast<T>() * error;
    return true;
  }
  MotionPrior prior_;
};

// Relative eigenvalue below which a Hessian direction counts as unconstrained.
constexpr double kDegenerateRatio = 1e-6;

// The PCM stage: the matches in the largest mutually consistent subset.
Result<std::vector<Match>> pcm_filter(const std::vector<Match>& matches,
                                      const PreparedCloud& source, const PreparedCloud& target,
                                      const GicpParams& params, GicpTimings& timings) {
  const PcmStage& pcm = *params.strategy.pcm;
  // Deterministic cap that stays put across iterations: only source points whose index is a
  // multiple of the stride take part, so the O(N^2) graph is bounded and the tested subset does
  // not shift when a few matches enter or leave the gate.
  std::vector<Match> tested;
  const std::size_t stride =
      std::max<std::size_t>(1, (source.size() + params.max_graph_size - 1) / params.max_graph_size);
  for (const Match& m : matches) {
    if (m.source % stride == 0) tested.push_back(m);
  }
  // The invariant's covariances: measurement plus association (GicpParams), or the GICP
  // covariances when the clouds carry no measurement model.
  const Eigen::Matrix3d association =
      params.association_sigma_m * params.association_sigma_m * Eigen::Matrix3d::Identity();
  auto invariant_covariance = [&](const PreparedCloud& cloud, std::size_t i) -> Eigen::Matrix3d {
    return cloud.measurement_covariances.empty()
               ? cloud.covariances[i]
               : Eigen::Matrix3d(cloud.measurement_covariances[i] + association);
  };
  CorrespondenceSet set;
  for (const Match& m : tested) {
    set.add(source.points[m.source], target.points[m.target],
            invariant_covariance(source, m.source), invariant_covariance(target, m.target));
  }
  solvers::PcmOptions options;
  options.euclidean_epsilon_m = params.euclidean_epsilon_m;
  options.mahalanobis_tau = params.mahalanobis_tau;
  options.clique_time_limit_s = params.clique_time_limit_s;
  Result<solvers::PcmSelection> selection = solvers::pcm_select(set, pcm, options);
  if (!selection.ok()) return selection.status();
  timings.graph_s += selection->graph_seconds;
  timings.clique_s += selection->clique_seconds;
  std::vector<Match> kept;
  for (const std::size_t v : selection->kept) kept.push_back(tested[v]);
  return kept;
}

}  // namespace

Result<PreparedCloud> prepare_points(std::vector<Eigen::Vector3d> points,
                                     std::vector<Eigen::Matrix3d> measurement_covariances,
                                     const CovarianceParams& params) {
  if (Status s = params.validate(); !s.ok()) return s;
  if (points.size() < 3) {
    return Status(StatusCode::kTooFewCorrespondences,
                  "a cloud needs at least 3 points, got " + std::to_string(points.size()));
  }
  if (!measurement_covariances.empty() && measurement_covariances.size() != points.size()) {
    return invalid_argument("prepare_points: " + std::to_string(measurement_covariances.size()) +
                            " measurement covariances for " + std::to_string(points.size()) +
                            " points");
  }
  PreparedCloud out;
  out.points = std::move(points);
  out.tree = geometry::KdTree(out.points);
  CovarianceParams surface = params;
  surface.add_measurement = false;
  out.covariances = estimate_covariances(out.points, out.tree, surface);
  if (params.add_measurement && !measurement_covariances.empty()) {
    for (std::size_t i = 0; i < out.points.size(); ++i) {
      out.covariances[i] += measurement_covariances[i];
    }
    out.measurement_covariances = std::move(measurement_covariances);
  }
  return out;
}

Result<PreparedCloud> prepare_cloud(const PointCloud& cloud, const CovarianceParams& params) {
  if (Status s = params.validate(); !s.ok()) return s;
  if (Status s = cloud.validate("cloud"); !s.ok()) return s;
  std::vector<Eigen::Matrix3d> measurement;
  if (params.add_measurement) {
    measurement.reserve(cloud.size());
    for (const Eigen::Vector3d& p : cloud.points) {
      measurement.push_back(radar::measurement_covariance(p, params.noise));
    }
  }
  return prepare_points(cloud.points, std::move(measurement), params);
}

Status GicpParams::validate() const {
  if (max_iterations < 1) return invalid_argument("gicp max_iterations must be >= 1");
  if (!(max_correspondence_distance_m > 0.0)) {
    return invalid_argument("gicp max_correspondence_distance_m must be > 0");
  }
  if (min_correspondences < 3) return invalid_argument("gicp min_correspondences must be >= 3");
  if (max_graph_size < 3) return invalid_argument("gicp max_graph_size must be >= 3");
  if (!(euclidean_epsilon_m > 0.0) || !std::isfinite(euclidean_epsilon_m)) {
    return invalid_argument("gicp euclidean_epsilon_m must be > 0");
  }
  if (!(mahalanobis_tau > 0.0) || !std::isfinite(mahalanobis_tau)) {
    return invalid_argument("gicp mahalanobis_tau must be > 0");
  }
  if (!(association_sigma_m >= 0.0) || !std::isfinite(association_sigma_m)) {
    return invalid_argument("gicp association_sigma_m must be >= 0");
  }
  if (strategy.loss && strategy.loss->kind == LossStageKind::kGnc) {
    return invalid_argument("strategy '" + strategy.to_string() +
                            "': GNC is not available in radar GICP yet");
  }
  if (strategy.ransac) {
    return invalid_argument("strategy '" + strategy.to_string() +
                            "': RANSAC needs fixed correspondences; radar GICP re-associates "
                            "every iteration (use pcm:...)");
  }
  if (strategy.pcm) return solvers::validate_pcm_stage(*strategy.pcm);
  return ok_status();
}

GicpResult align(const PreparedCloud& source, const PreparedCloud& target,
                 const Eigen::Isometry3d& initial_guess, const GicpParams& params) {
  const auto start = Clock::now();
  GicpResult result;
  result.T_target_source = initial_guess;
  if (Status s = params.validate(); !s.ok()) {
    result.status = s;
    return result;
  }
  if (params.motion_prior &&
      !(params.motion_prior->origin.allFinite() && params.motion_prior->body_offset.allFinite() &&
        params.motion_prior->sqrt_information.allFinite())) {
    result.status = invalid_argument("the motion prior is not finite");
    return result;
  }
  if (!initial_guess.matrix().allFinite()) {
    result.status = invalid_argument("initial guess is not finite");
    return result;
  }
  Eigen::Quaterniond q(initial_guess.linear());
  q.normalize();
  Eigen::Vector3d t = initial_guess.translation();
  const double gate2 = params.max_correspondence_distance_m * params.max_correspondence_distance_m;
  bool converged = false;
  std::vector<Match> kept;
  for (int iteration = 0; iteration < params.max_iterations && !converged; ++iteration) {
    result.iterations = iteration + 1;
    // 1. Associate.
    const auto association_start = Clock::now();
    std::vector<Match> matches;
    for (std::size_t i = 0; i < source.size(); ++i) {
      const geometry::Neighbor nn =
          target.tree.nearest(q * source.points[i] + t, params.max_correspondence_distance_m);
      if (nn.index != UINT32_MAX && nn.squared_distance <= gate2) matches.push_back({i, nn.index});
    }
    result.timings.association_s += since(association_start);
    result.correspondences = matches.size();
    if (matches.size() < static_cast<std::size_t>(params.min_correspondences)) {
      result.status = Status(StatusCode::kTooFewCorrespondences,
                             std::to_string(matches.size()) + " matches within " +
                                 std::to_string(params.max_correspondence_distance_m) +
                                 " m (need " + std::to_string(params.min_correspondences) + ")");
      break;
    }
    // 2. Reject.
    kept = matches;
    if (params.strategy.pcm) {
      Result<std::vector<Match>> filtered =
          pcm_filter(matches, source, target, params, result.timings);
      if (!filtered.ok()) {
        result.status = filtered.status();
        break;
      }
      kept = std::move(*filtered);
      if (kept.size() < static_cast<std::size_t>(params.min_correspondences)) {
        result.status =
            Status(StatusCode::kTooFewCorrespondences,
                   "the maximum clique has " + std::to_string(kept.size()) + " matches (need " +
                       std::to_string(params.min_correspondences) + ")");
        break;
      }
    }
    // 3. Refine.
    const auto solve_start = Clock::now();
    double qp[4] = {q.x(), q.y(), q.z(), q.w()};
    double tp[3] = {t.x(), t.y(), t.z()};
    ceres::Problem problem;
    const Eigen::Matrix3d r0 = q.toRotationMatrix();
    for (const Match& m : kept) {
      Eigen::Matrix3d l;
      if (!GicpFactor::sqrt_information(source.covariances[m.source], target.covariances[m.target],
                                        r0, &l)) {
        continue;
      }
      ceres::LossFunction* loss =
          params.strategy.loss ? solvers::make_ceres_loss(params.strategy.loss->loss()).release()
                               : nullptr;
      problem.AddResidualBlock(new GicpFactor(source.points[m.source], target.points[m.target], l),
                               loss, qp, tp);
    }
    if (params.motion_prior) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<MotionPriorCost, 3, 4, 3>(
                                   new MotionPriorCost(*params.motion_prior)),
                               nullptr, qp, tp);
    }
    if (problem.NumResidualBlocks() == 0) {
      result.status = Status(StatusCode::kDegenerate, "no match has a usable covariance");
      break;
    }
    problem.SetManifold(qp, new ceres::EigenQuaternionManifold);
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = 10;
    options.num_threads = 1;
    options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    result.timings.solve_s += since(solve_start);
    const Eigen::Quaterniond q_new = Eigen::Quaterniond(qp[3], qp[0], qp[1], qp[2]).normalized();
    const Eigen::Vector3d t_new(tp[0], tp[1], tp[2]);
    if (!q_new.coeffs().allFinite() || !t_new.allFinite() || t_new.norm() > 1e6) {
      result.status = Status(StatusCode::kDiverged, "the estimate became non-finite or exploded");
      break;
    }
    const double dt = (t_new - t).norm();
    const double dr = q_new.angularDistance(q);
    q = q_new;
    t = t_new;
    converged = dt < params.translation_tolerance_m && dr < params.rotation_tolerance_rad;
  }
  result.T_target_source.linear() = q.toRotationMatrix();
  result.T_target_source.translation() = t;
  result.inliers.clear();
  for (const Match& m : kept) result.inliers.push_back(m.source);
  // Hessian of the whitened residuals w.r.t. the right perturbation [dt; dtheta].
  Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
  const Eigen::Matrix3d r = q.toRotationMatrix();
  for (const Match& m : kept) {
    Eigen::Matrix3d l;
    if (!GicpFactor::sqrt_information(source.covariances[m.source], target.covariances[m.target], r,
                                      &l)) {
      continue;
    }
    Eigen::Matrix<double, 3, 6> a;
    a.leftCols<3>() = -l * r;  // t <- t + R dt
    a.rightCols<3>() = l * r * geometry::skew(source.points[m.source]);
    if (params.strategy.loss) {
      const Eigen::Vector3d e = target.points[m.target] - (r * source.points[m.source] + t);
      a *= std::sqrt(params.strategy.loss->loss().weight((l * e).squaredNorm()));
    }
    h += a.transpose() * a;
  }
  if (params.motion_prior) {
    // r = L (t - origin - R b): dr/d(dt) = L R, dr/d(dtheta) = L R [b]x.
    const MotionPrior& prior = *params.motion_prior;
    Eigen::Matrix<double, 3, 6> a;
    a.leftCols<3>() = prior.sqrt_information * r;
    a.rightCols<3>() = prior.sqrt_information * r * geometry::skew(prior.body_offset);
    h += a.transpose() * a;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(h);
  result.hessian_eigenvalues = eig.eigenvalues();
  const double largest = std::max(1e-300, eig.eigenvalues()(5));
  result.degenerate = eig.eigenvalues()(0) < kDegenerateRatio * largest;
  if (!result.degenerate) result.covariance = h.inverse();
  if (result.status.ok() && !converged) {
    result.status =
        Status(StatusCode::kNotConverged,
               "stopped at the iteration limit (" + std::to_string(params.max_iterations) + ")");
  }
  result.timings.total_s = since(start);
  return result;
}

}  // namespace concord::radar_gicp
