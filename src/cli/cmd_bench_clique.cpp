// `concord bench-clique`: every chosen solver on a folder of DIMACS instances (checked against
// OMEGA.tsv when the folder has one) and on synthetic 3D-registration consistency graphs; prints
// a table of clique size found, proven?, bound and seconds (and inlier precision/recall for the
// synthetic graphs, whose inliers are known).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "cli_common.h"
#include "concord/core/euclidean_invariant.h"
#include "concord/io/dimacs.h"
#include "concord/registration/synthetic.h"
#include "concord/solvers/clique_solvers.h"
#include "table.h"

namespace concord::cli {
namespace {

struct BenchArgs {
  std::string dimacs_dir;
  std::string tier = "all";
  bool synthetic = false;
  std::vector<std::size_t> sizes{500, 1000, 2000, 5000};
  std::vector<double> outliers{0.5, 0.9, 0.99};
  double epsilon_m = 0.03;
  double noise_sigma_m = 0.005;
  std::vector<std::string> solvers{"exact", "greedy", "kcore"};
  double time_limit_s = 10.0;
  std::uint64_t seed = 1;
  std::string export_dir;   // write each synthetic graph as DIMACS here (for peer solvers)
  bool warm_start = false;  // start from each file's `c warm start ...: v1 v2 ...` line
  bool json = false;
};

struct KnownOmega {
  std::size_t omega = 0;
  bool lower_bound_only = false;  // the table says ">=omega": the best clique known
  std::string text;               // as the table writes it: "34" or ">=57"
  std::string tier;
};

// OMEGA.tsv: instance, vertices, edges, omega, tier (tab-separated, with a header line). A
// missing table is no table; a malformed omega is an error naming the line.
Result<std::map<std::string, KnownOmega>> read_omega_table(const std::filesystem::path& path) {
  std::map<std::string, KnownOmega> out;
  std::ifstream file(path);
  std::string line;
  std::getline(file, line);  // header
  for (std::size_t line_number = 2; std::getline(file, line); ++line_number) {
    std::istringstream fields(line);
    std::string instance, vertices, edges, omega, tier;
    if (std::getline(fields, instance, '\t') && std::getline(fields, vertices, '\t') &&
        std::getline(fields, edges, '\t') && std::getline(fields, omega, '\t') &&
        std::getline(fields, tier, '\t')) {
      KnownOmega known{0, omega.rfind(">=", 0) == 0, omega, tier};
      const std::string digits = known.lower_bound_only ? omega.substr(2) : omega;
      const auto [end, error] =
          std::from_chars(digits.data(), digits.data() + digits.size(), known.omega);
      if (digits.empty() || error != std::errc() || end != digits.data() + digits.size()) {
        return invalid_input(path.string() + ":" + std::to_string(line_number) + ": omega '" +
                             omega + "' is not a count or >=count");
      }
      out[instance] = known;
    }
  }
  return out;
}

// "ok" when consistent with the known clique number, otherwise what is wrong.
std::string check_against(const KnownOmega* known, std::size_t found, bool proven) {
  if (!known) return "-";
  const std::size_t omega = known->omega;
  if (!known->lower_bound_only && found > omega) return "BUG:exceeds-omega";
  if (proven && !known->lower_bound_only && found != omega) return "BUG:wrong-proof";
  if (found == omega) return "ok";
  return found > omega ? "improves-bound" : "below-omega";
}

// The 0-based vertices of a file's `c warm start (K vertices): v1 v2 ...` line (1-based, as
// `concord register --export-graphs` writes it); empty when the file has none.
Result<std::vector<std::size_t>> warm_start_of(const io::DimacsGraph& graph,
                                               const std::string& file) {
  std::vector<std::size_t> out;
  for (const std::string& comment : graph.comments) {
    if (comment.rfind("warm start", 0) != 0) continue;
    const std::size_t colon = comment.find(':');
    std::istringstream list(colon == std::string::npos ? "" : comment.substr(colon + 1));
    for (std::string token; list >> token;) {
      std::size_t v = 0, used = 0;
      try {
        v = std::stoul(token, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != token.size() || v < 1 || v > graph.graph.num_vertices()) {
        return invalid_input(file + ": warm start vertex '" + token + "' is not in 1.." +
                             std::to_string(graph.graph.num_vertices()));
      }
      out.push_back(v - 1);
    }
    if (!graph.graph.is_clique(out))
      return invalid_input(file + ": the warm start is not a clique");
    return out;
  }
  return out;
}

struct Row {
  std::string instance, tier, known, solver, check;
  std::size_t vertices = 0, edges = 0, found = 0, upper_bound = 0;
  bool proven = false;
  double seconds = 0.0;
  double precision = -1.0, recall = -1.0;  // synthetic only
};

int run_bench(const BenchArgs& args) {
  if (args.dimacs_dir.empty() && !args.synthetic) {
    return report_error("nothing to run: give --dimacs-dir DIR and/or --synthetic");
  }
  for (const std::string& s : args.solvers) {
    if (!solvers::clique_solvers().contains(s)) {
      Result<std::unique_ptr<MaxCliqueSolver>> bad = solvers::clique_solvers().create(s);
      return report_error(bad.status());
    }
  }
  CliqueOptions options;
  options.time_limit_s = args.time_limit_s;
  std::vector<Row> rows;
  // A progress line only on an interactive terminal.
  const bool progress = !args.json && isatty(STDERR_FILENO) == 1;

  if (!args.dimacs_dir.empty()) {
    const std::filesystem::path dir(args.dimacs_dir);
    if (!std::filesystem::is_directory(dir)) {
      return report_error(args.dimacs_dir + ": not a directory");
    }
    const Result<std::map<std::string, KnownOmega>> table = read_omega_table(dir / "OMEGA.tsv");
    if (!table.ok()) return report_error(table.status());
    const std::map<std::string, KnownOmega>& known = *table;
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() == ".clq") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& file : files) {
      const std::string instance = file.stem().string();
      const auto it = known.find(instance);
      const KnownOmega* omega = it == known.end() ? nullptr : &it->second;
      const std::string tier = omega ? omega->tier : "";
      if (args.tier != "all" && tier != args.tier) continue;
      Result<io::DimacsGraph> graph = io::read_dimacs(file.string());
      if (!graph.ok()) return report_error(graph.status());
      CliqueOptions file_options = options;
      if (args.warm_start) {
        Result<std::vector<std::size_t>> start = warm_start_of(*graph, file.string());
        if (!start.ok()) return report_error(start.status());
        file_options.initial_clique = std::move(*start);
      }
      for (const std::string& solver : args.solvers) {
        if (progress) std::cerr << "  " << instance << " / " << solver << " ...\r" << std::flush;
        const CliqueResult r = solvers::solve_max_clique(graph->graph, solver, file_options);
        Row row{instance, tier, omega ? omega->text : "", solver, ""};
        row.vertices = graph->graph.num_vertices();
        row.edges = graph->graph.num_edges();
        row.found = r.vertices.size();
        row.upper_bound = r.upper_bound;
        row.proven = r.proven_optimal;
        row.seconds = r.seconds;
        row.check = !graph->graph.is_clique(r.vertices)
                        ? "BUG:not-a-clique"
                        : check_against(omega, row.found, row.proven);
        rows.push_back(row);
      }
    }
  }

