// The windowed leave-one-out statistic of loop closures (how much the rest of the graph
// disagrees with each closure) and the closure audit built on it.
//
// For a closure c from pose a to pose b kept in a solution x*, the exact leave-one-out
// likelihood-ratio statistic is 2 (F(x*) - min_x F_without_c(x)), F the total cost (odometry
// least squares, kept closures under the strategy's kernel): chi^2(d) for a correct closure of a
// linear Gaussian model, larger for one the rest of the graph refutes. The exact form costs one
// full re-optimisation per closure (seconds each on w20000); the windowed form re-optimises only
// the poses within `window` steps of a and of b, every other pose held at x*, over the edges that
// touch them. Both sides (with and without c) are solved in the same window, so the statistic is
// the exact one of that local problem; it is at most the global one, and equals it when the
// graph's response to removing c stays inside the window.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "concord/core/result.h"
#include "concord/core/robust_loss.h"
#include "concord/pose_graph/pose_graph.h"

namespace concord::pose_graph {

// The edge weights of the cost a solution was kept under: odometry and the kept loop closures 1,
// every other edge 0 (optimize()'s `weights`). Fails when `kept` names an edge that is not a loop
// closure.
Result<std::vector<double>> kept_edge_weights(const PoseGraph& graph,
                                              const std::vector<std::size_t>& kept);

struct LeaveOneOutParams {
  std::size_t window = 20;  // poses on each side of each endpoint re-optimised
  int max_iterations = 100;
  std::optional<RobustLoss> loop_closure_loss;  // the kernel the solution used on closures
  // Loop closures outside `kept` that still enter the cost, under loop_closure_loss (required
  // with them): those the strategy rejected. A window takes those with both ends among its free
  // poses. A correct one that a tested closure displaced then resists it. Never tested.
  std::vector<std::size_t> rejected_in_cost;
  // Closures tested in parallel (0 = all cores); every local solve runs on one thread, so the
  // statistics do not depend on it.
  int threads = 1;
  // Called on the calling thread as closures finish (done, total), and once at the end.
  std::function<void(std::size_t, std::size_t)> progress;
  Status validate() const;
};

// One statistic per entry of `kept` (indices into graph.edges, loop closures), in that order.
// `poses`: the solution the closures were kept in.
Result<std::vector<double>> windowed_leave_one_out(const PoseGraph& graph,
                                                   const std::vector<Eigen::Isometry3d>& poses,
                                                   const std::vector<std::size_t>& kept,
                                                   const LeaveOneOutParams& params);
// The same for `tested` only (a subset of `kept`, which still defines the cost), in its order.
Result<std::vector<double>> windowed_leave_one_out(const PoseGraph& graph,
                                                   const std::vector<Eigen::Isometry3d>& poses,
                                                   const std::vector<std::size_t>& kept,
                                                   const std::vector<std::size_t>& tested,
                                                   const LeaveOneOutParams& params);

// The closure audit: finds kept closures that the rest of the graph refutes once its noise is
// calibrated from the data, including those it absorbs by bending a long stretch of the
// trajectory, which no test at the stated noise refutes (docs/results.md, w20000).
//   0. the solution is first optimised to convergence (odometry and kept closures);
//   1. the windowed statistic of every kept closure at `window` and at `wide_window`: a correct
//      closure's is local (the same at both), an absorbed one's grows with the window;
//   2. the correct closures' scale, calibrated from the data: s = median(statistic at `window`)
//      / median of chi^2(d) (files state their noise loosely: w20000's closures are 10-20x more
//      precise than stated);
//   3. candidates: a closure whose statistic grows by more than the median statistic, judged
//      by its exact (global) leave-one-out statistic against s chi^2_d(0.999), the correct
//      closures' 99.9% point on the calibrated scale (few closures grow); and one that does not
//      grow, judged by its statistic at `wide_window` (its response is local, so that is its
//      exact statistic) against the family-wise threshold s chi^2_d(1 - 0.001 / N), N the kept
//      closures (every one of them is tested this way);
//   4. one-at-a-time deletion: the candidate farthest above its threshold is rejected, the
//      graph re-optimised without it and the rest tested again (a wrong closure raises the
//      statistics of the correct ones near it), until none exceeds its threshold. When the worst
//      is local, every local candidate above the threshold whose wide windows are apart from
//      those already taken in that round goes with it (they cannot distort each other).
// With `rejected_in_cost` (the default) and a kernel, the statistics of 1-4 are taken in a cost
// that also holds the closures the strategy did not keep, under the kernel, those with both ends
// among the re-optimised poses: of a windowed solve, both ends free (LeaveOneOutParams); of a
// global one, both within `wide_window` poses of a growing candidate's ends. A wrong closure
// absorbed by swinging a stretch of the trajectory breaks the correct closures there, which the
// strategy then rejected; with them in the cost its removal pays (they close again), where over
// the kept closures alone it is free. Rejected closures with a far end are left out: held fixed
// there, a wrong one's pull (in the kernel's tail at the stated noise) reads as signal on the
// calibrated scale (w20000: 92 correct closures removed with them), and in a global solve they
// are random long links whose fill-in makes each solve minutes long. On a graph hardly longer
// than the wide window most rejected closures are inside, wrong ones too, and the same happens
// (w100 read with its information 1400x too loose: results.md). The closures the audit removes
// leave the cost entirely.
struct ClosureAuditParams {
  std::size_t window = 20;
  std::size_t wide_window = 80;
  int max_iterations = 100;  // per local solve; the global ones use 10x
  std::optional<RobustLoss> loop_closure_loss;
  bool rejected_in_cost = true;  // with loop_closure_loss: see above
  // Few correct closures grow with the window (w20000: none of 6750 by more than the median
  // statistic), so the absorbed ones are few and each gets a full re-optimisation per round.
  // More than max(10, this share of the kept closures) growing means the model the audit relies
  // on does not hold (an unconverged solution, information far off): it stops and says so
  // rather than run thousands of full solves.
  double max_growing_share = 0.01;
  int threads = 1;  // for the windowed statistics (LeaveOneOutParams::threads)
  // (stage, done, total) on the calling thread: the windowed statistics at each window, then
  // each round's candidates.
  std::function<void(const std::string&, std::size_t, std::size_t)> progress;
  Status validate() const;
};

struct ClosureAudit {
  // Candidate edges: the `growing` ones whose statistic grew with the window first, then those
  // whose wide-window statistic exceeded the threshold.
  std::vector<std::size_t> candidates;
  std::size_t growing = 0;
  // Of each candidate at the given solution: the exact statistic of a growing one, the
  // wide-window one of the others.
  std::vector<double> statistic;
  std::vector<std::size_t> rejected;  // edges, ascending
  double scale = 0.0;                 // s above
  double threshold = 0.0;             // s chi^2_d(0.999), for the growing candidates
  double local_threshold = 0.0;       // s chi^2_d(1 - 0.001 / N), for the others
  // Why the audit stopped before testing its candidates (too many growing); empty if it ran.
  std::string skipped;
  double seconds = 0.0;
};

Result<ClosureAudit> audit_closures(const PoseGraph& graph,
                                    const std::vector<Eigen::Isometry3d>& poses,
                                    const std::vector<std::size_t>& kept,
                                    const ClosureAuditParams& params);

}  // namespace concord::pose_graph
