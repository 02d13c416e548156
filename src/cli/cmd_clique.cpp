// `concord clique --dimacs FILE [--solver S] [--time-limit S] [--json]`: maximum clique of a
// DIMACS graph. Vertices are reported 1-based, as numbered in the file.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli_common.h"
#include "concord/io/dimacs.h"
#include "concord/solvers/clique_solvers.h"
#include "table.h"

namespace concord::cli {
namespace {

struct CliqueArgs {
  std::string dimacs;
  std::string solver = "exact";
  double time_limit_s = 0.0;
  int threads = 1;
  bool json = false;
};

int run_clique(const CliqueArgs& args) {
  Result<io::DimacsGraph> loaded = io::read_dimacs(args.dimacs);
  if (!loaded.ok()) return report_error(loaded.status());
  for (const std::string& w : loaded->warnings) report_warning(w);
  CliqueOptions options;
  options.time_limit_s = args.time_limit_s;
  options.threads = args.threads;
  const CliqueResult result = solvers::solve_max_clique(loaded->graph, args.solver, options);
  if (!result.status.ok() && result.status.code() != StatusCode::kTimeLimit) {
    return report_error(result.status);
  }
  std::vector<std::size_t> one_based;
  for (const std::size_t v : result.vertices) one_based.push_back(v + 1);
  if (args.json) {
    io::Json out = io::Json::object();
    out["file"] = args.dimacs;
    out["solver"] = args.solver;
    out["vertices_in_graph"] = loaded->graph.num_vertices();
    out["edges_in_graph"] = loaded->graph.num_edges();
    out["omega"] = result.vertices.size();
    out["proven_optimal"] = result.proven_optimal;
    out["upper_bound"] = result.upper_bound;
    out["nodes"] = result.nodes_explored;
    out["seconds"] = result.seconds;
    out["status"] = std::string(to_string(result.status.code()));
    out["vertices"] = io::Json::array_of(one_based);
    print_json(out);
    return kExitOk;
  }
  std::cout << args.dimacs << ": " << loaded->graph.num_vertices() << " vertices, "
            << loaded->graph.num_edges() << " edges\n"
            << "solver " << args.solver << ": clique of size " << result.vertices.size()
            << (result.proven_optimal ? " (proven maximum)"
                                      : " (upper bound " + std::to_string(result.upper_bound) + ")")
            << " in " << fixed(result.seconds, 4) << " s, " << result.nodes_explored << " nodes\n";
  if (!result.status.ok()) report_warning(result.status.message());
  std::cout << "vertices:";
  for (const std::size_t v : one_based) std::cout << ' ' << v;
  std::cout << '\n';
  return kExitOk;
}

}  // namespace

void add_clique_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("clique", "Maximum clique of a DIMACS graph");
  auto args = std::make_shared<CliqueArgs>();
  cmd->add_option("--dimacs", args->dimacs, "DIMACS .clq file")->required();
  cmd->add_option("--solver", args->solver,
                  "exact | exact-colour | exact-mis | greedy | kcore | bron-kerbosch")
      ->capture_default_str();
  cmd->add_option("--time-limit", args->time_limit_s, "Seconds; 0 = none (exact proves optimum)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->callback([&action, args] { action = [args] { return run_clique(*args); }; });
}

}  // namespace concord::cli
