#include "concord/pose_graph/loop_invariant.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace concord::pose_graph {
geometry::Matrix6d covariance_of(const io::Matrix6d& info, const std::vector<int>& active) {
  const int d = static_cast<int>(active.size());
  Eigen::MatrixXd block(d, d);
  for (int r = 0; r < d; ++r) {
    for (int c = 0; c < d; ++c)
      block(r, c) = info(active[static_cast<std::size_t>(r)], active[static_cast<std::size_t>(c)]);
  }
  const Eigen::MatrixXd inv = block.inverse();
  geometry::Matrix6d out = geometry::Matrix6d::Zero();
  for (int r = 0; r < d; ++r) {
    for (int c = 0; c < d; ++c)
      out(active[static_cast<std::size_t>(r)], active[static_cast<std::size_t>(c)]) = inv(r, c);
  }
  return out;
}

double chi2_999(int dof) { return dof == 3 ? 16.266236196238129 : 22.457744484825323; }

double chi2_median(int dof) { return dof == 3 ? 2.3659738843753377 : 5.3481206274471802; }

double chi2_upper_quantile(int dof, double tail) {
  // Survival functions: d = 3: erfc(sqrt(x/2)) + sqrt(2x/pi) e^(-x/2); d = 6: e^(-x/2) (1 + x/2 +
  // x^2/8). Both fall monotonically from 1 at x = 0; written without 1 - CDF, so tiny tails keep
  // their precision.
  const auto survival = [dof](double x) {
    if (dof == 3) {
      return std::erfc(std::sqrt(0.5 * x)) +
             std::sqrt(2.0 * x / std::numbers::pi) * std::exp(-0.5 * x);
    }
    return std::exp(-0.5 * x) * (1.0 + 0.5 * x + 0.125 * x * x);
  };
  double lo = 0.0, hi = 1.0;
  while (survival(hi) > tail && hi < 1e4) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (survival(mid) > tail ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Result<LoopClosureInvariant> LoopClosureInvariant::create(const PoseGraph& graph,
                                                          double threshold) {
  std::vector<geometry::Matrix6d> covariances;
  covariances.reserve(graph.edges.size());
  const std::vector<int> active = io::active_dimensions(graph.dimension);
  for (const PoseGraph::Edge& e : graph.edges) {
    covariances.push_back(covariance_of(e.information, active));
  }
  return create(graph, threshold, covariances);
}

Result<LoopClosureInvariant> LoopClosureInvariant::create(
    const PoseGraph& graph, double threshold,
    const std::vector<geometry::Matrix6d>& edge_covariances) {
  if (!(std::isfinite(threshold) && threshold > 0.0)) {
    return invalid_argument("loop invariant threshold must be > 0");
  }
  if (edge_covariances.size() != graph.edges.size()) {
    return invalid_argument("loop invariant: " + std::to_string(edge_covariances.size()) +
                            " edge covariances for " + std::to_string(graph.edges.size()) +
                            " edges");
  }
  LoopClosureInvariant inv;
  inv.threshold_ = threshold;
  inv.active_ = io::active_dimensions(graph.dimension);
  const std::size_t n = graph.num_poses();
  const std::vector<std::size_t> step = odometry_steps(graph);
  // Chains: runs of consecutive poses joined by odometry; a missing step starts a new one (another
  // robot's trajectory, or one robot's odometry broken). Dead reckoning and the prefix sums run on
  // across a chain's start with an identity step of zero covariance, so chain() is exact within a
  // chain and is never asked across one.
  inv.chain_of_ = chain_of_poses(graph);
  inv.dead_reckoning_.assign(n, Eigen::Isometry3d::Identity());
  inv.prefix_.assign(n, geometry::Matrix6d::Zero());
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (step[k] == kNoStep) {
      inv.dead_reckoning_[k + 1] = inv.dead_reckoning_[k];
      inv.prefix_[k + 1] = inv.prefix_[k];
      continue;
    }
    const PoseGraph::Edge& e = graph.edges[step[k]];
    const bool forward = e.from == k;
    const Eigen::Isometry3d o = forward ? e.measurement : e.measurement.inverse();
    geometry::Matrix6d sigma = edge_covariances[step[k]];
    if (!forward) {  // (Z exp(xi))^-1 = Z^-1 exp(-Ad_Z xi)
      const geometry::Matrix6d ad = geometry::se3_adjoint(e.measurement);
      sigma = ad * sigma * ad.transpose();
    }
    inv.dead_reckoning_[k + 1] = inv.dead_reckoning_[k] * o;
    const geometry::Matrix6d ad = geometry::se3_adjoint(inv.dead_reckoning_[k + 1]);
    inv.prefix_[k + 1] = inv.prefix_[k] + ad * sigma * ad.transpose();
  }
  inv.chains_ = n > 0 ? inv.chain_of_.back() + 1 : 0;
  inv.inverse_adjoint_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    inv.inverse_adjoint_[k] = geometry::se3_adjoint(inv.dead_reckoning_[k].inverse());
  }
  for (const std::size_t c : graph.loop_closures) {
    const PoseGraph::Edge& e = graph.edges[c];
    inv.closures_.push_back({e.from, e.to, e.measurement, edge_covariances[c]});
  }
  return inv;
}