  if (args.synthetic) {
    for (const std::size_t n : args.sizes) {
      for (const double outlier_ratio : args.outliers) {
        registration::SyntheticCorrespondenceParams params;
        params.num_correspondences = n;
        params.outlier_ratio = outlier_ratio;
        params.noise_sigma_m = args.noise_sigma_m;
        params.seed = args.seed;
        Result<registration::SyntheticCorrespondences> data =
            registration::make_synthetic_correspondences(params);
        if (!data.ok()) return report_error(data.status());
        Result<EuclideanInvariant> invariant =
            EuclideanInvariant::create(data->set, {args.epsilon_m});
        if (!invariant.ok()) return report_error(invariant.status());
        Result<ConsistencyGraph> graph = build_consistency_graph(*invariant, {1});
        if (!graph.ok()) return report_error(graph.status());
        const std::string instance =
            "N" + std::to_string(n) + "_o" +
            std::to_string(static_cast<int>(std::lround(outlier_ratio * 100)));
        if (!args.export_dir.empty()) {
          std::filesystem::create_directories(args.export_dir);
          const Status written = io::write_dimacs(
              *graph, (std::filesystem::path(args.export_dir) / (instance + ".clq")).string());
          if (!written.ok()) return report_error(written);
        }
        for (const std::string& solver : args.solvers) {
          if (progress) std::cerr << "  " << instance << " / " << solver << " ...\r" << std::flush;
          const CliqueResult r = solvers::solve_max_clique(*graph, solver, options);
          Row row{instance, "synthetic", std::to_string(data->num_inliers()), solver, ""};
          row.vertices = n;
          row.edges = graph->num_edges();
          row.found = r.vertices.size();
          row.upper_bound = r.upper_bound;
          row.proven = r.proven_optimal;
          row.seconds = r.seconds;
          std::size_t true_positive = 0;
          for (const std::size_t v : r.vertices) true_positive += data->is_inlier[v] ? 1 : 0;
          row.precision = r.vertices.empty() ? 0.0 : double(true_positive) / r.vertices.size();
          row.recall = double(true_positive) / std::max<std::size_t>(1, data->num_inliers());
          row.check = graph->is_clique(r.vertices) ? "ok" : "BUG:not-a-clique";
          rows.push_back(row);
        }
      }
    }
  }
  if (progress) std::cerr << std::string(60, ' ') << "\r";

