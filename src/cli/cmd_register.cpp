// `concord register --source A --target B [--method gicp|gicp-pcm|pcl-gicp] [--strategy STR]
//  [--cost gicp|point-to-plane|point-to-point]
//  [--voxel LEAF_M] [--max-correspondence-distance M] [--neighbors K] [--initial FILE]
//  [--export-graphs DIR] [--json]`
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli_common.h"
#include "concord/geometry/se3.h"
#include "concord/geometry/voxel_grid.h"
#include "concord/io/dimacs.h"
#include "concord/io/pcd.h"
#include "concord/io/scan_io.h"
#include "concord/radar_gicp/gicp.h"
#include "pcl_gicp_baseline.h"
#include "table.h"

namespace concord::cli {
namespace {

struct RegisterArgs {
  std::string source, target, method = "gicp", strategy, initial, cost = "gicp";
  std::string export_graphs;  // folder for each ICP iteration's consistency graph (DIMACS)
  double voxel_m = 0.0;
  double max_distance_m = 1.0;
  int neighbors = 10;
  int threads = 1;
  bool drop_non_finite = false;
  bool json = false;
};

// 1-based vertex list, as DIMACS numbers vertices.
std::string one_based(const std::vector<std::size_t>& vertices) {
  std::string out;
  for (const std::size_t v : vertices) out += (out.empty() ? "" : " ") + std::to_string(v + 1);
  return out;
}

// Writes each PCM iteration's graph to dir/iteration_NN.clq, with the warm start and the clique
// found as comments, so that `concord bench-clique --dimacs-dir DIR` or any DIMACS solver can be
// run on the graphs of a real registration. The first write error is kept in `status`.
struct GraphExporter {
  std::string dir, header;
  std::size_t written = 0;
  Status status;

  void operator()(const radar_gicp::PcmIterationView& view) {
    if (!status.ok()) return;
    char name[32];
    std::snprintf(name, sizeof name, "iteration_%02d.clq", view.iteration);
    const std::string path = (std::filesystem::path(dir) / name).string();
    status = io::write_dimacs(
        *view.graph, path,
        {header + ", ICP iteration " + std::to_string(view.iteration),
         "warm start (" + std::to_string(view.warm_start->size()) +
             " vertices): " + one_based(*view.warm_start),
         std::string("clique found") + (view.proven_optimal ? " (proven maximum, " : " (") +
             std::to_string(view.clique->size()) + " vertices): " + one_based(*view.clique)});
    written += status.ok() ? 1 : 0;
  }
};

Result<Eigen::Isometry3d> read_matrix(const std::string& path) {
  std::ifstream file(path);
  if (!file) return io_error(path + ": cannot open file");
  Eigen::Matrix4d m;
  for (int k = 0; k < 16; ++k) {
    if (!(file >> m(k / 4, k % 4))) {
      return invalid_input(path + ": expected 16 numbers (a row-major 4x4 transform)");
    }
  }
  Eigen::Isometry3d t;
  t.matrix() = m;
  return t;
}

int run_register(const RegisterArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  radar_gicp::GicpParams params;
  params.max_correspondence_distance_m = args.max_distance_m;
  const std::string strategy_text =
      !args.strategy.empty() ? args.strategy
                             : (args.method == "gicp-pcm" ? "pcm:mahalanobis:exact" : "none");
  Result<RejectionStrategy> strategy = RejectionStrategy::parse(strategy_text);
  if (!strategy.ok()) return report_error(strategy.status());
  params.strategy = *strategy;
  Result<radar_gicp::RegistrationCost> cost = radar_gicp::parse_registration_cost(args.cost);
  if (!cost.ok()) return report_error(cost.status());
  if (args.method == "pcl-gicp" && *cost != radar_gicp::RegistrationCost::kGicp) {
    return report_error(invalid_argument("--cost applies to concord's registration, not pcl-gicp"));
  }
  params.cost = *cost;
  if (Status s = params.validate(); !s.ok()) return report_error(s);
  auto exporter = std::make_shared<GraphExporter>();
  if (!args.export_graphs.empty()) {
    if (args.method == "pcl-gicp" || !params.strategy.pcm) {
      return report_error(invalid_argument(
          "--export-graphs needs a strategy with a PCM stage (e.g. --method gicp-pcm)"));
    }
    std::error_code error;
    std::filesystem::create_directories(args.export_graphs, error);
    if (error) return report_error(io_error(args.export_graphs + ": " + error.message()));
    exporter->dir = args.export_graphs;
    exporter->header = "concord register " + args.source + " -> " + args.target + ", " +
                       params.strategy.to_string();
    params.pcm_observer = [exporter](const radar_gicp::PcmIterationView& view) {
      (*exporter)(view);
    };
  }
  Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();
  if (!args.initial.empty()) {
    Result<Eigen::Isometry3d> m = read_matrix(args.initial);
    if (!m.ok()) return report_error(m.status());
    initial = *m;
  }
  Result<PointCloud> source = read_cloud_file(args.source, args.drop_non_finite);
  if (!source.ok()) return report_error(source.status());
  Result<PointCloud> target = read_cloud_file(args.target, args.drop_non_finite);
  if (!target.ok()) return report_error(target.status());
  radar_gicp::GicpResult r;
  std::size_t source_points = 0, target_points = 0;
  const PointCloud source_cloud = geometry::voxel_downsample(*source, args.voxel_m);
  const PointCloud target_cloud = geometry::voxel_downsample(*target, args.voxel_m);
  if (args.method == "pcl-gicp") {
    // The peer baseline in the same process: PCL's own covariances, trees and optimiser.
    radar_gicp::PclGicpParams pcl;
    pcl.max_correspondence_distance_m = args.max_distance_m;
    pcl.k_neighbors = args.neighbors;
    if (Status st = pcl.validate(); !st.ok()) return report_error(st);
    if (Status st = source_cloud.validate(args.source); !st.ok()) return report_error(st);
    if (Status st = target_cloud.validate(args.target); !st.ok()) return report_error(st);
    Result<const radar_gicp::PclGicpPlugin*> baseline = pcl_gicp_baseline();
    if (!baseline.ok()) return report_error(baseline.status());
    r = (*baseline)->align(source_cloud.points, target_cloud.points, initial, pcl);
    source_points = source_cloud.size();
    target_points = target_cloud.size();
  } else {
    radar_gicp::CovarianceParams cp;
    cp.k_neighbors = args.neighbors;
    Result<radar_gicp::PreparedCloud> s = radar_gicp::prepare_cloud(source_cloud, cp);
    if (!s.ok()) return report_error(args.source + ": " + s.status().message());
    Result<radar_gicp::PreparedCloud> t = radar_gicp::prepare_cloud(target_cloud, cp);
    if (!t.ok()) return report_error(args.target + ": " + t.status().message());
    r = radar_gicp::align(*s, *t, initial, params);
    source_points = s->size();
    target_points = t->size();
  }
  const std::string method_label =
      args.method == "pcl-gicp" ? std::string("pcl-gicp") : params.strategy.to_string();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!exporter->status.ok()) return report_error(exporter->status);
  if (!r.status.ok() && r.status.code() != StatusCode::kNotConverged) return report_error(r.status);
  if (!r.status.ok()) report_warning(r.status.message());
  if (r.degenerate) report_warning("the registration is degenerate: a direction is unconstrained");
  const Eigen::Matrix4d m = r.T_target_source.matrix();
  if (args.json) {
    io::Json out = io::Json::object();
    io::Json matrix = io::Json::array();
    for (int k = 0; k < 16; ++k) matrix.push_back(m(k / 4, k % 4));
    out["T_target_source"] = matrix;
    out["inliers"] = r.inliers.size();
    out["correspondences"] = r.correspondences;
    out["iterations"] = r.iterations;
    out["method"] = args.method;
    out["strategy"] = method_label;
    out["cost"] = args.method == "pcl-gicp" ? std::string("gicp") : args.cost;
    out["status"] = std::string(to_string(r.status.code()));
    out["degenerate"] = r.degenerate;
    out["source_points"] = source_points;
    out["target_points"] = target_points;
    out["seconds"] = seconds;
    out["align_seconds"] = r.timings.total_s;
    if (!args.export_graphs.empty()) out["exported_graphs"] = exporter->written;
    print_json(out);
    return kExitOk;
  }
  std::cout << "T_target_source (" << method_label
            << (params.cost == radar_gicp::RegistrationCost::kGicp
                    ? std::string()
                    : ", " + std::string(radar_gicp::to_string(params.cost)))
            << ", " << r.iterations << " iterations, " << r.inliers.size() << "/"
            << r.correspondences << " matches kept, " << fixed(seconds * 1e3, 1) << " ms):\n";
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) std::cout << (col ? " " : "  ") << fixed(m(row, col), 6);
    std::cout << "\n";
  }
  if (!args.export_graphs.empty()) {
    std::cout << exporter->written << " consistency graphs (one per ICP iteration) in "
              << args.export_graphs << "/\n";
  }
  return kExitOk;
}

}  // namespace