void LoopClosureInvariant::chain(std::size_t u, std::size_t v, Eigen::Isometry3d* d,
                                 geometry::Matrix6d* cov) const {
  if (u == v) {
    d->setIdentity();
    cov->setZero();
    return;
  }
  const std::size_t lo = std::min(u, v), hi = std::max(u, v);
  const Eigen::Isometry3d forward = dead_reckoning_[lo].inverse() * dead_reckoning_[hi];
  const geometry::Matrix6d& ad_inv = inverse_adjoint_[hi];
  const geometry::Matrix6d c = ad_inv * (prefix_[hi] - prefix_[lo]) * ad_inv.transpose();
  if (u < v) {
    *d = forward;
    *cov = c;
  } else {
    *d = forward.inverse();
    const geometry::Matrix6d ad = geometry::se3_adjoint(forward);
    *cov = ad * c * ad.transpose();
  }
}

ActiveVector active_part(const geometry::Vector6d& full, const std::vector<int>& active) {
  ActiveVector v(static_cast<int>(active.size()));
  for (int r = 0; r < v.size(); ++r) v[r] = full[active[static_cast<std::size_t>(r)]];
  return v;
}

ActiveMatrix active_part(const geometry::Matrix6d& full, const std::vector<int>& active) {
  const int d = static_cast<int>(active.size());
  ActiveMatrix m(d, d);
  for (int r = 0; r < d; ++r) {
    for (int c = 0; c < d; ++c)
      m(r, c) = full(active[static_cast<std::size_t>(r)], active[static_cast<std::size_t>(c)]);
  }
  return m;
}

double mahalanobis(const geometry::Vector6d& e, const geometry::Matrix6d& cov,
                   const std::vector<int>& active) {
  const Eigen::LDLT<ActiveMatrix> ldlt(active_part(cov, active));
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) {
    return std::numeric_limits<double>::infinity();
  }
  const ActiveVector v = active_part(e, active);
  return v.dot(ldlt.solve(v));
}

bool LoopClosureInvariant::closure_within_chain(std::size_t a) const {
  return chain_of_[closures_[a].from] == chain_of_[closures_[a].to];
}

LoopResidual LoopClosureInvariant::closure_residual(std::size_t a) const {
  const Closure& c = closures_[a];
  // Across chains the odometry has no path from one end to the other: no loop (a zero
  // covariance, which scores as infinity, "not scorable").
  if (!closure_within_chain(a)) return {geometry::Vector6d::Zero(), geometry::Matrix6d::Zero()};
  Eigen::Isometry3d d;
  geometry::Matrix6d cd;
  chain(c.from, c.to, &d, &cd);
  // L = Z^-1 D; with Z exp(xi), D exp(eta): L exp(eta - Ad_{L^-1} xi) to first order.
  const Eigen::Isometry3d loop = c.z.inverse() * d;
  const geometry::Matrix6d j = geometry::se3_adjoint(loop.inverse());
  return {geometry::se3_log(loop), cd + j * c.cov * j.transpose()};
}

