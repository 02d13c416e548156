#include "concord/registration/registration.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <string>

#include "concord/registration/ransac.h"
#include "concord/registration/refine.h"
#include "concord/registration/scale_search.h"
#include "concord/solvers/gnc.h"
#include "concord/solvers/pcm.h"

namespace concord::registration {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::vector<Eigen::Vector3d> gather(const std::vector<Eigen::Vector3d>& points,
                                    const std::vector<std::size_t>& indices) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(indices.size());
  for (const std::size_t i : indices) out.push_back(points[i]);
  return out;
}

// |q - (s R p + t)|^2 whitened by the pair's covariance (or the isotropic sigma).
double whitened_sq(const CorrespondenceSet& set, std::size_t i, const geometry::Similarity& x,
                   double sigma) {
  const Eigen::Vector3d e = set.target[i] - x.apply(set.source[i]);
  if (!set.has_covariances()) return e.squaredNorm() / (sigma * sigma);
  const Eigen::Matrix3d cov = set.target_covariance[i] + x.scale * x.scale * x.rotation *
                                                             set.source_covariance[i] *
                                                             x.rotation.transpose();
  return e.dot(cov.ldlt().solve(e));
}

// Rotation needs three non-collinear points: fails when the selected source points lie on a line.
Status check_spread(const CorrespondenceSet& set, const std::vector<std::size_t>& selected) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const std::size_t i : selected) mean += set.source[i];
  mean /= static_cast<double>(selected.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const std::size_t i : selected) {
    const Eigen::Vector3d d = set.source[i] - mean;
    scatter += d * d.transpose();
  }
  const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues();
  if (!(eig[2] > 0.0)) {
    return Status(StatusCode::kDegenerate, "the selected source points all coincide");
  }
  if (eig[1] <= 1e-12 * eig[2]) {
    return Status(StatusCode::kDegenerate,
                  "the " + std::to_string(selected.size()) +
                      " selected source points are collinear: the rotation about their line "
                      "is unconstrained");
  }
  return ok_status();
}

}  // namespace

Status RegistrationParams::validate() const {
  if (!(std::isfinite(noise_bound) && noise_bound > 0.0)) {
    return invalid_argument("registration noise_bound must be finite and > 0");
  }
  if (!(std::isfinite(mahalanobis_tau) && mahalanobis_tau > 0.0)) {
    return invalid_argument("registration mahalanobis_tau must be > 0");
  }
  if (!(clique_time_limit_s >= 0.0)) return invalid_argument("clique_time_limit_s must be >= 0");
  if (ransac_max_iterations < 1) return invalid_argument("ransac_max_iterations must be >= 1");
  if (!(ransac_confidence > 0.0 && ransac_confidence < 1.0)) {
    return invalid_argument("ransac_confidence must be in (0, 1)");
  }
  if (threads < 0) return invalid_argument("threads must be >= 0");
  if (!(scale_grid_step > 0.0 && scale_grid_step <= 0.5)) {
    return invalid_argument("scale_grid_step must be in (0, 0.5]");
  }
  if (strategy.pcm) return solvers::validate_pcm_stage(*strategy.pcm);
  return ok_status();
}

Eigen::Isometry3d RegistrationResult::T_target_source() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = estimate.rotation;
  T.translation() = estimate.translation;
  return T;
}

std::string registration_strategy_forms() {
  return "none, mest:<kernel>[:<scale>], gnc:<tls|gm>[:<scale>], ransac[:<max_iterations>], "
         "pcm:<euclidean|mahalanobis>:<solver>[:<threshold>], pcm:...+mest:... / +gnc:..., "
         "ransac+mest:... / +gnc:...";
}

