#include "concord/pose_graph/optimizer.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <numeric>

#include "concord/pose_graph/edge_factor.h"
#include "concord/solvers/ceres_loss.h"

namespace concord::pose_graph {
namespace {

template <typename T>
T wrap_angle(const T& a) {
  // a - 2 pi round(a / 2 pi), written with floor so Ceres jets differentiate it.
  const double two_pi = 2.0 * M_PI;
  return a - two_pi * ceres::floor((a + M_PI) / two_pi);
}

// The upper-triangular L with L^T L = information on the active dimensions.
template <int D>
Eigen::Matrix<double, D, D> sqrt_information(const io::Matrix6d& info, int dimension) {
  const std::vector<int> idx = io::active_dimensions(dimension);
  Eigen::Matrix<double, D, D> m;
  for (int r = 0; r < D; ++r) {
    for (int c = 0; c < D; ++c)
      m(r, c) = info(idx[static_cast<std::size_t>(r)], idx[static_cast<std::size_t>(c)]);
  }
  return Eigen::LLT<Eigen::Matrix<double, D, D>>(m).matrixU();
}

struct Edge2 {
  Edge2(const Eigen::Isometry3d& z, const Eigen::Matrix3d& l)
      : x(z.translation().x()),
        y(z.translation().y()),
        theta(std::atan2(z.linear()(1, 0), z.linear()(0, 0))),
        L(l) {}
  template <typename T>
  bool operator()(const T* pi, const T* pj, T* out) const {
    const T c = ceres::cos(pi[2]), s = ceres::sin(pi[2]);
    const T dx = pj[0] - pi[0], dy = pj[1] - pi[1];
    const T lx = c * dx + s * dy - T(x), ly = -s * dx + c * dy - T(y);
    const double cz = std::cos(theta), sz = std::sin(theta);
    Eigen::Matrix<T, 3, 1> e;
    e << T(cz) * lx + T(sz) * ly, T(-sz) * lx + T(cz) * ly, wrap_angle(pj[2] - pi[2] - T(theta));
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(out);
    r = L.cast<T>() * e;
    return true;
  }
  double x, y, theta;
  Eigen::Matrix3d L;
};

// Forwards Ceres' iterations to OptimizeParams::on_iteration.
class IterationReporter final : public ceres::IterationCallback {
 public:
  explicit IterationReporter(const std::function<void(int)>& report) : report_(report) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    report_(summary.iteration);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const std::function<void(int)>& report_;
};

double yaw_of(const Eigen::Isometry3d& t) { return std::atan2(t.linear()(1, 0), t.linear()(0, 0)); }

}  // namespace

Status OptimizeParams::validate() const {
  if (max_iterations < 1) return invalid_argument("pose-graph max_iterations must be >= 1");
  if (threads < 1) return invalid_argument("pose-graph threads must be >= 1");
  if (loop_closure_loss) return loop_closure_loss->validate();
  return ok_status();
}

std::vector<double> edge_errors(const PoseGraph& graph,
                                const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<double> out(graph.edges.size());
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const PoseGraph::Edge& e = graph.edges[k];
    const Eigen::Isometry3d err = e.measurement.inverse() * poses[e.from].inverse() * poses[e.to];
    Eigen::Matrix<double, 6, 1> v;
    v.head<3>() = err.translation();
    Eigen::Quaterniond q(err.linear());
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    v.tail<3>() = 2.0 * q.vec();
    if (graph.dimension == 2) {
      v.tail<3>() = Eigen::Vector3d(0, 0, yaw_of(err));
      v[2] = 0.0;
    }
    const std::vector<int> idx = io::active_dimensions(graph.dimension);
    double chi2 = 0.0;
    for (const int a : idx) {
      for (const int b : idx) chi2 += v[a] * e.information(a, b) * v[b];
    }
    out[k] = chi2;
  }
  return out;
}

namespace {

// The gauge: `constant` (the caller's fixed poses), and the lowest pose of each connected part of
// the edges with weight > 0 that holds none of them. With none given, one part (a single robot)
// gives the first pose; several (robots whose joining closures were all rejected, or a window of
// the trajectory cut in two) each keep their own frame instead of floating (a singular system).
std::vector<std::size_t> gauge_poses(const PoseGraph& graph,
                                     const std::vector<double>& edge_weights,
                                     std::vector<std::size_t> constant) {
  std::vector<std::size_t> parent(graph.num_poses());
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  const auto root = [&parent](std::size_t k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    if (!edge_weights.empty() && !(edge_weights[i] > 0.0)) continue;
    const std::size_t a = root(graph.edges[i].from), b = root(graph.edges[i].to);
    parent[std::max(a, b)] = std::min(a, b);  // a part's root is its lowest pose
  }
  std::vector<bool> held(graph.num_poses(), false);
  for (const std::size_t k : constant) {
    if (k < graph.num_poses()) held[root(k)] = true;
  }
  for (std::size_t k = 0; k < graph.num_poses(); ++k) {
    if (root(k) == k && !held[k]) constant.push_back(k);
  }
  return constant;
}

}  // namespace

