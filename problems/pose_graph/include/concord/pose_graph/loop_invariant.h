// The PCM loop-closure invariant (Mangelson, Dominic, Eustice, Vasudevan, ICRA 2018).
//
// Two loop closures a = (i_a -> j_a, Z_a) and b = (i_b -> j_b, Z_b) are consistent when the loop
//   L = Z_a D(j_a, j_b) Z_b^-1 D(i_b, i_a)
// is the identity up to noise, where D(u, v) = X_u^-1 X_v is the odometry chain from u to v
// (X: dead reckoning along the odometry edges). The score is the squared Mahalanobis norm of
// e = se3_log(L) with its first-order covariance, propagated with SE(3) adjoints (right
// perturbations): a chain's covariance is Ad_{X_v}^-1 (S_v - S_u) Ad_{X_v}^-T with prefix sums
// S_n = sum_{k<n} Ad_{X_{k+1}} Sigma_k Ad_{X_{k+1}}^T, so each pair costs O(1). Correlation
// between the two chains where they overlap is ignored (as in the reference implementations).
// 2D graphs use the x, y, yaw components. Threshold: the chi^2(d) 0.999 quantile by default
// (16.27 for d = 3, 22.46 for d = 6), not 0.99: L closures give L^2/2 pair tests, a per-pair
// false rejection rate alpha breaks about alpha L^2 / 2 edges between true closures, and the
// clique must then drop a vertex cover of them. On sphere2500 (2450 closures) 0.99 drops 7% of
// the true closures, 0.999 2% (docs/results.md).
//
// Several chains (a multi-robot graph, each robot's poses keyed by consecutive ids, GTSAM symbols
// in g2o files; or one robot whose odometry broke): a chain is a run of consecutive poses joined by
// odometry. Two closures form a loop when their ends lie on the same pair of chains (in either
// orientation: one written the other way round is inverted first), as PCM's multi-robot map merging
// pairs inter-robot measurements (Mangelson et al.); closures on different pairs of chains share
// no loop, nothing refutes either, and their pair counts as consistent. The consistency graph is
// then the join of each chain pair's own graph, and its maximum clique the union of theirs: PCM on
// every pair of chains (robot a's closures, robot b's, those between a and b) in one search. A
// closure between two chains has no loop of its own (closure_score: infinity).
#pragma once

#include <vector>

#include "concord/core/invariant.h"
#include "concord/core/result.h"
#include "concord/geometry/se3.h"
#include "concord/pose_graph/pose_graph.h"

namespace concord::pose_graph {

// chi^2 quantile at probability 0.999 for d = 3 or 6 degrees of freedom.
double chi2_999(int dof);
// The median of chi^2 for d = 3 or 6 degrees of freedom.
double chi2_median(int dof);
// The x with P(chi^2_d > x) = tail, d = 3 or 6, tail in (0, 1): from the closed-form survival
// functions of those two degrees of freedom, solved by bisection (to far smaller tails than the
// fixed quantiles above: a family-wise level over thousands of closures).
double chi2_upper_quantile(int dof, double tail);

// Covariance (6x6, zero outside the active dimensions io::active_dimensions) from an
// information matrix.
geometry::Matrix6d covariance_of(const io::Matrix6d& information, const std::vector<int>& active);

// The active-dimension part (io::active_dimensions) of a 6-vector / 6x6 matrix, in
// fixed-capacity storage (these run L^2/2 times: no heap allocation).
using ActiveVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
using ActiveMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
ActiveVector active_part(const geometry::Vector6d& full, const std::vector<int>& active);
ActiveMatrix active_part(const geometry::Matrix6d& full, const std::vector<int>& active);

// e^T S^-1 e over the active dimensions; infinity when S is not positive definite there.
double mahalanobis(const geometry::Vector6d& e, const geometry::Matrix6d& cov,
                   const std::vector<int>& active);

// A loop's error se3_log(L) and its first-order covariance.
struct LoopResidual {
  geometry::Vector6d error;
  geometry::Matrix6d covariance;
};

class LoopClosureInvariant final : public PairwiseInvariant {
 public:
  // Vertices are graph.loop_closures in order.
  static Result<LoopClosureInvariant> create(const PoseGraph& graph, double threshold);
  // The same with each edge's covariance given (graph.edges order, zero outside the active
  // dimensions) instead of the inverse of its information. The covariances enter linearly, so
  // an invariant built from one part of every covariance (say the odometry's translation block)
  // gives that part's share of each loop's covariance (information calibration uses this).
  static Result<LoopClosureInvariant> create(
      const PoseGraph& graph, double threshold,
      const std::vector<geometry::Matrix6d>& edge_covariances);

  std::size_t size() const override { return closures_.size(); }
  std::string name() const override { return "loop"; }
  double score(std::size_t a, std::size_t b) const override;
  // One closure against the odometry alone: the squared Mahalanobis norm of
  // se3_log(Z^-1 D(from, to)), chi^2(d) for a correct closure when the information is right.
  double closure_score(std::size_t a) const;
  double threshold() const override { return threshold_; }

  // closure_score's loop; zero error and covariance for a closure between two chains.
  LoopResidual closure_residual(std::size_t a) const;
  // score's loop; zero error and covariance for a pair that is not comparable.
  LoopResidual pair_residual(std::size_t a, std::size_t b) const;
  // Whether a and b form a loop: their ends on the same pair of chains, either way round.
  bool comparable(std::size_t a, std::size_t b) const;
  bool closure_within_chain(std::size_t a) const;
  std::size_t num_chains() const { return chains_; }
  // Whether score(a, b)'s two odometry chains share no step. Only then is its covariance exact
  // to first order: overlapping chains are correlated, which the score ignores. False when a and
  // b are not comparable.
  bool chains_disjoint(std::size_t a, std::size_t b) const;

 private:
  struct Closure {
    std::size_t from, to;
    Eigen::Isometry3d z;
    geometry::Matrix6d cov;
  };
  // Chain D(u, v) and its covariance (u and v on one chain).
  void chain(std::size_t u, std::size_t v, Eigen::Isometry3d* d, geometry::Matrix6d* cov) const;
  // How closure b forms a loop with a: as written, inverted (it runs the other way), or not.
  enum class Pairing { kNone, kAsWritten, kReversed };
  Pairing pairing(std::size_t a, std::size_t b) const;
  static Closure reversed(const Closure& c);
  LoopResidual loop_of(const Closure& a, const Closure& b) const;             // b paired as written
  LoopResidual paired_loop(std::size_t a, std::size_t b, Pairing how) const;  // how != kNone

  std::vector<Closure> closures_;
  std::vector<std::size_t> chain_of_;  // pose -> its chain, 0, 1, ... in pose order
  std::size_t chains_ = 0;
  std::vector<Eigen::Isometry3d> dead_reckoning_;
  std::vector<geometry::Matrix6d> prefix_;           // S_n
  std::vector<geometry::Matrix6d> inverse_adjoint_;  // Ad_{X_n^-1}
  std::vector<int> active_;
  double threshold_ = 0.0;
};

}  // namespace concord::pose_graph
