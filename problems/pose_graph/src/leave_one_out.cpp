#include "concord/pose_graph/leave_one_out.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include "concord/core/parallel_for.h"
#include "concord/core/params.h"
#include "concord/pose_graph/loop_invariant.h"
#include "concord/pose_graph/optimizer.h"

namespace concord::pose_graph {
namespace {

// The family-wise level of the local test: it runs over every kept closure (thousands on
// w20000), so each is judged at 0.001 / N, and all the correct ones pass with probability 0.999
// under the calibrated model (a per-closure 0.999 would reject about one in a thousand of them).
constexpr double kFamilyWiseLevel = 0.001;

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Whether pose `x` lies within `distance` poses of an endpoint of `edge`.
bool pose_near_ends(std::size_t x, const PoseGraph::Edge& edge, std::size_t distance) {
  for (const std::size_t y : {edge.from, edge.to}) {
    if ((x > y ? x - y : y - x) <= distance) return true;
  }
  return false;
}

// Whether the windows of `window` poses around the ends of two closures share no pose.
bool windows_apart(const PoseGraph::Edge& a, const PoseGraph::Edge& b, std::size_t window) {
  return !pose_near_ends(a.from, b, 2 * window) && !pose_near_ends(a.to, b, 2 * window);
}

// The windowed statistic of one closure: the poses within `window` of its ends re-optimised
// with and without it, everything else held at `poses`.
struct WindowedStatistic {
  const PoseGraph& graph;
  const std::vector<Eigen::Isometry3d>& poses;
  const std::vector<std::vector<std::size_t>>& edges_at;  // active edges at each pose
  const std::vector<bool>& rejected;                      // rejected closures in the cost
  const LeaveOneOutParams& params;

