#include "concord/radar_gicp/gicp.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include "concord/geometry/se3.h"
#include "concord/radar_gicp/gicp_factor.h"
#include "concord/solvers/ceres_loss.h"
#include "concord/solvers/gnc.h"
#include "concord/solvers/pcm.h"
#include "prediction_gate.h"

namespace concord::radar_gicp {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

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

// The rotation prior as a Ceres residual on q: L times the rotation vector of R_prior^T R.
struct RotationPriorCost {
  explicit RotationPriorCost(const RotationPrior& prior) : prior_(prior) {}
  template <typename T>
  bool operator()(const T* q, T* residual) const {
    const Eigen::Quaternion<T> rotation(q[3], q[0], q[1], q[2]);
    const Eigen::Quaternion<T> error = prior_.rotation.cast<T>().conjugate() * rotation;
    // q and -q are the same rotation; the positive scalar part gives the shorter rotation vector.
    const T sign = error.w() < T(0) ? T(-1) : T(1);
    const T wxyz[4] = {sign * error.w(), sign * error.x(), sign * error.y(), sign * error.z()};
    T rotation_vector[3];
    ceres::QuaternionToAngleAxis(wxyz, rotation_vector);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> out(residual);
    out = prior_.sqrt_information.cast<T>() *
          Eigen::Map<const Eigen::Matrix<T, 3, 1>>(rotation_vector);
    return true;
  }
  RotationPrior prior_;
};

// Relative eigenvalue below which a Hessian direction counts as unconstrained.
constexpr double kDegenerateRatio = 1e-6;

// GNC (gnc:tls, gnc:gm) folded into the ICP loop. The paper's outer loop alternates weights and
// a weighted solve on fixed correspondences, annealing mu between rounds; here the
// correspondences change every iteration, so each ICP iteration is one round: the new
// matches' whitened residuals at the current estimate give their weights at the current mu
// (solvers::gnc_weight), one weighted Ceres solve follows, then mu anneals. mu starts as in
// the paper from the first iteration's residuals. The factor is the paper's 1.4 or, when that
// would not finish in time, the one that ends the annealing kSettleIterations before
// max_iterations, so that the last iterations run on final weights and can converge.
class GncSchedule {
 public:
  // TLS ends at mu = 100: weights are fractional only within 1% of the threshold.
  static constexpr double kTlsFinalMu = 100.0;
  static constexpr int kSettleIterations = 5;

  GncSchedule(RobustKernel kernel, double scale, int max_iterations)
      : kernel_(kernel),
        c2_(scale * scale),
        rounds_(std::max(1, max_iterations - kSettleIterations)) {}

  // The weights of the current matches from their squared whitened residuals.
  void weights(const std::vector<double>& r2, std::vector<double>& w) {
    if (!started_) start(r2);
    w.resize(r2.size());
    for (std::size_t i = 0; i < r2.size(); ++i) {
      w[i] = solvers::gnc_weight(kernel_, r2[i], std::sqrt(c2_), mu_);
    }
  }

  void anneal() {
    if (kernel_ == RobustKernel::kTruncatedLeastSquares) {
      mu_ = std::min(kTlsFinalMu, mu_ * factor_);
    } else {
      mu_ = std::max(1.0, mu_ / factor_);
    }
  }

  bool annealed() const {
    return started_ &&
           (kernel_ == RobustKernel::kTruncatedLeastSquares ? mu_ >= kTlsFinalMu : mu_ <= 1.0);
  }

 private:
  void start(const std::vector<double>& r2) {
    started_ = true;
    const double max_r2 = r2.empty() ? 0.0 : *std::max_element(r2.begin(), r2.end());
    const double paper_factor = solvers::GncParams{}.mu_factor;
    if (kernel_ == RobustKernel::kTruncatedLeastSquares) {
      // All residuals within the convex range already: nothing to anneal.
      mu_ = 2.0 * max_r2 > c2_ ? std::min(kTlsFinalMu, c2_ / (2.0 * max_r2 - c2_)) : kTlsFinalMu;
      factor_ = std::max(paper_factor, std::pow(kTlsFinalMu / mu_, 1.0 / rounds_));
    } else {
      mu_ = std::max(1.0, 2.0 * max_r2 / c2_);
      factor_ = std::max(paper_factor, std::pow(mu_, 1.0 / rounds_));
    }
  }

