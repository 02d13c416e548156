// Loop-closure rejection + optimisation: one rejection strategy on a pose graph.
//
//   none                      every loop closure, least squares
//   mest:<kernel>[:<scale>]   every loop closure under the kernel (odometry stays least squares)
//   gnc:<tls|gm>[:<scale>]    GNC over the loop closures (solvers/gnc.h), each weighted solve a
//                             warm-started Ceres optimisation
//   pcm:loop:<solver>[:<chi2>]  max clique of the loop invariant's consistency graph, then least
//                             squares on odometry + the clique (+mest/+gnc on the clique)
// Kernel scales are in whitened units of the edge residual (robust_loss.h); unset, they default
// to sqrt(chi^2_0.999(d)) (4.03 in 2D, 4.74 in 3D): the residual norm a correct closure stays
// below 99.9% of the time.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "concord/core/rejection.h"
#include "concord/core/result.h"
#include "concord/pose_graph/leave_one_out.h"
#include "concord/pose_graph/optimizer.h"
#include "concord/pose_graph/pose_graph.h"

namespace concord::pose_graph {

struct SolveParams {
  RejectionStrategy strategy;
  double clique_time_limit_s = 0.0;
  // Node budget of the clique search (0 = none). Long trajectories give near-complete
  // consistency graphs (w20000 at 30% wrong closures: 9671 closures, density 0.9992) whose
  // maximum clique the exact search cannot prove in minutes; the budget stops it
  // deterministically with the best clique so far, which the follow-up M-estimator then cleans.
  // 200000 nodes: about 6 s on such a graph here, and far more than sphere2500 needs to prove
  // its clique at 10-50% wrong closures (docs/results.md).
  std::uint64_t clique_node_limit = 200000;
  int threads = 1;
  OptimizeParams optimize;
  // After the strategy: the closure audit (leave_one_out.h) on the kept closures, those it
  // rejects removed and the graph re-optimised. Off by default (it costs two windowed
  // re-optimisations per kept closure and one full one per growing candidate and round).
  std::optional<ClosureAuditParams> audit;
  // (stage, done, total) of the long stages, on the calling thread (the closure audit's).
  std::function<void(const std::string&, std::size_t, std::size_t)> progress;
  Status validate() const;
};

struct Solution {
  std::vector<Eigen::Isometry3d> poses;
  std::vector<std::size_t> kept;  // loop closures kept, as indices into graph.edges, ascending
  OptimizeResult optimizer;       // of the final optimisation
  std::size_t graph_edges = 0;    // PCM
  bool clique_proven_optimal = false;
  bool clique_stopped = false;         // the time limit or node budget ended the search
  std::size_t clique_upper_bound = 0;  // on the number of mutually consistent closures
  std::uint64_t clique_nodes = 0;
  int gnc_iterations = 0;
  std::size_t audit_candidates = 0;         // closures the audit tested (ClosureAudit)
  std::size_t audit_growing = 0;            // of them, tested globally (grew with the window)
  std::vector<std::size_t> audit_rejected;  // closures it removed (edges, ascending)
  std::string audit_skipped;                // ClosureAudit::skipped
  double audit_seconds = 0.0;
  double rejection_seconds = 0.0, seconds = 0.0;
};

Result<Solution> solve_pose_graph(const PoseGraph& graph, const SolveParams& params);

// The kernel scale of a loss stage on `graph`'s loop closures: the stage's own, or
// sqrt(chi^2_0.999(d)) for the graph's residual dimension d (see the top of this file).
double loop_closure_loss_scale(const LossStage& loss, const PoseGraph& graph);
// The loss the final optimisation puts on loop closures under `strategy`: its M-estimator stage
// (GNC's kernel lives in its weights instead), none otherwise.
std::optional<RobustLoss> loop_closure_loss(const RejectionStrategy& strategy,
                                            const PoseGraph& graph);

}  // namespace concord::pose_graph
