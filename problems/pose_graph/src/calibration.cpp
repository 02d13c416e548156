#include "concord/pose_graph/calibration.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include "concord/pose_graph/loop_invariant.h"

namespace concord::pose_graph {
namespace {

constexpr std::size_t kMinClosures = 8;
constexpr int kMaxIterations = 50;
// Pair scores sampled (deterministic stride) for the final factor.
constexpr std::size_t kMaxPairs = 20000;

}  // namespace

Result<InformationScale> estimate_information_scale(const PoseGraph& graph) {
  const int dof = graph.residual_dof();
  Result<LoopClosureInvariant> invariant = LoopClosureInvariant::create(graph, chi2_999(dof));
  if (!invariant.ok()) return invariant.status();
  std::vector<double> by_closure(invariant->size());  // infinite: not scorable
  std::vector<double> scores;                         // the finite ones, sorted below
  for (std::size_t c = 0; c < invariant->size(); ++c) {
    by_closure[c] = std::max(invariant->closure_score(c), 1e-300);
    if (std::isfinite(by_closure[c])) scores.push_back(by_closure[c]);
  }
  if (scores.size() < kMinClosures) {
    return Status(StatusCode::kTooFewCorrespondences,
                  "information calibration needs at least " + std::to_string(kMinClosures) +
                      " loop closures with a finite score, the graph has " +
                      std::to_string(scores.size()));
  }
  std::sort(scores.begin(), scores.end());
  auto quantile = [&](double q) {
    const double position = std::clamp(q, 0.0, 1.0) * static_cast<double>(scores.size() - 1);
    return scores[static_cast<std::size_t>(std::floor(position))];
  };
  InformationScale out;
  out.closures = scores.size();
  double share = 1.0;
  for (int it = 0; it < kMaxIterations; ++it) {
    const double scale = chi2_median(dof) / quantile(share / 2.0);
    const double threshold = chi2_999(dof) / scale;
    share = static_cast<double>(std::upper_bound(scores.begin(), scores.end(), threshold) -
                                scores.begin()) /
            static_cast<double>(scores.size());
    share = std::max(share, 1.0 / static_cast<double>(scores.size()));
    const bool settled = std::abs(scale - out.scale) <= 0.01 * out.scale;
    out.scale = scale;
    out.inlier_share = share;
    out.iterations = it + 1;
    if (settled && it > 0) break;
  }
  // The final factor comes from the pair scores PCM thresholds, among the closures presumed
  // correct: their 0.999 quantile is matched to chi^2_d(0.999), PCM's test, so that about 0.1% of
  // the correct pairs fail it whatever the score distribution's shape. Reason, measured: on w100
  // a closure's score against the long odometry chain reflects mostly the odometry noise, a pair
  // of nearby closures mostly the closures' own, and the file's information is wrong in that
  // ratio too; the unary estimate (about 1400) cuts 14% of the correct closures there. Pair
  // scores are not chi^2 either (overlapping chains' correlation is ignored: on sphere2500 their
  // median is 13x below chi^2(6)'s) but their tail is close: this estimate gives 1.5 on
  // sphere2500, whose information is right. Wrong closures that slipped into the presumed set
  // only raise the quantile, i.e. loosen the test.
  std::vector<std::size_t> presumed;  // ascending closure index
  const double threshold = chi2_999(dof) / out.scale;
  for (std::size_t c = 0; c < by_closure.size(); ++c) {
    if (by_closure[c] <= threshold) presumed.push_back(c);
  }
  const std::size_t pairs = presumed.size() * (presumed.size() - 1) / 2;
  const std::size_t stride = std::max<std::size_t>(1, pairs / kMaxPairs);
  std::vector<double> pair_scores;
  std::size_t index = 0;
  for (std::size_t a = 0; a < presumed.size(); ++a) {
    for (std::size_t b = a + 1; b < presumed.size(); ++b, ++index) {
      if (index % stride != 0) continue;
      const double s = invariant->score(presumed[a], presumed[b]);
      if (std::isfinite(s)) pair_scores.push_back(std::max(s, 1e-300));
    }
  }
  if (pair_scores.size() >= kMinClosures) {
    std::sort(pair_scores.begin(), pair_scores.end());
    const std::size_t at =
        static_cast<std::size_t>(0.999 * static_cast<double>(pair_scores.size() - 1));
    out.scale = chi2_999(dof) / pair_scores[at];
  }
  return out;
}

void scale_information(PoseGraph& graph, double scale) {
  for (PoseGraph::Edge& e : graph.edges) e.information *= scale;
}

namespace {

// The covariance components: block (translation, rotation, cross) of one edge kind.
enum Component { kOdometryT, kOdometryR, kOdometryTR, kClosureT, kClosureR, kClosureTR, kCount };
// The four factor groups, in InformationBlocks' order.
enum Group { kGroupOdometryT, kGroupOdometryR, kGroupClosureT, kGroupClosureR, kGroups };

// A loop with its covariance split into the components.
struct Loop {
  geometry::Vector6d error;
  std::array<geometry::Matrix6d, kCount> part;
};

// Component weights from the variance factors: own blocks v, cross blocks sqrt(v_t v_r).
std::array<double, kCount> component_weights(const std::array<double, kGroups>& v) {
  return {
      v[kGroupOdometryT], v[kGroupOdometryR], std::sqrt(v[kGroupOdometryT] * v[kGroupOdometryR]),
      v[kGroupClosureT],  v[kGroupClosureR],  std::sqrt(v[kGroupClosureT] * v[kGroupClosureR])};
}

// How much of component m's weight belongs to group g (d log u_m / d log v_g).
double share(int m, int g) {
  switch (m) {
    case kOdometryT:
      return g == kGroupOdometryT ? 1.0 : 0.0;
    case kOdometryR:
      return g == kGroupOdometryR ? 1.0 : 0.0;
    case kOdometryTR:
      return g == kGroupOdometryT || g == kGroupOdometryR ? 0.5 : 0.0;
    case kClosureT:
      return g == kGroupClosureT ? 1.0 : 0.0;
    case kClosureR:
      return g == kGroupClosureR ? 1.0 : 0.0;
    default:
      return g == kGroupClosureT || g == kGroupClosureR ? 0.5 : 0.0;
  }
}

// Edge covariances reduced to one component (zero for the other kind).
std::vector<geometry::Matrix6d> component_covariances(const PoseGraph& graph, int m) {
  const std::vector<int> active = io::active_dimensions(graph.dimension);
  const bool odometry = m < kClosureT;
  const int block = m % 3;  // 0 translation, 1 rotation, 2 cross
  std::vector<geometry::Matrix6d> out;
  out.reserve(graph.edges.size());
  for (const PoseGraph::Edge& e : graph.edges) {
    geometry::Matrix6d part = geometry::Matrix6d::Zero();
    if (e.odometry == odometry) {
      const geometry::Matrix6d cov = covariance_of(e.information, active);
      if (block == 0) part.topLeftCorner<3, 3>() = cov.topLeftCorner<3, 3>();
      if (block == 1) part.bottomRightCorner<3, 3>() = cov.bottomRightCorner<3, 3>();
      if (block == 2) {
        part.topRightCorner<3, 3>() = cov.topRightCorner<3, 3>();
        part.bottomLeftCorner<3, 3>() = cov.bottomLeftCorner<3, 3>();
      }
    }
    out.push_back(part);
  }
  return out;
}

constexpr int kMaxBlockIterations = 100;
// Nearest disjoint-chain neighbours paired with each presumed closure.
constexpr std::size_t kNeighbours = 3;
// How far (either way) a block's factor may move from the single factor. The loops' scores
// hardly change along a direction they do not constrain, and there the free fit drifts: measured
// on a 200-pose synthetic graph, a 2D odometry translation factor went to 10^5 times the truth
// while the loops' fit was unchanged. 100: a block's sigma within 10x of the others'.
constexpr double kMaxSpread = 100.0;

// The loop's covariance at component weights u.
geometry::Matrix6d loop_covariance(const Loop& loop, const std::array<double, kCount>& u) {
  geometry::Matrix6d cov = geometry::Matrix6d::Zero();
  for (int m = 0; m < kCount; ++m) {
    cov += u[static_cast<std::size_t>(m)] * loop.part[static_cast<std::size_t>(m)];
  }
  return cov;
}

struct Fit {
  std::array<double, kGroups> v{};                   // variance factors (1 / information factors)
  Eigen::Matrix4d fisher = Eigen::Matrix4d::Zero();  // of -2 log L in log v, last iteration
  std::size_t unary = 0, pairs = 0;                  // loops used in the last iteration
  int iterations = 0;
  bool converged = false;
};

// Fisher scoring of the variance factors on log v from `start`, the groups tied by the columns of
// `tie` (4 x k, 0/1: which groups share each free parameter), each kept within a factor `spread`
// of its start. Loops scoring above `cut` at the current factors are left out of each iteration.
// The gradient of -2 log L in log v_g is sum_s tr(C^-1 C_g) - e'C^-1 C_g C^-1 e, its expected
// Hessian sum_s tr(C^-1 C_g C^-1 C_h), with C_g = dC / d log v_g.
Fit fit_factors(const std::vector<Loop>& loops, std::size_t unary, const std::vector<int>& active,
                double cut, const std::array<double, kGroups>& start, const Eigen::MatrixXd& tie,
                double spread) {
  const int d = static_cast<int>(active.size());
  Fit fit;
  fit.v = start;
  for (int it = 0; it < kMaxBlockIterations; ++it) {
    const std::array<double, kCount> u = component_weights(fit.v);
    Eigen::Vector4d gradient = Eigen::Vector4d::Zero();
    Eigen::Matrix4d fisher = Eigen::Matrix4d::Zero();
    std::size_t used_unary = 0, used_pairs = 0;
    for (std::size_t s = 0; s < loops.size(); ++s) {
      const Loop& loop = loops[s];
      const Eigen::LDLT<ActiveMatrix> ldlt(active_part(loop_covariance(loop, u), active));
      if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) continue;
      const ActiveVector e = active_part(loop.error, active);
      const ActiveVector w = ldlt.solve(e);
      if (!(e.dot(w) <= cut)) continue;
      (s < unary ? used_unary : used_pairs) += 1;
      std::array<ActiveMatrix, kGroups> a;  // C^-1 C_g
      for (int g = 0; g < kGroups; ++g) {
        ActiveMatrix cg = ActiveMatrix::Zero(d, d);
        for (int m = 0; m < kCount; ++m) {
          const double f = share(m, g) * u[static_cast<std::size_t>(m)];
          if (f != 0.0) cg += f * active_part(loop.part[static_cast<std::size_t>(m)], active);
        }
        a[static_cast<std::size_t>(g)] = ldlt.solve(cg);
        gradient[g] += a[static_cast<std::size_t>(g)].trace() - w.dot(cg * w);
      }
      for (int g = 0; g < kGroups; ++g) {
        for (int h = g; h < kGroups; ++h) {
          const double t =
              (a[static_cast<std::size_t>(g)] * a[static_cast<std::size_t>(h)]).trace();
          fisher(g, h) += t;
          if (h != g) fisher(h, g) += t;
        }
      }
    }
    fit.fisher = fisher;
    fit.unary = used_unary;
    fit.pairs = used_pairs;
    fit.iterations = it + 1;
    const Eigen::MatrixXd reduced = tie.transpose() * fisher * tie;
    // A parameter no loop constrains has a zero row; the damping keeps it where it is.
    const double damping = 1e-9 * std::max(reduced.trace(), 1e-300);
    const Eigen::MatrixXd damped =
        reduced + damping * Eigen::MatrixXd::Identity(reduced.rows(), reduced.cols());
    const Eigen::VectorXd step = tie * damped.ldlt().solve(-tie.transpose() * gradient);
    double change = 0.0;
    for (int g = 0; g < kGroups; ++g) {
      const double s = std::clamp(step[g], -1.0, 1.0);  // at most a factor e per iteration
      if (!std::isfinite(s)) continue;
      const double before = fit.v[static_cast<std::size_t>(g)];
      fit.v[static_cast<std::size_t>(g)] =
          std::clamp(before * std::exp(s), start[static_cast<std::size_t>(g)] / spread,
                     start[static_cast<std::size_t>(g)] * spread);
      change = std::max(change, std::abs(std::log(fit.v[static_cast<std::size_t>(g)] / before)));
    }
    if (change < 1e-3) {
      fit.converged = true;
      break;
    }
  }
  return fit;
}

}  // namespace