  RobustKernel kernel_;
  double c2_;
  int rounds_;
  bool started_ = false;
  double mu_ = 1.0;
  double factor_ = 1.4;
};

// What one ICP iteration's PCM stage leaves the next. A pair's consistency depends only on the
// two matches' points and covariances, so among the matches that persist (same source and target
// point) the graph's edges carry over and the last clique is still a clique: the next graph
// copies those edges, and its clique search starts from that clique (kept unless a larger one
// exists, which also keeps ICP from alternating between equally large cliques). Matches are
// sorted by source index throughout.
struct PcmMemory {
  std::vector<Match> tested;  // the graph's vertices
  ConsistencyGraph graph;
  std::vector<std::size_t> clique;  // indices into `tested`
};

// For each match of `now`, its index in `before` (kNewVertex when absent); both sorted by source.
std::vector<std::size_t> positions_in(const std::vector<Match>& now,
                                      const std::vector<Match>& before) {
  std::vector<std::size_t> out(now.size(), kNewVertex);
  for (std::size_t v = 0, p = 0; v < now.size(); ++v) {
    while (p < before.size() && before[p].source < now[v].source) ++p;
    if (p < before.size() && before[p].source == now[v].source &&
        before[p].target == now[v].target) {
      out[v] = p;
    }
  }
  return out;
}

// The PCM stage: the matches in the largest mutually consistent subset. `memory` holds the last
// iteration's stage (empty in the first) and receives this one's; memory.tested are the matches
// the clique was sought among.
Result<std::vector<Match>> pcm_filter(const std::vector<Match>& matches,
                                      const PreparedCloud& source, const PreparedCloud& target,
                                      const GicpParams& params, GicpResult& result,
                                      PcmMemory& memory) {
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
  if (!memory.tested.empty()) {
    options.previous_graph = &memory.graph;
    options.previous_vertex = positions_in(tested, memory.tested);
    if (params.pcm_warm_start) {
      std::vector<bool> was_in_clique(memory.tested.size(), false);
      for (const std::size_t p : memory.clique) was_in_clique[p] = true;
      for (std::size_t v = 0; v < tested.size(); ++v) {
        const std::size_t p = options.previous_vertex[v];
        if (p != kNewVertex && was_in_clique[p]) options.initial_clique.push_back(v);
      }
    }
  }
  Result<solvers::PcmSelection> selection = solvers::pcm_select(set, pcm, options);
  if (!selection.ok()) return selection.status();
  result.timings.graph_s += selection->graph_seconds;
  result.timings.clique_s += selection->clique_seconds;
  result.clique_time_limits_hit += selection->time_limit_hit ? 1 : 0;
  if (params.pcm_observer) {
    params.pcm_observer({result.iterations - 1, &selection->graph, &options.initial_clique,
                         &selection->kept, selection->proven_optimal});
  }
  std::vector<Match> kept;
  for (const std::size_t v : selection->kept) kept.push_back(tested[v]);
  memory.tested = std::move(tested);
  memory.graph = std::move(selection->graph);
  memory.clique = std::move(selection->kept);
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
  SurfaceEstimate estimate = estimate_surface(out.points, out.tree, surface);
  out.covariances = std::move(estimate.covariances);
  out.normals = std::move(estimate.normals);
  out.k = estimate.k;
  out.neighbors = std::move(estimate.neighbors);
  out.neighbor_radius = std::move(estimate.neighbor_radius);
  out.separation = std::move(estimate.separation);
  if (params.add_measurement && !measurement_covariances.empty()) {
    for (std::size_t i = 0; i < out.points.size(); ++i) {
      out.covariances[i] += measurement_covariances[i];
    }
    out.measurement_covariances = std::move(measurement_covariances);
  }
  return out;
}

geometry::Neighbor PreparedCloud::nearest(const Eigen::Vector3d& query, double max_distance,
                                          std::uint32_t hint) const {
  const auto gated = [max_distance](const geometry::Neighbor& n) {
    return n.squared_distance <= max_distance * max_distance
               ? n
               : geometry::Neighbor{UINT32_MAX, max_distance * max_distance};
  };
  if (hint < points.size() && k > 0) {
    geometry::Neighbor best{hint, (points[hint] - query).squaredNorm()};
    const double to_hint = std::sqrt(best.squared_distance);
    // Rounding margin for the strict inequalities below: no other point may tie.
    const auto margin = [to_hint](double radius) { return 1e-9 * (radius + to_hint) + 1e-12; };
    // Every other point is at least separation from the hint, so at least separation - to_hint
    // from the query: farther than the hint when to_hint < separation / 2.
    if (2.0 * to_hint < separation[hint] - margin(separation[hint])) return gated(best);
    const std::uint32_t* row = neighbors.data() + static_cast<std::size_t>(hint) * k;
    for (std::size_t j = 0; j < k; ++j) {
      const geometry::Neighbor n{row[j], (points[row[j]] - query).squaredNorm()};
      if (n.squared_distance < best.squared_distance ||
          (n.squared_distance == best.squared_distance && n.index < best.index)) {
        best = n;
      }
    }
    // Strictly inside the certified radius: no outside point can be closer or tie.
    const double certified = neighbor_radius[hint] - to_hint;
    if (std::sqrt(best.squared_distance) < certified - margin(neighbor_radius[hint])) {
      return gated(best);
    }
  }
  return tree.nearest(query, max_distance, hint);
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
  if (!(prediction_gate_chi2 > 0.0) || !std::isfinite(prediction_gate_chi2)) {
    return invalid_argument("gicp prediction_gate_chi2 must be > 0");
  }
  if (!(body_gate_radius_m > 0.0) || !std::isfinite(body_gate_radius_m)) {
    return invalid_argument("gicp body_gate_radius_m must be > 0");
  }
  if (body_gate && !prediction_gate) {
    return invalid_argument(
        "gicp body_gate needs prediction_gate (it tests bodies of the "
        "matches that gate admits)");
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
  if (params.rotation_prior && !(params.rotation_prior->rotation.coeffs().allFinite() &&
                                 params.rotation_prior->sqrt_information.allFinite())) {
    result.status = invalid_argument("the rotation prior is not finite");
    return result;
  }
  if (!initial_guess.matrix().allFinite()) {
    result.status = invalid_argument("initial guess is not finite");
    return result;
  }
  std::optional<PredictionGate> prediction_gate;  // on, and both priors given
  if (params.prediction_gate && params.motion_prior && params.rotation_prior) {
    const std::optional<Eigen::Matrix3d> translation_cov =
        PredictionGate::covariance_of(params.motion_prior->sqrt_information);
    const std::optional<Eigen::Matrix3d> rotation_cov =
        PredictionGate::covariance_of(params.rotation_prior->sqrt_information);
    if (!translation_cov || !rotation_cov) {
      result.status =
          invalid_argument("the prediction gate needs priors whose information has full rank");
      return result;
    }
    prediction_gate.emplace(source, *params.motion_prior, *translation_cov, *params.rotation_prior,
                            *rotation_cov, params.prediction_gate_chi2);
  }
  Eigen::Quaterniond q(initial_guess.linear());
  q.normalize();
  Eigen::Vector3d t = initial_guess.translation();
  const double gate2 = params.max_correspondence_distance_m * params.max_correspondence_distance_m;
  bool converged = false;
  std::vector<Match> kept;
  const bool gnc = params.strategy.loss && params.strategy.loss->kind == LossStageKind::kGnc;
  std::optional<GncSchedule> schedule;
  if (gnc) {
    schedule.emplace(params.strategy.loss->kernel, params.strategy.loss->loss().scale,
                     params.max_iterations);
  }
  std::vector<double> gnc_weights;  // of `kept`, in the last iteration
  // The last iteration's PCM stage. The strategy's rejections are the matches it judged (PCM:
  // pcm_memory.tested; GNC alone: all, which are `kept`) that are not inliers.
  PcmMemory pcm_memory;
  // Each source point's nearest target point under the current estimate; the previous
  // iteration's is the hint of PreparedCloud::nearest.
  std::vector<geometry::Neighbor> nearest(source.size(), geometry::Neighbor{UINT32_MAX, 0.0});
  std::vector<unsigned char> held_as_body(source.size(), 0);  // GicpParams::body_gate
  for (int iteration = 0; iteration < params.max_iterations && !converged; ++iteration) {
    result.iterations = iteration + 1;
    // 1. Associate.
    const auto association_start = Clock::now();
    // In the source tree's leaf order, so that a point without a match of its own from the last
    // iteration (all of them in the first) takes its spatial predecessor's as the hint.
    std::uint32_t last_found = UINT32_MAX;
    for (const std::uint32_t i : source.tree.leaf_order()) {
      const std::uint32_t hint = nearest[i].index != UINT32_MAX ? nearest[i].index : last_found;
      nearest[i] =
          target.nearest(q * source.points[i] + t, params.max_correspondence_distance_m, hint);
      if (nearest[i].index != UINT32_MAX) last_found = nearest[i].index;
    }
    std::vector<Match> matches;
    result.prediction_gated = 0;
    for (std::size_t i = 0; i < source.size(); ++i) {
      if (nearest[i].index == UINT32_MAX || nearest[i].squared_distance > gate2) continue;
      const Match m{i, nearest[i].index};
      if (prediction_gate && !prediction_gate->admits(m, target)) {
        ++result.prediction_gated;
      } else {
        matches.push_back(m);
      }
    }
    if (prediction_gate && params.body_gate) {
      // A source point once held back as part of a moving body stays held back: the set only
      // grows, so a body on the edge of the bound cannot flip in and out and keep ICP from
      // converging.
      const auto unheld = [&held_as_body](std::vector<Match> all) {
        std::erase_if(all, [&](const Match& m) { return held_as_body[m.source] != 0; });
        return all;
      };
      const std::size_t before = matches.size();
      matches = unheld(std::move(matches));
      for (const std::size_t i : prediction_gate->bodies_off_prediction(
               matches, source, target, params.body_gate_radius_m)) {
        held_as_body[i] = 1;
      }
      matches = unheld(std::move(matches));
      result.body_gated = before - matches.size();
    }
    result.timings.association_s += since(association_start);
    result.correspondences = matches.size();
    if (matches.size() < static_cast<std::size_t>(params.min_correspondences)) {
      std::string message = std::to_string(matches.size()) + " matches within ";
      message += format_number(params.max_correspondence_distance_m);
      message += " m";
      if (prediction_gate) {
        message += " and the prediction gate (";
        message += std::to_string(result.prediction_gated);
        message += " held back";
        if (params.body_gate) {
          message += ", the body gate ";
          message += std::to_string(result.body_gated);
        }
        message += ")";
      }
      message += " (need ";
      message += std::to_string(params.min_correspondences);
      message += ")";
      result.status = Status(StatusCode::kTooFewCorrespondences, message);
      break;
    }
    // The matches `kept` and the inliers come from (an iteration that stops here leaves the
    // last solved iteration's).
    result.matched.clear();
    for (const Match& m : matches) result.matched.push_back(m.source);
    // 2. Reject.
    kept = matches;
    gnc_weights.clear();
    if (params.strategy.pcm) {
      Result<std::vector<Match>> filtered =
          pcm_filter(matches, source, target, params, result, pcm_memory);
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
    std::vector<Eigen::Matrix3d> whitening(kept.size());
    std::vector<unsigned char> usable(kept.size(), 0);
    std::vector<double> residual_sq(kept.size(), 0.0);
    for (std::size_t k = 0; k < kept.size(); ++k) {
      const Match& m = kept[k];
      usable[k] =
          match_whitening(params.cost, source.covariances[m.source], target.covariances[m.target],
                          target.normals[m.target], r0, &whitening[k]);
      if (gnc && usable[k]) {  // only GNC weighs by the residual before the solve
        const Eigen::Vector3d e = target.points[m.target] - (r0 * source.points[m.source] + t);
        residual_sq[k] = (whitening[k] * e).squaredNorm();
      }
    }
    if (gnc) schedule->weights(residual_sq, gnc_weights);
    // An M-estimator's kernel is applied by Ceres per residual block: one block per match.
    // Otherwise (plain, PCM's clique, GNC's weights folded into L) one condensed block holds
    // the exact sum of all their costs.
    const bool m_estimator = params.strategy.loss && !gnc;
    std::vector<CondensedGicpFactor::Match> batch;
    for (std::size_t k = 0; k < kept.size(); ++k) {
      if (!usable[k] || (gnc && !(gnc_weights[k] > 0.0))) continue;
      const Match& m = kept[k];
      const Eigen::Matrix3d l = gnc ? std::sqrt(gnc_weights[k]) * whitening[k] : whitening[k];
      if (m_estimator) {
        problem.AddResidualBlock(
            new GicpFactor(source.points[m.source], target.points[m.target], l),
            solvers::make_ceres_loss(params.strategy.loss->loss()).release(), qp, tp);
      } else {
        batch.push_back({source.points[m.source], target.points[m.target], l});
      }
    }
    if (!batch.empty()) {
      problem.AddResidualBlock(new CondensedGicpFactor(batch), nullptr, qp, tp);
    }
    if (params.motion_prior) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<MotionPriorCost, 3, 4, 3>(
                                   new MotionPriorCost(*params.motion_prior)),
                               nullptr, qp, tp);
    }
    if (params.rotation_prior) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RotationPriorCost, 3, 4>(
                                   new RotationPriorCost(*params.rotation_prior)),
                               nullptr, qp);
    }
    if (problem.NumResidualBlocks() == 0) {
      result.status =
          gnc ? Status(StatusCode::kTooFewCorrespondences, "GNC gave every match zero weight")
              : Status(StatusCode::kDegenerate, std::string("no match has a usable ") +
                                                    (params.cost == RegistrationCost::kPointToPlane
                                                         ? "target normal and covariance"
                                                         : "covariance"));
      break;
    }
    problem.SetManifold(qp, new ceres::EigenQuaternionManifold);
    ceres::Solver::Options options;
    // Six unknowns: the normal equations are as good as QR and cheaper over per-match blocks.
    options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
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
    if (gnc) {
      converged = converged && schedule->annealed();
      schedule->anneal();
    }
  }
  result.T_target_source.linear() = q.toRotationMatrix();
  result.T_target_source.translation() = t;
  result.inliers.clear();
  for (std::size_t k = 0; k < kept.size(); ++k) {
    // GNC's inliers: the matches it trusts at least half in the last round.
    if (gnc && k < gnc_weights.size() && !(gnc_weights[k] >= 0.5)) continue;
    result.inliers.push_back(kept[k].source);
  }
  std::vector<unsigned char> inlier(source.size(), 0);
  for (const std::size_t i : result.inliers) inlier[i] = 1;
  static const std::vector<Match> kNothingJudged;  // none and M-estimators reject nothing
  const std::vector<Match>& judged = params.strategy.pcm ? pcm_memory.tested
                                     : gnc               ? kept
                                                         : kNothingJudged;
  for (const Match& m : judged) {
    if (!inlier[m.source]) result.rejected.push_back(m.source);
  }
  // Hessian of the whitened residuals w.r.t. the right perturbation [dt; dtheta].
  Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
  const Eigen::Matrix3d r = q.toRotationMatrix();
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const Match& m = kept[k];
    Eigen::Matrix3d l;
    if (!match_whitening(params.cost, source.covariances[m.source], target.covariances[m.target],
                         target.normals[m.target], r, &l)) {
      continue;
    }
    Eigen::Matrix<double, 3, 6> a;
    a.leftCols<3>() = -l * r;  // t <- t + R dt
    a.rightCols<3>() = l * r * geometry::skew(source.points[m.source]);
    if (gnc) {
      if (k < gnc_weights.size()) a *= std::sqrt(gnc_weights[k]);
    } else if (params.strategy.loss) {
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
  if (params.rotation_prior) {
    // d log(R_prior^T R exp(dtheta)) / d dtheta = Jr^-1 of the residual rotation, which is the
    // identity to first order in its angle (the prior's spread is a fraction of a degree).
    const Eigen::Matrix3d& l = params.rotation_prior->sqrt_information;
    h.bottomRightCorner<3, 3>() += l.transpose() * l;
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