  if (args.json) {
    io::Json out = io::Json::object();
    io::Json list = io::Json::array();
    for (const Row& row : rows) {
      io::Json j = io::Json::object();
      j["instance"] = row.instance;
      j["tier"] = row.tier;
      j["vertices"] = row.vertices;
      j["edges"] = row.edges;
      j["known_omega"] = row.known;
      j["solver"] = row.solver;
      j["omega"] = row.found;
      j["proven_optimal"] = row.proven;
      j["upper_bound"] = row.upper_bound;
      j["seconds"] = row.seconds;
      if (row.precision >= 0.0) {
        j["inlier_precision"] = row.precision;
        j["inlier_recall"] = row.recall;
      }
      j["check"] = row.check;
      list.push_back(j);
    }
    out["rows"] = list;
    print_json(out);
  } else {
    Table table({"instance", "tier", "V", "E", "known", "solver", "found", "proven", "bound",
                 "seconds", "precision", "recall", "check"});
    std::map<std::string, double> total_seconds;
    for (const Row& row : rows) {
      table.add_row({row.instance, row.tier, std::to_string(row.vertices),
                     std::to_string(row.edges), row.known.empty() ? "-" : row.known, row.solver,
                     std::to_string(row.found), row.proven ? "yes" : "no",
                     std::to_string(row.upper_bound), fixed(row.seconds, 4),
                     row.precision >= 0.0 ? fixed(row.precision, 3) : "-",
                     row.recall >= 0.0 ? fixed(row.recall, 3) : "-", row.check});
      total_seconds[row.solver] += row.seconds;
    }
    std::cout << table.to_string();
    for (const auto& [solver, seconds] : total_seconds) {
      std::cout << "total " << solver << ": " << fixed(seconds, 3) << " s\n";
    }
  }
  const bool any_bug = std::any_of(rows.begin(), rows.end(),
                                   [](const Row& r) { return r.check.rfind("BUG", 0) == 0; });
  return any_bug ? report_error("a solver returned an invalid or wrong result (see 'check')")
                 : kExitOk;
}

}  // namespace

void add_bench_clique_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "bench-clique", "Run clique solvers on DIMACS instances and synthetic registration graphs");
  auto args = std::make_shared<BenchArgs>();
  cmd->add_option("--dimacs-dir", args->dimacs_dir, "Folder of .clq files (OMEGA.tsv optional)");
  cmd->add_option("--tier", args->tier, "OMEGA.tsv tier to run: must | stretch | all")
      ->check(CLI::IsMember({"must", "stretch", "all"}))
      ->capture_default_str();
  cmd->add_flag("--synthetic", args->synthetic,
                "Also run synthetic registration graphs (N x outlier ratio)");
  cmd->add_option("--sizes", args->sizes, "Synthetic N values")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--outliers", args->outliers, "Synthetic outlier ratios")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--epsilon", args->epsilon_m, "Euclidean invariant epsilon (m)")
      ->capture_default_str();
  cmd->add_option("--noise", args->noise_sigma_m, "Synthetic inlier noise sigma (m)")
      ->capture_default_str();
  cmd->add_option("--solvers", args->solvers, "Solvers to run")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--time-limit", args->time_limit_s, "Seconds per solve (0 = none)")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the synthetic graphs")->capture_default_str();
  cmd->add_option("--export-dir", args->export_dir,
                  "Write each synthetic graph to DIR/<instance>.clq (to run peer solvers on)");
  cmd->add_flag("--warm-start", args->warm_start,
                "Start each solver from the file's 'c warm start ...: v1 v2 ...' line, as "
                "`concord register --export-graphs` writes it (replays the ICP loop's calls)");
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->callback([&action, args] { action = [args] { return run_bench(*args); }; });
}

}  // namespace concord::cli
