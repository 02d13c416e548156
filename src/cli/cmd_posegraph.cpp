// `concord posegraph --g2o FILE --strategy STR [--inject-outliers K --outlier-mode M --seed S]
//  [--initial-guess file|spanning-tree|odometry] [--audit-closures] [--out FILE.g2o]
//  [--plot FILE.svg] [--json]`
//  — pose-graph optimisation with loop-closure rejection (DESIGN.md §6). FILE is g2o or TORO
//  syntax, 2D or 3D.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>
#include <tuple>
#include <utility>

#include "cli_common.h"
#include "concord/io/g2o.h"
#include "concord/pose_graph/calibration.h"
#include "concord/pose_graph/outliers.h"
#include "concord/pose_graph/solve.h"
#include "posegraph_plot.h"
#include "progress.h"
#include "table.h"

namespace concord::cli {
namespace {

struct PoseGraphArgs {
  std::string g2o, strategy = "pcm:loop:exact+mest:cauchy", out, plot, outlier_mode = "random";
  std::size_t inject = 0, group_size = 5;
  std::uint64_t seed = 0;
  double time_limit_s = 0.0;
  std::uint64_t node_limit = pose_graph::SolveParams{}.clique_node_limit;
  int threads = 1, max_iterations = 100;
  bool information_is_sqrt = false;
  std::string information_scale = "1";
  std::string initial_guess = "file";
  bool audit_closures = false;
  bool outliers_between_robots = false;
  bool json = false;
};

int run_posegraph(const PoseGraphArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  Result<RejectionStrategy> strategy = RejectionStrategy::parse(args.strategy);
  if (!strategy.ok()) return report_error(strategy.status());
  pose_graph::SolveParams params;
  params.strategy = *strategy;
  params.clique_time_limit_s = args.time_limit_s;
  params.clique_node_limit = args.node_limit;
  params.threads = args.threads;
  params.optimize.max_iterations = args.max_iterations;
  // Ceres stays on one thread: with more, the cost is summed in per-thread parts and the
  // solution's last digits depend on the thread count (sphere2500: 1e-10 m in the RMSE).
  if (args.audit_closures) params.audit = pose_graph::ClosureAuditParams{};
  if (Status s = params.validate(); !s.ok()) return report_error(s);
  Result<pose_graph::OutlierMode> mode = pose_graph::parse_outlier_mode(args.outlier_mode);
  if (!mode.ok()) return report_error(mode.status());

  Result<io::PoseGraphData> data = io::read_pose_graph(args.g2o, {args.information_is_sqrt});
  if (!data.ok()) return report_error(data.status());
  for (const std::string& w : data->warnings) report_warning(args.g2o + ": " + w);
  Result<pose_graph::PoseGraph> graph = pose_graph::make_pose_graph(*data);
  if (!graph.ok()) return report_error(args.g2o + ": " + graph.status().message());
  if (const std::size_t alone = pose_graph::poses_without_odometry(*graph); alone > 0) {
    report_warning(args.g2o + ": " + std::to_string(alone) + " of " +
                   std::to_string(graph->num_poses()) +
                   " poses have no odometry edge (concord takes edges between consecutive ids as "
                   "odometry; with gaps in the numbering their edges are all loop closures, which "
                   "PCM cannot test against the odometry)");
  }
  if (args.initial_guess != "file") {
    const pose_graph::GuessTree tree = args.initial_guess == "odometry"
                                           ? pose_graph::GuessTree::kOdometryFirst
                                           : pose_graph::GuessTree::kFewestEdges;
    Result<std::vector<Eigen::Isometry3d>> guess = pose_graph::compose_along_tree(*graph, tree);
    if (!guess.ok()) return report_error(args.g2o + ": " + guess.status().message());
    graph->initial = std::move(*guess);
  }
  const pose_graph::PoseGraph clean = *graph;
  std::vector<bool> injected(graph->edges.size(), false);
  // The outlier-free least-squares optimum: what injected closures must disagree with, and the
  // trajectory the result is compared against.
  std::vector<Eigen::Isometry3d> reference;
  auto outlier_free_optimum = [&](const pose_graph::PoseGraph& g) -> Status {
    pose_graph::SolveParams reference_params;
    reference_params.optimize = params.optimize;
    Result<pose_graph::Solution> r = pose_graph::solve_pose_graph(g, reference_params);
    if (!r.ok())
      return Status(r.status().code(), "outlier-free reference: " + r.status().message());
    reference = r->poses;
    return Status();
  };
  if (args.inject > 0) {
    if (Status s = outlier_free_optimum(clean); !s.ok()) return report_error(s);
    pose_graph::OutlierParams outliers;
    outliers.count = args.inject;
    outliers.mode = *mode;
    outliers.group_size = args.group_size;
    outliers.seed = args.seed;
    outliers.between_chains = args.outliers_between_robots;
    Result<std::vector<bool>> flags = pose_graph::inject_outliers(*graph, outliers, &reference);
    if (!flags.ok()) return report_error(flags.status());
    injected = *flags;
  }
  // Information calibration, on the graph as the solver sees it (injected closures included).
  double information_scale = 1.0;
  const Result<pose_graph::InformationScale> estimate =
      pose_graph::estimate_information_scale(*graph);
  std::optional<pose_graph::InformationBlocks> blocks;
  if (args.information_scale == "auto") {
    if (!estimate.ok())
      return report_error("--information-scale auto: " + estimate.status().message());
    information_scale = estimate->scale;
  } else if (args.information_scale == "blocks") {
    if (!estimate.ok())
      return report_error("--information-scale blocks: " + estimate.status().message());
    Result<pose_graph::InformationBlocks> b =
        pose_graph::estimate_information_blocks(*graph, *estimate);
    if (!b.ok()) return report_error("--information-scale blocks: " + b.status().message());
    blocks = *b;
  } else {
    if (!parse_number(args.information_scale, &information_scale) || !(information_scale > 0.0) ||
        !std::isfinite(information_scale)) {
      return report_error(
          "--information-scale: expected a positive number, 'auto' or 'blocks', got '" +
          args.information_scale + "'");
    }
    if (estimate.ok() && (estimate->scale > 10.0 || estimate->scale < 0.1)) {
      report_warning(
          "the loop closures' scores against the odometry suggest the stated "
          "information is off by a factor " +
          fixed(estimate->scale, 1) + " (--information-scale auto applies it)");
    }
  }
  if (information_scale != 1.0) pose_graph::scale_information(*graph, information_scale);
  if (blocks) {
    pose_graph::scale_information(*graph, *blocks);
    // Per-block factors change the information's shape and so the least-squares optimum: the
    // outlier-free reference is re-optimised under the same information the solver uses.
    if (args.inject > 0) {
      pose_graph::PoseGraph calibrated_clean = clean;
      pose_graph::scale_information(calibrated_clean, *blocks);
      if (Status s = outlier_free_optimum(calibrated_clean); !s.ok()) return report_error(s);
    }
  }
  // Progress of the long stages on a terminal: one line per stage, replaced as it advances.
  std::optional<Progress> progress;
  std::string stage;
  params.progress = [&](const std::string& name, std::size_t done, std::size_t total) {
    if (name != stage) {
      if (progress) progress->finish();
      progress.emplace(name, total, !args.json && stderr_is_terminal());
      stage = name;
    }
    progress->update(done, total);
  };
  Result<pose_graph::Solution> solution = pose_graph::solve_pose_graph(*graph, params);
  if (progress) progress->finish();
  if (!solution.ok()) return report_error(args.g2o + ": " + solution.status().message());
  if (!solution->audit_skipped.empty()) {
    report_warning("closure audit stopped: " + solution->audit_skipped);
  }
  if (solution->clique_stopped) {
    report_warning("clique search stopped by its budget (" +
                   std::to_string(solution->clique_nodes) + " nodes): the clique is the best " +
                   "found, the maximum is at most " + std::to_string(solution->clique_upper_bound) +
                   " closures");
  }

  // Against the injected truth: precision/recall of the kept closures, and the trajectory error
  // to the outlier-free least-squares optimum (both anchored at the first pose).
  // With several robots, the same for the closures between them (map merging's measure).
  const std::size_t chains = pose_graph::odometry_chains(*graph);
  double precision = 0.0, recall = 0.0, ate = 0.0;
  std::optional<std::pair<double, double>> between_robots;
  if (args.inject > 0) {
    const std::vector<std::size_t> chain = pose_graph::chain_of_poses(*graph);
    const auto score = [&](bool between_only) {
      const auto counted = [&](std::size_t c) {
        const pose_graph::PoseGraph::Edge& e = graph->edges[c];
        return !between_only || chain[e.from] != chain[e.to];
      };
      std::size_t true_kept = 0, true_total = 0, kept = 0;
      for (const std::size_t c : graph->loop_closures) true_total += counted(c) && !injected[c];
      for (const std::size_t c : solution->kept) {
        kept += counted(c);
        true_kept += counted(c) && !injected[c];
      }
      return std::make_pair(kept == 0 ? 1.0 : double(true_kept) / double(kept),
                            true_total == 0 ? 1.0 : double(true_kept) / double(true_total));
    };
    std::tie(precision, recall) = score(false);
    if (chains > 1) between_robots = score(true);
    double sum = 0.0;
    for (std::size_t k = 0; k < clean.num_poses(); ++k) {
      sum += (solution->poses[k].translation() - reference[k].translation()).squaredNorm();
    }
    ate = std::sqrt(sum / static_cast<double>(clean.num_poses()));
  }
  if (!args.out.empty()) {
    pose_graph::PoseGraph used = *graph;
    used.edges.clear();
    std::vector<bool> keep(graph->edges.size(), false);
    for (const std::size_t c : solution->kept) keep[c] = true;
    for (std::size_t e = 0; e < graph->edges.size(); ++e) {
      if (graph->edges[e].odometry || keep[e]) used.edges.push_back(graph->edges[e]);
    }
    if (Status s = io::write_g2o(pose_graph::to_data(used, solution->poses), args.out); !s.ok()) {
      return report_error(s);
    }
  }
  if (!args.plot.empty()) {
    PoseGraphPlot plot;
    plot.graph = &*graph;
    plot.poses = solution->poses;
    plot.kept = solution->kept;
    if (args.inject > 0) {
      plot.reference = reference;
      plot.injected = injected;
    }
    plot.title = args.g2o + ": " + params.strategy.to_string() + ", " +
                 std::to_string(solution->kept.size()) + " of " +
                 std::to_string(graph->loop_closures.size()) + " closures kept";
    if (Status s = write_posegraph_plot(plot, args.plot); !s.ok()) return report_error(s);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const pose_graph::OptimizeResult& opt = solution->optimizer;
  if (args.json) {
    io::Json out = io::Json::object();
    out["dimension"] = graph->dimension;
    out["poses"] = graph->num_poses();
    out["edges"] = graph->edges.size();
    out["loop_closures"] = graph->loop_closures.size();
    out["odometry_chains"] = chains;
    out["kept"] = io::Json::array_of(solution->kept);
    if (args.inject > 0) {
      out["injected"] = args.inject;
      out["precision"] = precision;
      out["recall"] = recall;
      if (between_robots) {
        out["precision_between_robots"] = between_robots->first;
        out["recall_between_robots"] = between_robots->second;
      }
      out["ate_to_outlier_free_m"] = ate;
    }
    out["strategy"] = params.strategy.to_string();
    out["initial_guess"] = args.initial_guess;
    out["information_scale"] = information_scale;
    if (estimate.ok()) out["information_scale_estimate"] = estimate->scale;
    if (blocks) {
      io::Json b = io::Json::object();
      b["odometry_translation"] = blocks->odometry_translation;
      b["odometry_rotation"] = blocks->odometry_rotation;
      b["closure_translation"] = blocks->closure_translation;
      b["closure_rotation"] = blocks->closure_rotation;
      b["single"] = blocks->single;
      b["log_error"] = io::Json::array_of(std::vector<double>(
          blocks->log_error.data(), blocks->log_error.data() + blocks->log_error.size()));
      b["closures"] = blocks->closures;
      b["pairs"] = blocks->pairs;
      b["iterations"] = blocks->iterations;
      b["converged"] = blocks->converged;
      out["information_blocks"] = b;
    }
    out["linear_solver"] = opt.linear_solver;
    out["sparse_library"] = opt.sparse_library;
    out["iterations"] = opt.iterations;
    out["converged"] = opt.converged;
    out["initial_cost"] = opt.initial_cost;
    out["final_cost"] = opt.final_cost;
    if (params.strategy.pcm) {
      out["consistency_edges"] = solution->graph_edges;
      out["clique_proven_optimal"] = solution->clique_proven_optimal;
      out["clique_upper_bound"] = solution->clique_upper_bound;
      out["clique_nodes"] = solution->clique_nodes;
    }
    if (params.audit) {
      out["audit_candidates"] = solution->audit_candidates;
      out["audit_growing"] = solution->audit_growing;
      out["audit_rejected"] = io::Json::array_of(solution->audit_rejected);
      out["audit_seconds"] = solution->audit_seconds;
      if (!solution->audit_skipped.empty()) out["audit_skipped"] = solution->audit_skipped;
    }
    out["rejection_seconds"] = solution->rejection_seconds;
    out["seconds"] = seconds;
    print_json(out);
    return kExitOk;
  }
  std::cout << args.g2o << ": " << graph->dimension << "D, " << graph->num_poses() << " poses, "
            << graph->edges.size() << " edges, " << graph->loop_closures.size() << " loop closures"
            << (args.inject ? " (" + std::to_string(args.inject) + " injected)" : "")
            << (chains > 1 ? ", " + std::to_string(chains) + " odometry chains (robots)" : "")
            << "\n"
            << params.strategy.to_string() << ": kept " << solution->kept.size()
            << " loop closures; " << opt.linear_solver << " (" << opt.sparse_library << "), "
            << opt.iterations << " iterations, cost " << opt.initial_cost << " -> "
            << opt.final_cost << ", " << fixed(seconds, 3) << " s\n";
  if (blocks) {
    std::cout << "information per block (x the file's): odometry translation "
              << fixed(blocks->odometry_translation, 3) << ", rotation "
              << fixed(blocks->odometry_rotation, 3) << "; closures translation "
              << fixed(blocks->closure_translation, 3) << ", rotation "
              << fixed(blocks->closure_rotation, 3)
              << (blocks->converged ? "" : " (fit did not converge: the single factor)") << "\n";
  }
  if (params.audit && !solution->audit_skipped.empty()) {
    std::cout << "closure audit: stopped, " << solution->audit_skipped << " ("
              << fixed(solution->audit_seconds, 1) << " s)\n";
  } else if (params.audit) {
    std::cout << "closure audit: " << solution->audit_candidates << " closures tested ("
              << solution->audit_growing << " globally), " << solution->audit_rejected.size()
              << " removed (" << fixed(solution->audit_seconds, 1) << " s)\n";
  }
  if (args.inject > 0) {
    std::cout << "precision " << fixed(precision, 3) << ", recall " << fixed(recall, 3)
              << ", trajectory RMSE to the outlier-free optimum " << fixed(ate, 4) << "\n";
    if (between_robots) {
      std::cout << "closures between robots: precision " << fixed(between_robots->first, 3)
                << ", recall " << fixed(between_robots->second, 3) << "\n";
    }
  }
  return kExitOk;
}

}  // namespace

void add_posegraph_command(CLI::App& app, Action& action) {
  auto* cmd =
      app.add_subcommand("posegraph", "Pose-graph optimisation with loop-closure rejection");
  auto args = std::make_shared<PoseGraphArgs>();
  cmd->add_option("--g2o", args->g2o, "Pose graph (g2o or TORO syntax, 2D or 3D)")->required();
  cmd->add_option("--strategy", args->strategy,
                  "none | mest:<kernel>[:<scale>] | gnc:<tls|gm>[:<scale>] | "
                  "pcm:loop:<solver>[:<chi2>][+mest:...|+gnc:...]")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Write the optimised graph (odometry + kept closures), g2o");
  cmd->add_option("--plot", args->plot,
                  "Write the graph top-down as SVG: solution, kept and rejected closures (wrong "
                  "ones in red with --inject-outliers), outlier-free optimum");
  cmd->add_option("--inject-outliers", args->inject, "Add K wrong loop closures (seeded)")
      ->capture_default_str();
  cmd->add_option("--outlier-mode", args->outlier_mode, "random | grouped")->capture_default_str();
  cmd->add_option("--group-size", args->group_size, "Closures per group (grouped mode)")
      ->capture_default_str();
  cmd->add_flag("--outliers-between-robots", args->outliers_between_robots,
                "Injected closures join different odometry chains only (wrong inter-robot "
                "matches of a multi-robot graph)");
  cmd->add_option("--seed", args->seed, "Outlier seed")->capture_default_str();
  cmd->add_option("--time-limit", args->time_limit_s, "Clique time limit in s (0 = none)")
      ->capture_default_str();
  cmd->add_option("--node-limit", args->node_limit,
                  "Clique search nodes (0 = none); stops deterministically with the best clique")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "Threads (graph, clique, Ceres)")
      ->capture_default_str();
  cmd->add_option("--max-iterations", args->max_iterations, "Ceres iterations")
      ->capture_default_str();
  cmd->add_flag("--information-is-sqrt", args->information_is_sqrt,
                "The file stores square-root information (1/sigma), as sphere2500 does");
  cmd->add_option("--information-scale", args->information_scale,
                  "Multiply every information matrix by this, or 'auto': one factor estimated "
                  "from the closures' scores against the odometry (for files whose stated "
                  "covariances are off, as w100's), or 'blocks': four, for the odometry's and the "
                  "closures' translation and rotation blocks (for files whose stated shape is off "
                  "too, as sphere_smallnoise's identity)")
      ->capture_default_str();
  cmd->add_option("--initial-guess", args->initial_guess,
                  "Start of the optimisation: file (its vertices; without vertex lines the "
                  "spanning tree), spanning-tree (edge composition by fewest edges from the "
                  "first pose, closures as shortcuts) or odometry (along the odometry chain)")
      ->check(CLI::IsMember({"file", "spanning-tree", "odometry"}))
      ->capture_default_str();
  cmd->add_flag("--audit-closures", args->audit_closures,
                "After the strategy, remove kept closures that the rest of the graph refutes, "
                "including those it absorbs by bending a long stretch of the trajectory "
                "(windowed and global leave-one-out tests, calibrated on the kept closures)");
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->callback([&action, args] { action = [args] { return run_posegraph(*args); }; });
}

}  // namespace concord::cli