  // `local` maps poses to window positions: all SIZE_MAX on entry and on return.
  Result<double> operator()(std::size_t c, std::vector<std::size_t>& local) const {
    const std::size_t n = graph.num_poses();
    OptimizeParams optimize_params;
    optimize_params.max_iterations = params.max_iterations;
    optimize_params.loop_closure_loss = params.loop_closure_loss;
    const PoseGraph::Edge& closure = graph.edges[c];
    // The free poses: within `window` of either endpoint, in index (trajectory) order.
    std::vector<std::size_t> free;
    for (const std::size_t end : {closure.from, closure.to}) {
      const std::size_t lo = end >= params.window ? end - params.window : 0;
      const std::size_t hi = std::min(n - 1, end + params.window);
      for (std::size_t k = lo; k <= hi; ++k) free.push_back(k);
    }
    std::sort(free.begin(), free.end());
    free.erase(std::unique(free.begin(), free.end()), free.end());
    // The local problem: the free poses, then the fixed ends of their edges.
    PoseGraph window;
    window.dimension = graph.dimension;
    std::vector<std::size_t> members = free;
    for (std::size_t i = 0; i < free.size(); ++i) local[free[i]] = i;
    std::vector<std::size_t> edges;
    // A rejected closure enters only inside the window (both ends free): one with a fixed far
    // end is a pull toward one place, and the wrong ones' pulls (random far ends, in the kernel's
    // tail at the stated noise) read as signal on the correct closures' calibrated scale.
    for (const std::size_t k : free) {
      for (const std::size_t e : edges_at[k]) {
        const bool inside =
            local[graph.edges[e].from] != SIZE_MAX && local[graph.edges[e].to] != SIZE_MAX;
        if (!rejected[e] || inside) edges.push_back(e);
      }
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    for (const std::size_t e : edges) {
      for (const std::size_t end : {graph.edges[e].from, graph.edges[e].to}) {
        if (local[end] == SIZE_MAX) {
          local[end] = members.size();
          members.push_back(end);
        }
      }
    }
    std::size_t closure_position = SIZE_MAX;
    for (const std::size_t e : edges) {
      PoseGraph::Edge copy = graph.edges[e];
      copy.from = local[copy.from];
      copy.to = local[copy.to];
      if (e == c) closure_position = window.edges.size();
      window.edges.push_back(copy);
    }
    for (const std::size_t k : members) {
      window.ids.push_back(static_cast<long long>(k));
      window.initial.push_back(poses[k]);
    }
    for (std::size_t i = free.size(); i < members.size(); ++i) {
      optimize_params.constant_poses.push_back(i);
    }
    // The graph's FIX poses among the free ones stay held, as in the global solves. A window
    // holding none (no boundary, no FIX) gets the optimiser's gauge: its first pose.
    for (const std::size_t f : graph.fixed) {
      if (local[f] != SIZE_MAX && local[f] < free.size()) window.fixed.push_back(local[f]);
    }
    for (const std::size_t k : members) local[k] = SIZE_MAX;

    std::vector<double> weights(window.edges.size(), 1.0);
    Result<OptimizeResult> with = optimize(window, window.initial, weights, optimize_params);
    if (!with.ok()) return with.status();
    weights[closure_position] = 0.0;
    Result<OptimizeResult> without = optimize(window, with->poses, weights, optimize_params);
    if (!without.ok()) return without.status();
    return std::max(0.0, 2.0 * (with->final_cost - without->final_cost));
  }
};

}  // namespace

Result<std::vector<double>> kept_edge_weights(const PoseGraph& graph,
                                              const std::vector<std::size_t>& kept) {
  std::vector<double> weights(graph.edges.size(), 0.0);
  for (std::size_t e = 0; e < graph.edges.size(); ++e) weights[e] = graph.edges[e].odometry;
  for (const std::size_t c : kept) {
    if (c >= graph.edges.size() || graph.edges[c].odometry) {
      return invalid_argument("kept closures: edge " + std::to_string(c) +
                              " is not a loop closure");
    }
    weights[c] = 1.0;
  }
  return weights;
}

Status LeaveOneOutParams::validate() const {
  if (window < 1) return invalid_argument("leave-one-out window must be >= 1 pose");
  if (max_iterations < 1) return invalid_argument("leave-one-out max_iterations must be >= 1");
  if (Status s = validate_thread_count(threads, "leave-one-out threads"); !s.ok()) return s;
  if (!rejected_in_cost.empty() && !loop_closure_loss) {
    return invalid_argument("leave-one-out: rejected closures enter the cost only under a kernel");
  }
  if (loop_closure_loss) return loop_closure_loss->validate();
  return ok_status();
}

Result<std::vector<double>> windowed_leave_one_out(const PoseGraph& graph,
                                                   const std::vector<Eigen::Isometry3d>& poses,
                                                   const std::vector<std::size_t>& kept,
                                                   const LeaveOneOutParams& params) {
  return windowed_leave_one_out(graph, poses, kept, kept, params);
}

Result<std::vector<double>> windowed_leave_one_out(const PoseGraph& graph,
                                                   const std::vector<Eigen::Isometry3d>& poses,
                                                   const std::vector<std::size_t>& kept,
                                                   const std::vector<std::size_t>& tested,
                                                   const LeaveOneOutParams& params) {
  if (Status s = params.validate(); !s.ok()) return s;
  const std::size_t n = graph.num_poses();
  if (poses.size() != n) {
    return invalid_argument("leave-one-out: " + std::to_string(poses.size()) + " poses for " +
                            std::to_string(n));
  }
  Result<std::vector<double>> active = kept_edge_weights(graph, kept);
  if (!active.ok()) return active.status();
  for (const std::size_t c : tested) {
    if (c >= graph.edges.size() || (*active)[c] == 0.0 || graph.edges[c].odometry) {
      return invalid_argument("leave-one-out: tested edge " + std::to_string(c) +
                              " is not a kept loop closure");
    }
  }
  std::vector<bool> rejected(graph.edges.size(), false);
  for (const std::size_t c : params.rejected_in_cost) {
    if (c >= graph.edges.size() || graph.edges[c].odometry || (*active)[c] != 0.0) {
      return invalid_argument("leave-one-out: rejected edge " + std::to_string(c) +
                              " is not a loop closure outside the kept ones");
    }
    (*active)[c] = 1.0;
    rejected[c] = true;
  }
  // The active edges at each pose, to gather a window's edges without scanning all of them.
  std::vector<std::vector<std::size_t>> edges_at(n);
  for (std::size_t e = 0; e < graph.edges.size(); ++e) {
    if ((*active)[e] == 0.0) continue;
    edges_at[graph.edges[e].from].push_back(e);
    if (graph.edges[e].to != graph.edges[e].from) edges_at[graph.edges[e].to].push_back(e);
  }
  const WindowedStatistic statistic{graph, poses, edges_at, rejected, params};
  std::vector<double> out(tested.size(), 0.0);
  std::vector<Status> errors(tested.size(), ok_status());
  // Each statistic depends only on the inputs (every local solve runs on one thread), so the
  // result is the same for any thread count. Progress is reported by the calling thread.
  const int threads = resolve_thread_count(params.threads);
  std::vector<std::vector<std::size_t>> local(parallel_workers(tested.size(), threads),
                                              std::vector<std::size_t>(n, SIZE_MAX));
  std::atomic<std::size_t> done{0};
  parallel_for(tested.size(), threads, [&](std::size_t i, std::size_t worker) {
    Result<double> value = statistic(tested[i], local[worker]);
    if (value.ok()) {
      out[i] = *value;
    } else {
      errors[i] = value.status();
    }
    const std::size_t finished = ++done;
    if (worker == 0 && params.progress) params.progress(finished, tested.size());
  });
  if (params.progress) params.progress(tested.size(), tested.size());
  for (const Status& s : errors) {
    if (!s.ok()) return s;  // the first tested closure's error, for any thread count
  }
  return out;
}

Status ClosureAuditParams::validate() const {
  if (window < 1 || wide_window <= window) {
    return invalid_argument("closure audit: need 1 <= window < wide_window");
  }
  if (max_iterations < 1) return invalid_argument("closure audit max_iterations must be >= 1");
  if (Status s = validate_thread_count(threads, "closure audit threads"); !s.ok()) return s;
  if (!(max_growing_share >= 0.0 && max_growing_share <= 1.0)) {
    return invalid_argument("closure audit max_growing_share must be in [0, 1]");
  }
  if (loop_closure_loss) return loop_closure_loss->validate();
  return ok_status();
}

Result<ClosureAudit> audit_closures(const PoseGraph& graph,
                                    const std::vector<Eigen::Isometry3d>& poses,
                                    const std::vector<std::size_t>& kept,
                                    const ClosureAuditParams& params) {
  const auto start = std::chrono::steady_clock::now();
  if (Status s = params.validate(); !s.ok()) return s;
  ClosureAudit out;
  if (poses.size() != graph.num_poses()) {
    return invalid_argument("closure audit: " + std::to_string(poses.size()) + " poses for " +
                            std::to_string(graph.num_poses()));
  }
  Result<std::vector<double>> kept_weights = kept_edge_weights(graph, kept);
  if (!kept_weights.ok()) return kept_weights.status();
  if (kept.empty()) return out;
  // Everything is measured at a converged solution: an unconverged one leaves slack that the
  // windowed solves take up, which reads as growth with the window.
  OptimizeParams full;
  full.max_iterations = 10 * params.max_iterations;
  full.loop_closure_loss = params.loop_closure_loss;
  OptimizeParams converge = full;
  if (params.progress) {
    converge.on_iteration = [&params, &full](int iteration) {
      params.progress("audit: converging the solution (iterations)",
                      static_cast<std::size_t>(iteration),
                      static_cast<std::size_t>(full.max_iterations));
    };
  }
  std::vector<double>& weights = *kept_weights;
  Result<OptimizeResult> with = optimize(graph, poses, weights, converge);
  if (!with.ok()) return with.status();
  LeaveOneOutParams local;
  local.window = params.window;
  local.max_iterations = params.max_iterations;
  local.loop_closure_loss = params.loop_closure_loss;
  local.threads = params.threads;
  if (params.rejected_in_cost && params.loop_closure_loss) {
    for (const std::size_t c : graph.loop_closures) {
      if (weights[c] == 0.0) local.rejected_in_cost.push_back(c);
    }
  }
  auto report_as = [&](const std::string& stage) {
    local.progress = nullptr;
    if (params.progress) {
      local.progress = [&params, stage](std::size_t done, std::size_t total) {
        params.progress(stage, done, total);
      };
    }
  };
  report_as("audit: windows of " + std::to_string(params.window));
  Result<std::vector<double>> narrow = windowed_leave_one_out(graph, with->poses, kept, local);
  if (!narrow.ok()) return narrow.status();
  local.window = params.wide_window;
  report_as("audit: windows of " + std::to_string(params.wide_window));
  Result<std::vector<double>> wide = windowed_leave_one_out(graph, with->poses, kept, local);
  if (!wide.ok()) return wide.status();
  const double typical = median_of(*narrow);
  out.scale = typical / chi2_median(graph.residual_dof());
  out.threshold = out.scale * chi2_999(graph.residual_dof());
  out.local_threshold =
      out.scale * chi2_upper_quantile(graph.residual_dof(),
                                      kFamilyWiseLevel / static_cast<double>(kept.size()));
  // Two kinds of candidates. A closure whose statistic grows with the window is absorbed by a
  // long stretch of the graph: only the exact (global) statistic judges it. One that does not
  // grow has its whole response inside the wide window, so the statistic there is the exact one
  // already, and it is a candidate when that exceeds the local threshold.
  struct Candidate {
    std::size_t edge;
    bool grows;  // judged by the exact statistic against `threshold`, else locally
  };
  std::vector<Candidate> remaining;  // the growing ones first, as out.candidates
  for (std::size_t i = 0; i < kept.size(); ++i) {
    if ((*wide)[i] - (*narrow)[i] > typical) remaining.push_back({kept[i], true});
  }
  out.growing = remaining.size();
  const double growing_limit =
      std::max(10.0, std::ceil(params.max_growing_share * static_cast<double>(kept.size())));
  if (static_cast<double>(out.growing) > growing_limit) {
    out.skipped = std::to_string(out.growing) + " of " + std::to_string(kept.size()) +
                  " kept closures grow with the window (at most " +
                  std::to_string(static_cast<std::size_t>(growing_limit)) +
                  " expected): the solution or the stated information is too far off for the "
                  "audit's model; nothing removed";
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;  // no candidates tested
  }
  for (std::size_t i = 0; i < kept.size(); ++i) {
    if ((*wide)[i] - (*narrow)[i] <= typical && (*wide)[i] > out.local_threshold) {
      remaining.push_back({kept[i], false});
    }
  }
  for (const Candidate& c : remaining) out.candidates.push_back(c.edge);
  // One wrong closure distorts the closures near it, so several can exceed the threshold while
  // only one is wrong: remove the worst, re-optimise, test the remaining candidates again (the
  // classic one-at-a-time outlier deletion), until none exceeds it. Local candidates whose wide
  // windows are apart cannot distort each other, so one round removes the worst of each group.
  std::vector<std::size_t> kept_now = kept;
  for (std::size_t round = 1; !remaining.empty(); ++round) {
    report_as("audit: round " + std::to_string(round) + ", local candidates");
    std::vector<std::size_t> local_edges;
    for (const Candidate& c : remaining) {
      if (!c.grows) local_edges.push_back(c.edge);
    }
    Result<std::vector<double>> local_statistic =
        windowed_leave_one_out(graph, with->poses, kept_now, local_edges, local);
    if (!local_statistic.ok()) return local_statistic.status();
    // The global cost of the growing candidates' exact statistic: the kept closures and the
    // rejected ones with both ends near a candidate's ends (those with a far end would add
    // random long links, whose fill-in makes each solve minutes long on w20000).
    std::vector<double> global_weights = weights;
    bool rejected_added = false;
    for (const Candidate& c : remaining) {
      if (!c.grows) continue;
      for (const std::size_t r : local.rejected_in_cost) {
        const PoseGraph::Edge& e = graph.edges[r];
        if (pose_near_ends(e.from, graph.edges[c.edge], params.wide_window) &&
            pose_near_ends(e.to, graph.edges[c.edge], params.wide_window)) {
          global_weights[r] = 1.0;
          rejected_added = true;
        }
      }
    }
    std::optional<Result<OptimizeResult>> global_with;
    if (rejected_added) {
      global_with = optimize(graph, with->poses, global_weights, full);
      if (!global_with->ok()) return global_with->status();
    }
    const OptimizeResult& global_from = global_with ? **global_with : *with;
    // Each candidate's statistic, and how far it is above its own threshold.
    std::vector<double> statistic(remaining.size()), excess(remaining.size());
    for (std::size_t i = 0, next_local = 0; i < remaining.size(); ++i) {
      if (params.progress) {
        params.progress("audit: round " + std::to_string(round) + ", candidates", i,
                        remaining.size());
      }
      if (remaining[i].grows) {
        global_weights[remaining[i].edge] = 0.0;
        Result<OptimizeResult> without = optimize(graph, global_from.poses, global_weights, full);
        global_weights[remaining[i].edge] = 1.0;
        if (!without.ok()) return without.status();
        statistic[i] = std::max(0.0, 2.0 * (global_from.final_cost - without->final_cost));
      } else {
        statistic[i] = (*local_statistic)[next_local++];
      }
      excess[i] = statistic[i] / (remaining[i].grows ? out.threshold : out.local_threshold);
    }
    if (out.statistic.empty()) out.statistic = statistic;  // the first round's
    std::vector<std::size_t> order(remaining.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return excess[a] > excess[b]; });
    if (excess[order[0]] <= 1.0) break;
    std::vector<std::size_t> removed;  // edges
    if (remaining[order[0]].grows) {
      removed.push_back(remaining[order[0]].edge);
    } else {
      for (const std::size_t i : order) {
        if (excess[i] <= 1.0) break;
        if (remaining[i].grows) continue;
        const std::size_t c = remaining[i].edge;
        bool apart = true;
        for (const std::size_t r : removed) {
          apart = apart && windows_apart(graph.edges[c], graph.edges[r], params.wide_window);
        }
        if (apart) removed.push_back(c);
      }
    }
    for (const std::size_t c : removed) {
      out.rejected.push_back(c);
      weights[c] = 0.0;
      kept_now.erase(std::find(kept_now.begin(), kept_now.end(), c));
    }
    std::erase_if(remaining, [&](const Candidate& c) {
      return std::find(removed.begin(), removed.end(), c.edge) != removed.end();
    });
    with = optimize(graph, with->poses, weights, full);
    if (!with.ok()) return with.status();
  }
  std::sort(out.rejected.begin(), out.rejected.end());
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace concord::pose_graph
