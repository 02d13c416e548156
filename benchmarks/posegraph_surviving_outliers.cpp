// Why do some injected wrong loop closures survive a rejection strategy? For each one the
// strategy keeps, and for a sample of the correct closures it keeps, this prints:
//   - its error (whitened r^T r) at the outlier-free optimum and at the strategy's solution,
//   - the correct closures with an endpoint within 20 poses of one of its endpoints,
//   - the exact leave-one-out likelihood-ratio statistic: twice the drop in the total cost (the
//     strategy's kernel on the kept closures, least squares on odometry) when the closure is
//     removed and the graph re-optimised from the solution. For a correct closure of a linear
//     Gaussian model it is chi^2(d) distributed; a closure the rest of the graph refutes scores far
//     above chi^2_d(0.999), one it can absorb at little cost scores like a correct one.
//
//   ./build/bin/posegraph_surviving_outliers GRAPH FRACTION [STRATEGY] [--information-is-sqrt]
//                                            [--window W]...
//
// --window W adds the windowed statistic (leave_one_out.h: only the poses within W steps of the
// closure's ends re-optimised) of every kept closure, and the distribution of the correct
// closures' against the wrong ones'. Given more than once, it also prints each closure's growth
// from the first window to each later one (the closure audit's candidate signal).
//
// FRACTION is the share of wrong closures among all closures (as benchmarks/posegraph_table.sh,
// seed 1); STRATEGY defaults to the CLI's (pcm:loop:exact+mest:cauchy).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "concord/io/g2o.h"
#include "concord/pose_graph/leave_one_out.h"
#include "concord/pose_graph/loop_invariant.h"
#include "concord/pose_graph/outliers.h"
#include "concord/pose_graph/solve.h"

using namespace concord;