RegistrationResult register_correspondences(const CorrespondenceSet& set,
                                            const RegistrationParams& params) {
  const auto start = Clock::now();
  RegistrationResult out;
  auto fail = [&](Status status) {
    out.status = std::move(status);
    out.timings.total_s = since(start);
    return out;
  };
  if (Status s = params.validate(); !s.ok()) return fail(s);
  if (Status s = set.validate(); !s.ok()) return fail(s);
  if (set.size() < 3) {
    return fail(
        Status(StatusCode::kTooFewCorrespondences,
               "registration needs >= 3 correspondences, got " + std::to_string(set.size())));
  }
  const bool with_scale = params.estimate_scale;
  const double sigma = params.noise_bound / 3.0;
  const RejectionStrategy& strategy = params.strategy;

  // 1. Consensus stage: which correspondences go on.
  std::vector<std::size_t> selected;
  if (strategy.pcm) {
    solvers::PcmOptions options;
    options.euclidean_epsilon_m = 2.0 * params.noise_bound;
    options.mahalanobis_tau = params.mahalanobis_tau;
    options.clique_time_limit_s = params.clique_time_limit_s;
    options.threads = params.threads;
    // Similarity: the scale search picks the scale whose consistency graph has the largest
    // clique; PCM then runs on the source scaled by it, like the rigid case.
    CorrespondenceSet tested = set;
    if (with_scale) {
      ScaleSearchParams search;
      search.noise_bound = params.noise_bound;
      search.log_step = params.scale_grid_step;
      search.solver = strategy.pcm->solver;
      search.clique_time_limit_s = params.clique_time_limit_s;
      search.threads = params.threads;
      Result<ScaleSearchResult> found = search_scale(set, search);
      if (!found.ok()) return fail(found.status());
      out.timings.scale_s = found->seconds;
      out.scale_prior = found->scale;
      out.scale_hypotheses = found->hypotheses;
      for (Eigen::Vector3d& p : tested.source) p *= found->scale;
      for (Eigen::Matrix3d& c : tested.source_covariance) c *= found->scale * found->scale;
    }
    Result<solvers::PcmSelection> pcm = solvers::pcm_select(tested, *strategy.pcm, options);
    if (!pcm.ok()) return fail(pcm.status());
    out.timings.graph_s = pcm->graph_seconds;
    out.timings.clique_s = pcm->clique_seconds;
    out.graph_edges = pcm->graph_edges;
    out.graph_density = pcm->graph_density;
    out.clique_proven_optimal = pcm->proven_optimal;
    out.clique_time_limit_hit = pcm->time_limit_hit;
    selected = pcm->kept;
  } else if (strategy.ransac) {
    RansacParams ransac;
    ransac.noise_bound = params.noise_bound;
    ransac.estimate_scale = with_scale;
    ransac.max_iterations = strategy.ransac->max_iterations.value_or(params.ransac_max_iterations);
    ransac.confidence = params.ransac_confidence;
    ransac.seed = params.seed;
    const auto ransac_start = Clock::now();
    Result<RansacResult> r = ransac_register(set, ransac);
    out.timings.ransac_s = since(ransac_start);
    if (!r.ok()) return fail(r.status());
    out.ransac_iterations = r->iterations;
    out.ransac_hit_iteration_limit = r->hit_iteration_limit;
    selected = r->inliers;
  } else {
    selected.resize(set.size());
    for (std::size_t i = 0; i < set.size(); ++i) selected[i] = i;
  }
  if (selected.size() < 3) {
    return fail(Status(StatusCode::kTooFewCorrespondences,
                       "only " + std::to_string(selected.size()) +
                           " mutually consistent correspondences (need >= 3); is the noise "
                           "bound too small?"));
  }
  if (Status s = check_spread(set, selected); !s.ok()) return fail(s);

  // 2. Closed form on the selection.
  Result<geometry::Similarity> initial =
      geometry::umeyama(gather(set.source, selected), gather(set.target, selected), with_scale);
  if (!initial.ok()) return fail(initial.status());

  // 3. GNC (weighted closed form) narrows the selection further.
  if (strategy.loss && strategy.loss->kind == LossStageKind::kGnc) {
    const auto gnc_start = Clock::now();
    const std::vector<Eigen::Vector3d> src = gather(set.source, selected);
    const std::vector<Eigen::Vector3d> dst = gather(set.target, selected);
    geometry::Similarity current = *initial;
    auto solve = [&](const std::vector<double>& weights) -> Result<std::vector<double>> {
      Result<geometry::Similarity> fit = geometry::umeyama(src, dst, with_scale, weights);
      if (!fit.ok()) return fit.status();
      current = *fit;
      std::vector<double> r2(selected.size());
      for (std::size_t k = 0; k < selected.size(); ++k) {
        r2[k] = whitened_sq(set, selected[k], current, sigma);
      }
      return r2;
    };
    solvers::GncParams gnc;
    gnc.kernel = strategy.loss->kernel;
    gnc.scale = strategy.loss->loss().scale;
    const solvers::GncResult result = solvers::run_gnc(selected.size(), solve, gnc);
    out.timings.gnc_s = since(gnc_start);
    out.gnc_iterations = result.iterations;
    if (!result.status.ok() && result.status.code() != StatusCode::kNotConverged) {
      return fail(Status(result.status.code(), "gnc: " + result.status.message()));
    }
    std::vector<std::size_t> kept;
    for (std::size_t k = 0; k < selected.size(); ++k) {
      if (result.weights[k] > 0.5) kept.push_back(selected[k]);
    }
    if (kept.size() < 3) {
      return fail(
          Status(StatusCode::kTooFewCorrespondences,
                 "gnc kept " + std::to_string(kept.size()) + " correspondences (need >= 3)"));
    }
    selected = std::move(kept);
    if (Status s = check_spread(set, selected); !s.ok()) return fail(s);
    initial =
        geometry::umeyama(gather(set.source, selected), gather(set.target, selected), with_scale);
    if (!initial.ok()) return fail(initial.status());
  }

  // 4. Ceres refinement (with the M-estimator, if any) and the covariance.
  RefineParams refine;
  refine.estimate_scale = with_scale;
  refine.isotropic_sigma = sigma;
  refine.compute_covariance = params.compute_covariance;
  if (strategy.loss && strategy.loss->kind == LossStageKind::kMEstimator) {
    refine.loss = strategy.loss->loss();
  }
  const auto refine_start = Clock::now();
  Result<RefineResult> refined = refine_similarity(set, selected, *initial, refine);
  out.timings.refine_s = since(refine_start);
  if (!refined.ok()) return fail(refined.status());
  out.estimate = refined->estimate;
  out.covariance = refined->covariance;
  if (refine.loss) {
    // An M-estimator keeps everything with some weight; report those it trusts at least half.
    std::vector<std::size_t> trusted;
    for (std::size_t k = 0; k < selected.size(); ++k) {
      if (refine.loss->weight(refined->residual_norms_sq[k]) >= 0.5) trusted.push_back(selected[k]);
    }
    selected = std::move(trusted);
  }
  out.inliers = std::move(selected);
  out.timings.total_s = since(start);
  return out;
}

}  // namespace concord::registration