Result<OptimizeResult> optimize(const PoseGraph& graph,
                                const std::vector<Eigen::Isometry3d>& initial,
                                const std::vector<double>& edge_weights,
                                const OptimizeParams& params) {
  const auto start = std::chrono::steady_clock::now();
  if (Status s = params.validate(); !s.ok()) return s;
  if (initial.size() != graph.num_poses()) {
    return invalid_argument("pose-graph optimise: " + std::to_string(initial.size()) +
                            " initial poses for " + std::to_string(graph.num_poses()));
  }
  if (!edge_weights.empty() && edge_weights.size() != graph.edges.size()) {
    return invalid_argument("pose-graph optimise: one weight per edge expected");
  }
  const std::size_t n = graph.num_poses();
  const bool planar = graph.dimension == 2;
  std::vector<double> q(planar ? 0 : 4 * n), t(planar ? 0 : 3 * n), p(planar ? 3 * n : 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (planar) {
      p[3 * k] = initial[k].translation().x();
      p[3 * k + 1] = initial[k].translation().y();
      p[3 * k + 2] = yaw_of(initial[k]);
    } else {
      const Eigen::Quaterniond qk(initial[k].linear());
      q[4 * k] = qk.x();
      q[4 * k + 1] = qk.y();
      q[4 * k + 2] = qk.z();
      q[4 * k + 3] = qk.w();
      for (int a = 0; a < 3; ++a)
        t[3 * k + static_cast<std::size_t>(a)] = initial[k].translation()[a];
    }
  }
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  std::vector<bool> used(n, false);
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const double w = edge_weights.empty() ? 1.0 : edge_weights[k];
    if (!(w >= 0.0) || !std::isfinite(w))
      return invalid_argument("pose-graph edge weight must be finite and >= 0");
    if (w == 0.0) continue;
    const PoseGraph::Edge& e = graph.edges[k];
    ceres::LossFunction* loss = nullptr;
    if (!e.odometry && params.loop_closure_loss) {
      loss = solvers::make_ceres_loss(*params.loop_closure_loss).release();
    }
    const double sw = std::sqrt(w);
    if (planar) {
      auto* cost = new ceres::AutoDiffCostFunction<Edge2, 3, 3, 3>(
          new Edge2(e.measurement, sw * sqrt_information<3>(e.information, 2)));
      problem.AddResidualBlock(cost, loss, &p[3 * e.from], &p[3 * e.to]);
    } else {
      auto* cost = new Se3EdgeFactor(e.measurement, sw * sqrt_information<6>(e.information, 3));
      problem.AddResidualBlock(cost, loss, &q[4 * e.from], &t[3 * e.from], &q[4 * e.to],
                               &t[3 * e.to]);
    }
    used[e.from] = used[e.to] = true;
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!used[k]) continue;
    if (!planar) problem.SetManifold(&q[4 * k], new ceres::EigenQuaternionManifold);
  }
  std::vector<std::size_t> held = params.constant_poses;
  held.insert(held.end(), graph.fixed.begin(), graph.fixed.end());
  const std::vector<std::size_t> constant = gauge_poses(graph, edge_weights, std::move(held));
  bool anchored = false;
  for (const std::size_t k : constant) {
    if (k >= n) {
      return invalid_argument("pose-graph optimise: constant pose " + std::to_string(k) + " of " +
                              std::to_string(n));
    }
    if (!used[k]) continue;
    anchored = true;
    if (planar) {
      problem.SetParameterBlockConstant(&p[3 * k]);
    } else {
      problem.SetParameterBlockConstant(&q[4 * k]);
      problem.SetParameterBlockConstant(&t[3 * k]);
    }
  }
  if (!anchored) {
    return Status(StatusCode::kDegenerate, "pose-graph optimise: no edge has a weight above 0");
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  options.max_num_iterations = params.max_iterations;
  options.num_threads = params.threads;
  options.logging_type = ceres::SILENT;
  IterationReporter reporter(params.on_iteration);
  if (params.on_iteration) options.callbacks.push_back(&reporter);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (summary.termination_type == ceres::FAILURE) {
    return Status(StatusCode::kDiverged, "pose-graph optimise: " + summary.message);
  }
  OptimizeResult out;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.linear_solver = ceres::LinearSolverTypeToString(summary.linear_solver_type_used);
  out.sparse_library =
      ceres::SparseLinearAlgebraLibraryTypeToString(summary.sparse_linear_algebra_library_type);
  out.poses.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    if (planar) {
      pose.linear() = Eigen::AngleAxisd(p[3 * k + 2], Eigen::Vector3d::UnitZ()).toRotationMatrix();
      pose.translation() = Eigen::Vector3d(p[3 * k], p[3 * k + 1], 0.0);
    } else {
      pose.linear() = Eigen::Quaterniond(q[4 * k + 3], q[4 * k], q[4 * k + 1], q[4 * k + 2])
                          .normalized()
                          .toRotationMatrix();
      pose.translation() = Eigen::Vector3d(t[3 * k], t[3 * k + 1], t[3 * k + 2]);
    }
    if (!pose.matrix().allFinite())
      return Status(StatusCode::kDiverged, "pose-graph optimise: non-finite pose");
    out.poses[k] = pose;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace concord::pose_graph