void add_register_command(CLI::App& app, Action& action) {
  auto* cmd =
      app.add_subcommand("register", "Register two point clouds (GICP, GICP + PCM, PCL's GICP)");
  auto args = std::make_shared<RegisterArgs>();
  cmd->add_option("--source", args->source, "Source cloud (.pcd, .csv, or KITTI .bin)")->required();
  cmd->add_option("--target", args->target, "Target cloud")->required();
  cmd->add_option("--method", args->method, "gicp | gicp-pcm | pcl-gicp")
      ->check(CLI::IsMember({"gicp", "gicp-pcm", "pcl-gicp"}))
      ->capture_default_str();
  cmd->add_option(
      "--strategy", args->strategy,
      "Rejection strategy (default: none for gicp, pcm:mahalanobis:exact for gicp-pcm)");
  cmd->add_option("--cost", args->cost, "Per-match cost: gicp | point-to-plane | point-to-point")
      ->capture_default_str();
  cmd->add_option("--voxel", args->voxel_m, "Voxel leaf size in m (0 = none)")
      ->capture_default_str();
  cmd->add_option("--max-correspondence-distance", args->max_distance_m, "Association gate (m)")
      ->capture_default_str();
  cmd->add_option("--neighbors", args->neighbors, "k for the k-NN point covariances")
      ->capture_default_str();
  cmd->add_option("--initial", args->initial, "Initial guess: file with a row-major 4x4 matrix");
  // Part of the DESIGN §6 interface; radar GICP runs on one thread so far, so any value gives
  // the same (single-threaded) result.
  cmd->add_option("--threads", args->threads,
                  "Worker threads (accepted; registration is single-threaded for now)")
      ->capture_default_str();
  cmd->add_flag("--drop-non-finite", args->drop_non_finite,
                "Drop NaN/Inf points of PCD files (organised clouds) instead of failing");
  cmd->add_option("--export-graphs", args->export_graphs,
                  "Write each ICP iteration's consistency graph to DIR/iteration_NN.clq (DIMACS; "
                  "warm start and clique as comments)");
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->callback([&action, args] { action = [args] { return run_register(*args); }; });
}

}  // namespace concord::cli