LoopClosureInvariant::Pairing LoopClosureInvariant::pairing(std::size_t a, std::size_t b) const {
  if (chains_ == 1) return Pairing::kAsWritten;  // one robot: every pair, as before chains
  const Closure& ca = closures_[a];
  const Closure& cb = closures_[b];
  const std::size_t from_a = chain_of_[ca.from], to_a = chain_of_[ca.to];
  const std::size_t from_b = chain_of_[cb.from], to_b = chain_of_[cb.to];
  if (to_a == to_b && from_a == from_b) return Pairing::kAsWritten;
  if (to_a == from_b && from_a == to_b) return Pairing::kReversed;
  return Pairing::kNone;
}

LoopClosureInvariant::Closure LoopClosureInvariant::reversed(const Closure& c) {
  // (Z exp(xi))^-1 = Z^-1 exp(-Ad_Z xi).
  const geometry::Matrix6d ad = geometry::se3_adjoint(c.z);
  return {c.to, c.from, c.z.inverse(), ad * c.cov * ad.transpose()};
}

bool LoopClosureInvariant::comparable(std::size_t a, std::size_t b) const {
  return pairing(a, b) != Pairing::kNone;
}

LoopResidual LoopClosureInvariant::pair_residual(std::size_t a, std::size_t b) const {
  const Pairing how = pairing(a, b);
  if (how == Pairing::kNone) return {geometry::Vector6d::Zero(), geometry::Matrix6d::Zero()};
  return paired_loop(a, b, how);
}

LoopResidual LoopClosureInvariant::paired_loop(std::size_t a, std::size_t b, Pairing how) const {
  return how == Pairing::kReversed ? loop_of(closures_[a], reversed(closures_[b]))
                                   : loop_of(closures_[a], closures_[b]);
}

LoopResidual LoopClosureInvariant::loop_of(const Closure& ca, const Closure& cb) const {
  Eigen::Isometry3d d1, d2;
  geometry::Matrix6d c1, c2;
  chain(ca.to, cb.to, &d1, &c1);
  chain(cb.from, ca.from, &d2, &c2);
  const Eigen::Isometry3d zb_inv = cb.z.inverse();
  // L = A B C D with A = Z_a, B = D1, C = Z_b^-1, D = D2.
  const Eigen::Isometry3d cd = zb_inv * d2;
  const Eigen::Isometry3d bcd = d1 * cd;
  const Eigen::Isometry3d loop = ca.z * bcd;
  const geometry::Matrix6d ja = geometry::se3_adjoint(bcd.inverse());
  const geometry::Matrix6d j1 = geometry::se3_adjoint(cd.inverse());
  const geometry::Matrix6d jb = -geometry::se3_adjoint(d2.inverse()) * geometry::se3_adjoint(cb.z);
  const geometry::Matrix6d cov =
      ja * ca.cov * ja.transpose() + j1 * c1 * j1.transpose() + jb * cb.cov * jb.transpose() + c2;
  return {geometry::se3_log(loop), cov};
}

bool LoopClosureInvariant::chains_disjoint(std::size_t a, std::size_t b) const {
  const Pairing how = pairing(a, b);
  if (how == Pairing::kNone) return false;
  const Closure& ca = closures_[a];
  const std::size_t b_from = how == Pairing::kReversed ? closures_[b].to : closures_[b].from;
  const std::size_t b_to = how == Pairing::kReversed ? closures_[b].from : closures_[b].to;
  const std::size_t lo1 = std::min(ca.to, b_to), hi1 = std::max(ca.to, b_to);
  const std::size_t lo2 = std::min(ca.from, b_from), hi2 = std::max(ca.from, b_from);
  return hi1 <= lo2 || hi2 <= lo1;
}

double LoopClosureInvariant::closure_score(std::size_t a) const {
  const LoopResidual r = closure_residual(a);
  return mahalanobis(r.error, r.covariance, active_);
}

double LoopClosureInvariant::score(std::size_t a, std::size_t b) const {
  // No loop joins them (their ends lie on different pairs of chains): nothing refutes either, and
  // the pair is consistent (loop_invariant.h: the clique is then each pair of chains' own).
  const Pairing how = pairing(a, b);
  if (how == Pairing::kNone) return 0.0;
  const LoopResidual r = paired_loop(a, b, how);
  return mahalanobis(r.error, r.covariance, active_);
}

}  // namespace concord::pose_graph
