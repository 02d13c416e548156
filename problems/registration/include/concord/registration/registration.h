// Correspondence registration: the rigid or similarity transform between two 3D point sets from
// N putative correspondences with up to 99% outliers (TEASER++'s problem), with every rejection
// strategy concord has, so they compare on the same data:
//
//   none                 closed form (Umeyama) on all, then least-squares refinement
//   mest:<kernel>        closed form on all, then Ceres refinement with the kernel
//   gnc:<tls|gm>         GNC with the weighted closed form inside, refinement on its inliers
//   ransac[:<max_it>]    seeded RANSAC (ransac.h), refinement on its consensus set
//   pcm:<inv>:<solver>   max clique of the consistency graph (euclidean: epsilon = 2 noise
//                        bounds; mahalanobis: tau, needs covariances), closed form on the
//                        clique, refinement on it
//   pcm:...+mest/gnc:... the clique, then the kernel / GNC on the clique only
//
// Noise bound b: the largest residual |q - (s R p + t)| of an inlier, in target units. It sets
// the invariant's epsilon (2b, both ends of a distance carry error), RANSAC's inlier test (b),
// and, for sets without covariances, the whitening sigma = b / 3, so the default TLS / Tukey
// scales (3 and 4.69 whitened sigmas) cut at about the noise bound.
//
// Similarity mode (estimate_scale): with a pcm stage the scale comes first from the scale search
// (scale_search.h: the grid hypothesis whose consistency graph has the largest clique; ratio
// votes alone lose the scale at high outlier rates); PCM then runs on the source scaled by it,
// and the final closed form and the refinement estimate s jointly with R and t. Other
// strategies estimate s in their closed form.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "concord/core/correspondence.h"
#include "concord/core/rejection.h"
#include "concord/core/result.h"
#include "concord/geometry/umeyama.h"

namespace concord::registration {

struct RegistrationParams {
  RejectionStrategy strategy;  // set by the caller; default-constructed = none
  double noise_bound = 0.01;   // b, target units (see above)
  bool estimate_scale = false;
  double scale_grid_step = 0.02;     // similarity + pcm: log-scale step of the scale search
  double mahalanobis_tau = 6.63;     // default tau of pcm:mahalanobis (chi^2(1) 0.99 quantile)
  double clique_time_limit_s = 0.0;  // 0 = none (exact clique proven)
  long long ransac_max_iterations = 10000;  // when the ransac stage gives none
  double ransac_confidence = 0.999;
  std::uint64_t seed = 0;  // RANSAC's sampling
  bool compute_covariance = true;
  int threads = 1;  // graph build / clique; results do not depend on it
  Status validate() const;
};

struct RegistrationTimings {
  double scale_s = 0, graph_s = 0, clique_s = 0, ransac_s = 0, gnc_s = 0, refine_s = 0, total_s = 0;
};

struct RegistrationResult {
  Status status;                     // ok, or why there is no estimate
  geometry::Similarity estimate;     // q = s R p + t
  std::vector<std::size_t> inliers;  // correspondences the estimate rests on, ascending
  Eigen::MatrixXd covariance;        // refine.h order; empty when not computed or degenerate
  // Diagnostics.
  double scale_prior = 1.0;          // the scale search's answer (similarity mode with pcm)
  std::size_t scale_hypotheses = 0;  // grid points the scale search scored
  std::size_t graph_edges = 0;
  double graph_density = 0.0;
  bool clique_proven_optimal = false;
  bool clique_time_limit_hit = false;
  long long ransac_iterations = 0;
  bool ransac_hit_iteration_limit = false;
  int gnc_iterations = 0;
  RegistrationTimings timings;

  Eigen::Isometry3d T_target_source() const;  // rotation and translation; the scale is separate
};

RegistrationResult register_correspondences(const CorrespondenceSet& set,
                                            const RegistrationParams& params);

// The strategy forms registration accepts (for CLI help and error messages).
std::string registration_strategy_forms();

}  // namespace concord::registration