Result<InformationBlocks> estimate_information_blocks(const PoseGraph& graph) {
  const Result<InformationScale> start = estimate_information_scale(graph);
  if (!start.ok()) return start.status();
  return estimate_information_blocks(graph, *start);
}

Result<InformationBlocks> estimate_information_blocks(const PoseGraph& graph,
                                                      const InformationScale& start) {
  const int dof = graph.residual_dof();
  const double cut = chi2_999(dof);
  std::vector<LoopClosureInvariant> parts;
  for (int m = 0; m < kCount; ++m) {
    Result<LoopClosureInvariant> inv =
        LoopClosureInvariant::create(graph, cut, component_covariances(graph, m));
    if (!inv.ok()) return inv.status();
    parts.push_back(std::move(*inv));
  }
  const LoopClosureInvariant& any = parts.front();  // the loops' errors are the same in all

  std::vector<Loop> loops;
  auto add = [&](auto residual) {
    Loop loop;
    for (int m = 0; m < kCount; ++m) {
      const LoopResidual r = residual(parts[static_cast<std::size_t>(m)]);
      loop.part[static_cast<std::size_t>(m)] = r.covariance;
      if (m == 0) loop.error = r.error;
    }
    loops.push_back(loop);
  };
  // The stated covariance is the components' sum with every weight 1.
  const std::vector<int> active = io::active_dimensions(graph.dimension);
  std::array<double, kCount> stated;
  stated.fill(1.0);
  std::vector<std::size_t> presumed;  // correct at the start's factor
  for (std::size_t c = 0; c < any.size(); ++c) {
    add([c](const LoopClosureInvariant& inv) { return inv.closure_residual(c); });
    const double score =
        mahalanobis(loops.back().error, loop_covariance(loops.back(), stated), active);
    if (!std::isfinite(score)) {
      loops.pop_back();
      continue;
    }
    if (score * start.scale <= cut) presumed.push_back(c);
  }
  const std::size_t unary = loops.size();
  // Pairs, each closure in a few only (the loops sharing a closure are dependent, and the error
  // bars below count each closure's loops as one): each presumed closure with its nearest
  // disjoint-chain neighbours (short chains: mostly the closures' own noise, which long chains
  // drown), and as many again by a deterministic stride over all disjoint-chain pairs (long
  // chains: mostly the odometry's).
  auto chain_steps = [&](std::size_t a, std::size_t b) {
    const PoseGraph::Edge& ea = graph.edges[graph.loop_closures[a]];
    const PoseGraph::Edge& eb = graph.edges[graph.loop_closures[b]];
    const auto gap = [](std::size_t x, std::size_t y) { return x > y ? x - y : y - x; };
    return gap(ea.to, eb.to) + gap(ea.from, eb.from);
  };
  std::set<std::pair<std::size_t, std::size_t>> pairs;
  std::size_t disjoint = 0;
  for (std::size_t a = 0; a < presumed.size(); ++a) {
    std::vector<std::pair<std::size_t, std::size_t>> near;  // (chain steps, b)
    for (std::size_t b = 0; b < presumed.size(); ++b) {
      if (b == a || !any.chains_disjoint(presumed[a], presumed[b])) continue;
      near.emplace_back(chain_steps(presumed[a], presumed[b]), b);
      disjoint += b > a;
    }
    const std::size_t keep = std::min(kNeighbours, near.size());
    std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(keep), near.end());
    for (std::size_t k = 0; k < keep; ++k) {
      pairs.emplace(std::min(a, near[k].second), std::max(a, near[k].second));
    }
  }
  const std::size_t stride =
      std::max<std::size_t>(1, disjoint / std::max<std::size_t>(presumed.size(), 1));
  std::size_t index = 0;
  for (std::size_t a = 0; a < presumed.size(); ++a) {
    for (std::size_t b = a + 1; b < presumed.size(); ++b) {
      if (!any.chains_disjoint(presumed[a], presumed[b]) || index++ % stride != 0) continue;
      pairs.emplace(a, b);
    }
  }
  for (const auto& [a, b] : pairs) {
    const std::size_t ca = presumed[a], cb = presumed[b];
    add([ca, cb](const LoopClosureInvariant& inv) { return inv.pair_residual(ca, cb); });
  }

  // The single factor that fits the loops best, then the four free from it, each within
  // kMaxSpread of it.
  std::array<double, kGroups> start_v;
  start_v.fill(1.0 / start.scale);
  const Fit single = fit_factors(loops, unary, active, cut, start_v, Eigen::MatrixXd::Ones(4, 1),
                                 std::numeric_limits<double>::infinity());
  const Fit fit =
      fit_factors(loops, unary, active, cut, single.v, Eigen::MatrixXd::Identity(4, 4), kMaxSpread);
  // Error bars: the inverse Fisher information of -2 log L is half the covariance; loops that
  // share a closure are dependent, so it is inflated by the loops per closure (a design effect).
  const double per_closure = static_cast<double>(fit.unary + 2 * fit.pairs) /
                             static_cast<double>(std::max<std::size_t>(fit.unary, 1));
  const Eigen::Matrix4d cov = 2.0 * per_closure * fit.fisher.inverse();
  InformationBlocks out;
  out.log_error = cov.diagonal().cwiseMax(0.0).cwiseSqrt();
  out.single = 1.0 / single.v[0];
  out.closures = fit.unary;
  out.pairs = fit.pairs;
  out.iterations = fit.iterations;
  out.converged = single.converged && fit.converged;
  const std::array<double, kGroups>& v = out.converged ? fit.v : start_v;
  out.odometry_translation = 1.0 / v[kGroupOdometryT];
  out.odometry_rotation = 1.0 / v[kGroupOdometryR];
  out.closure_translation = 1.0 / v[kGroupClosureT];
  out.closure_rotation = 1.0 / v[kGroupClosureR];
  return out;
}

void scale_information(PoseGraph& graph, const InformationBlocks& blocks) {
  for (PoseGraph::Edge& e : graph.edges) {
    const double t =
        std::sqrt(e.odometry ? blocks.odometry_translation : blocks.closure_translation);
    const double r = std::sqrt(e.odometry ? blocks.odometry_rotation : blocks.closure_rotation);
    geometry::Vector6d d;
    d << t, t, t, r, r, r;
    e.information = d.asDiagonal() * e.information * d.asDiagonal();
  }
}

}  // namespace concord::pose_graph
