// `concord info`: what this build offers — solvers, kernels, strategy grammar, and whether
// Ceres was built with SuiteSparse (used for sparse solves in the pose-graph problem).
#include <ceres/types.h>
#include <ceres/version.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "cli_common.h"
#include "concord/core/robust_loss.h"
#include "concord/solvers/clique_solvers.h"

namespace concord::cli {

void add_info_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("info", "List solvers, robust kernels and build features");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Print one JSON object");
  cmd->callback([&action, json] {
    action = [json] {
      const bool suitesparse =
          ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE);
      const CliqueSolverRegistry& registry = solvers::clique_solvers();
      io::Json out = io::Json::object();
      out["version"] = "0.1.0";
      out["ceres_version"] = CERES_VERSION_STRING;
      out["ceres_suitesparse"] = suitesparse;
      io::Json solver_list = io::Json::array();
      for (const std::string& name : registry.names()) {
        io::Json s = io::Json::object();
        s["name"] = name;
        s["description"] = registry.description(name);
        solver_list.push_back(s);
      }
      out["clique_solvers"] = solver_list;
      io::Json kernels = io::Json::array();
      for (const RobustKernel k : all_robust_kernels()) {
        io::Json entry = io::Json::object();
        entry["name"] = std::string(to_string(k));
        entry["default_scale"] = default_robust_scale(k);
        kernels.push_back(entry);
      }
      out["robust_kernels"] = kernels;
      out["invariants"] = io::Json::array_of(std::vector<std::string>{"euclidean", "mahalanobis"});
      if (*json) {
        print_json(out);
        return kExitOk;
      }
      std::cout << "concord 0.1.0\nceres " << CERES_VERSION_STRING
                << (suitesparse ? " (SuiteSparse available)" : " (no SuiteSparse)") << "\n"
                << "clique solvers:\n";
      for (const std::string& name : registry.names()) {
        std::cout << "  " << name << " — " << registry.description(name) << "\n";
      }
      std::cout << "robust kernels (default scale, whitened sigmas):\n";
      for (const RobustKernel k : all_robust_kernels()) {
        std::cout << "  " << to_string(k) << " " << default_robust_scale(k) << "\n";
      }
      std::cout << "invariants: euclidean, mahalanobis\n"
                << "strategies: none | mest:<kernel>[:<scale>] | gnc:<gm|tls>[:<scale>] | "
                   "pcm:<invariant>:<solver>[:<threshold>][+mest:...|+gnc:...]\n";
      return kExitOk;
    };
  });
}

}  // namespace concord::cli