namespace {

// Optimiser iterations for the leave-one-out solves: both sides must be converged, or the
// statistic measures the optimiser instead of the closure.
constexpr int kConvergedIterations = 1000;
// Correct closures sampled for comparison, evenly spread over the kept ones.
constexpr std::size_t kCorrectSample = 20;
// Neighbourhood (poses along the trajectory) in which other closures are counted.
constexpr std::size_t kNeighbourhood = 20;

int fail(const std::string& message) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  io::PoseGraphReadOptions read_options;
  std::vector<std::size_t> windows;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--window" && i + 1 < argc) {
      windows.push_back(static_cast<std::size_t>(std::atol(argv[++i])));
    } else if (arg == "--information-is-sqrt") {
      read_options.information_is_sqrt = true;
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() < 2) {
    return fail(
        "usage: posegraph_surviving_outliers GRAPH FRACTION [STRATEGY] "
        "[--information-is-sqrt]");
  }
  const double fraction = std::atof(positional[1].c_str());
  if (!(fraction > 0.0 && fraction < 1.0)) return fail("FRACTION must be in (0, 1)");
  Result<io::PoseGraphData> data = io::read_pose_graph(positional[0], read_options);
  if (!data.ok()) return fail(data.status().message());
  Result<pose_graph::PoseGraph> graph = pose_graph::make_pose_graph(*data);
  if (!graph.ok()) return fail(graph.status().message());

  Result<pose_graph::Solution> reference = pose_graph::solve_pose_graph(*graph, {});
  if (!reference.ok()) return fail("outlier-free optimum: " + reference.status().message());
  pose_graph::OutlierParams outliers;
  outliers.count = static_cast<std::size_t>(
      std::lround(fraction / (1.0 - fraction) * static_cast<double>(graph->loop_closures.size())));
  outliers.seed = 1;
  Result<std::vector<bool>> injected =
      pose_graph::inject_outliers(*graph, outliers, &reference->poses);
  if (!injected.ok()) return fail(injected.status().message());

  pose_graph::SolveParams params;
  Result<RejectionStrategy> strategy = RejectionStrategy::parse(
      positional.size() > 2 ? positional[2] : "pcm:loop:exact+mest:cauchy");
  if (!strategy.ok()) return fail(strategy.status().message());
  params.strategy = *strategy;
  Result<pose_graph::Solution> solution = pose_graph::solve_pose_graph(*graph, params);
  if (!solution.ok()) return fail(solution.status().message());

  // The cost the leave-one-out compares: odometry and kept closures, the strategy's kernel.
  pose_graph::OptimizeParams optimize;
  optimize.max_iterations = kConvergedIterations;
  optimize.loop_closure_loss = pose_graph::loop_closure_loss(params.strategy, *graph);
  Result<std::vector<double>> kept_weights = pose_graph::kept_edge_weights(*graph, solution->kept);
  if (!kept_weights.ok()) return fail(kept_weights.status().message());
  const std::vector<double>& weights = *kept_weights;
  Result<pose_graph::OptimizeResult> with =
      pose_graph::optimize(*graph, solution->poses, weights, optimize);
  if (!with.ok()) return fail(with.status().message());

  const std::vector<double> at_reference = pose_graph::edge_errors(*graph, reference->poses);
  const std::vector<double> at_solution = pose_graph::edge_errors(*graph, with->poses);
  std::size_t wrong_kept = 0;
  for (const std::size_t c : solution->kept) wrong_kept += (*injected)[c];
  const int dof = graph->residual_dof();
  std::printf(
      "%s: %zu wrong closures injected, %zu closures kept, %zu of them wrong; "
      "chi2_%d(0.999) = %.2f\n",
      positional[0].c_str(), outliers.count, solution->kept.size(), wrong_kept, dof,
      pose_graph::chi2_999(dof));

  // Quantiles of the correct closures' values.
  const auto print_correct = [](std::vector<double> correct) {
    std::sort(correct.begin(), correct.end());
    const auto at = [&](double q) {
      return correct[std::min(correct.size() - 1, static_cast<std::size_t>(q * correct.size()))];
    };
    std::printf(
        "  correct closures (%zu): median %.3f, 90%% %.3f, 99%% %.3f, 99.9%% %.3f, max %.3f\n",
        correct.size(), at(0.5), at(0.9), at(0.99), at(0.999), correct.back());
  };
  std::vector<std::vector<double>> statistics;
  for (const std::size_t window : windows) {
    pose_graph::LeaveOneOutParams loo;
    loo.window = window;
    loo.loop_closure_loss = optimize.loop_closure_loss;
    const auto start = std::chrono::steady_clock::now();
    Result<std::vector<double>> statistic =
        pose_graph::windowed_leave_one_out(*graph, with->poses, solution->kept, loo);
    if (!statistic.ok()) return fail(statistic.status().message());
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::vector<double> correct;
    std::printf("windowed leave-one-out, window %zu, %.1f s for %zu closures\n", window, seconds,
                solution->kept.size());
    for (std::size_t i = 0; i < solution->kept.size(); ++i) {
      if ((*injected)[solution->kept[i]]) {
        std::printf("  wrong closure %zu -> %zu: %.3f\n", graph->edges[solution->kept[i]].from,
                    graph->edges[solution->kept[i]].to, (*statistic)[i]);
      } else {
        correct.push_back((*statistic)[i]);
      }
    }
    print_correct(correct);
    statistics.push_back(std::move(*statistic));
  }
  for (std::size_t w = 1; w < windows.size(); ++w) {
    std::printf("growth from window %zu to %zu\n", windows[0], windows[w]);
    std::vector<double> correct;
    for (std::size_t i = 0; i < solution->kept.size(); ++i) {
      const double growth = statistics[w][i] - statistics[0][i];
      if ((*injected)[solution->kept[i]]) {
        std::printf("  wrong closure %zu -> %zu: %.3f\n", graph->edges[solution->kept[i]].from,
                    graph->edges[solution->kept[i]].to, growth);
      } else {
        correct.push_back(growth);
      }
    }
    print_correct(correct);
  }

  std::vector<std::size_t> examined;
  for (const std::size_t c : solution->kept) {
    if ((*injected)[c]) examined.push_back(c);
  }
  const std::size_t step = std::max<std::size_t>(1, solution->kept.size() / kCorrectSample);
  for (std::size_t i = 0; i < solution->kept.size(); i += step) {
    if (!(*injected)[solution->kept[i]]) examined.push_back(solution->kept[i]);
  }
  std::printf(
      "| closure | wrong | poses apart | correct closures within %zu poses | error at "
      "outlier-free optimum | error at solution | leave-one-out 2 dF |\n|---|---|---|---|"
      "---|---|---|\n",
      kNeighbourhood);
  for (const std::size_t c : examined) {
    const pose_graph::PoseGraph::Edge& edge = graph->edges[c];
    auto near = [&](std::size_t p, std::size_t q) {
      return q + kNeighbourhood >= p && q <= p + kNeighbourhood;
    };
    std::size_t nearby = 0;
    for (const std::size_t other : graph->loop_closures) {
      if (other == c || (*injected)[other]) continue;
      const pose_graph::PoseGraph::Edge& o = graph->edges[other];
      nearby += near(edge.from, o.from) || near(edge.from, o.to) || near(edge.to, o.from) ||
                near(edge.to, o.to);
    }
    std::vector<double> without_weights = weights;
    without_weights[c] = 0.0;
    Result<pose_graph::OptimizeResult> without =
        pose_graph::optimize(*graph, with->poses, without_weights, optimize);
    if (!without.ok()) return fail(without.status().message());
    const long apart = static_cast<long>(edge.to) - static_cast<long>(edge.from);
    std::printf("| %zu -> %zu | %s | %ld | %zu | %.1f | %.2f | %.2f |\n", edge.from, edge.to,
                (*injected)[c] ? "yes" : "no", std::labs(apart), nearby, at_reference[c],
                at_solution[c], 2.0 * (with->final_cost - without->final_cost));
    std::fflush(stdout);
  }
  return 0;
}
