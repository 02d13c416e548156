// End-to-end tests of the `concord` executable: exit codes, one-line errors, JSON output.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <utility>

#include "concord/io/dimacs.h"
#include "concord/io/json.h"
#include "concord/io/pcd.h"
#include "concord/io/sequence.h"
#include "concord/io/trajectory.h"
#include "support/ros_bag_writer.h"
#include "support/test_support.h"

namespace concord {
namespace {

struct CliRun {
  int code = -1;
  std::string out, err;
};

std::string read_file(const std::filesystem::path& path) {
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

CliRun run_cli(const std::string& args, const std::string& binary = CONCORD_CLI) {
  static int counter = 0;
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  // Unique per process and call: ctest runs test cases of this binary in parallel.
  const std::string tag = std::to_string(getpid()) + "_" + std::to_string(counter++);
  const std::filesystem::path out = dir / ("concord_cli_out_" + tag);
  const std::filesystem::path err = dir / ("concord_cli_err_" + tag);
  const std::string command =
      binary + " " + args + " >" + out.string() + " 2>" + err.string() + " </dev/null";
  const int status = std::system(command.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

io::Json parse_json_line(const std::string& text) {
  std::string error;
  std::optional<io::Json> j = io::Json::parse(text, &error);
  EXPECT_TRUE(j.has_value()) << error << "\n" << text;
  // Not value_or: GCC 12's -Wmaybe-uninitialized misfires on it in the sanitizer build.
  if (!j) return io::Json();
  return std::move(*j);
}

// The member `key` of a JSON object; a null value (and a test failure) when it is missing.
const io::Json& field(const io::Json& j, const std::string& key) {
  static const io::Json missing;
  const io::Json* found = j.find(key);
  if (found == nullptr) ADD_FAILURE() << "JSON has no key '" << key << "': " << j.dump();
  return found ? *found : missing;
}

// One line, starting with "error: ".
void expect_one_line_error(const CliRun& r, const std::string& fragment) {
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

TEST(Cli, HelpListsEverySubcommand) {
  const CliRun r = run_cli("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* cmd : {"simulate", "odometry", "compare", "sweep", "eval", "register", "match",
                          "clique", "posegraph", "bench-clique", "bench-match", "info", "import"}) {
    EXPECT_NE(r.out.find(cmd), std::string::npos) << cmd;
  }
}

TEST(Cli, EverySubcommandHasHelp) {
  for (const char* cmd : {"simulate", "odometry", "compare", "sweep", "eval", "register", "match",
                          "clique", "posegraph", "bench-clique", "bench-match", "info", "import"}) {
    const CliRun r = run_cli(std::string(cmd) + " --help");
    EXPECT_EQ(r.code, 0) << cmd;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << cmd;
  }
}

TEST(Cli, UsageErrorsExitTwo) {
  CliRun r = run_cli("");
  EXPECT_EQ(r.code, 2);
  expect_one_line_error(r, "subcommand");
  r = run_cli("clique");
  EXPECT_EQ(r.code, 2);
  expect_one_line_error(r, "--dimacs is required");
  r = run_cli("frobnicate");
  EXPECT_EQ(r.code, 2);
}

TEST(Cli, CliqueJson) {
  const CliRun r = run_cli("clique --dimacs " + test::shared_data("dimacs/C125.9.clq") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  EXPECT_EQ(field(j, "omega").as_number(), 34);
  EXPECT_TRUE(field(j, "proven_optimal").as_bool());
  EXPECT_EQ(field(j, "vertices").as_array().size(), 34u);
  EXPECT_EQ(field(j, "status").as_string(), "ok");
  for (const io::Json& v : field(j, "vertices").as_array()) {
    EXPECT_GE(v.as_number(), 1);  // 1-based, as in the file
    EXPECT_LE(v.as_number(), 125);
  }
}

TEST(Cli, CliqueTimeLimitIsReported) {
  const CliRun r = run_cli("clique --dimacs " + test::shared_data("dimacs/brock800_1.clq") +
                           " --time-limit 0.2 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  EXPECT_FALSE(field(j, "proven_optimal").as_bool());
  EXPECT_EQ(field(j, "status").as_string(), "time_limit");
  EXPECT_LE(field(j, "omega").as_number(), 23);
  EXPECT_LE(field(j, "seconds").as_number(), 0.22);
}

TEST(Cli, CliqueErrorsNameTheProblem) {
  CliRun r = run_cli("clique --dimacs /nonexistent.clq --json");
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "/nonexistent.clq: cannot open file");
  EXPECT_TRUE(r.out.empty());

  const std::filesystem::path bad = std::filesystem::temp_directory_path() / "concord_bad.clq";
  std::ofstream(bad) << "p edge 2 1\ne 1 3\n";
  r = run_cli("clique --dimacs " + bad.string());
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "concord_bad.clq:2: vertex out of range 1..2");

  r = run_cli("clique --dimacs " + test::shared_data("dimacs/MANN_a9.clq") + " --solver pmc");
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r,
                        "unknown clique solver 'pmc' (valid: bron-kerbosch, exact, exact-colour, "
                        "exact-mis, greedy, kcore)");
  std::filesystem::remove(bad);
}

TEST(Cli, InfoReportsSuiteSparse) {
  const CliRun r = run_cli("info --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  EXPECT_TRUE(field(j, "ceres_suitesparse").as_bool());
  EXPECT_EQ(field(j, "clique_solvers").as_array().size(), 6u);
  EXPECT_EQ(field(j, "robust_kernels").as_array().size(), 6u);
}

TEST(Cli, BenchCliqueSyntheticJson) {
  const CliRun r = run_cli("bench-clique --synthetic --sizes 200 --outliers 0.5,0.9 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  const io::Json::Array& rows = field(j, "rows").as_array();
  ASSERT_EQ(rows.size(), 6u);  // 2 graphs x 3 default solvers
  for (const io::Json& row : rows) {
    EXPECT_EQ(field(row, "check").as_string(), "ok");
    // The maximum clique of a registration graph is the inlier set (noise << epsilon).
    if (field(row, "solver").as_string() == "exact") {
      EXPECT_EQ(field(row, "inlier_precision").as_number(), 1.0);
      EXPECT_GE(field(row, "inlier_recall").as_number(), 0.95);
    }
  }
}

TEST(Cli, SimulateWritesASequenceAndAPlot) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("concord_cli_sim_" + std::to_string(getpid()));
  std::filesystem::remove_all(out);
  CliRun r = run_cli("simulate --scenario open_pit --seed 3 --frames 8 --out " + out.string() +
                     " --set radar.clutter_rate=0.2 --plot --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  EXPECT_EQ(field(j, "seed").as_number(), 3);
  EXPECT_EQ(field(field(j, "stats"), "frames").as_number(), 8);
  EXPECT_EQ(field(field(field(j, "stats"), "configured_rates"), "clutter_per_true").as_number(),
            0.2);
  for (const char* f : {"meta.yaml", "times.txt", "groundtruth.txt", "stats.json", "scene.svg",
                        "scans/000007.bin", "labels/000007.txt"}) {
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  }
  const std::string svg = read_file(out / "scene.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("id=\"trajectory\""), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  std::filesystem::remove_all(out);

  r = run_cli("simulate --frames 3 --out " + out.string() + " --set radar.bogus=1");
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "unknown simulator parameter 'radar.bogus'");
  r = run_cli("simulate --frames 0 --out " + out.string());
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "frames must be > 0");
  r = run_cli("simulate --list");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("radar.ghost_rate"), std::string::npos);
  std::filesystem::remove_all(out);
}

// A KITTI-format pair with analytically known RPE: the estimate has 2% scale drift along a
// straight drive, so every 10 m segment is 0.2 m off (2.0 %), and no rotation error.
TEST(Cli, EvalReproducesAnAnalyticKittiPair) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("concord_cli_eval_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream gt(dir / "gt.txt"), est(dir / "est.txt"), gt_tum(dir / "gt.tum"),
        est_tum(dir / "est.tum");
    for (int k = 0; k <= 100; ++k) {
      gt << "1 0 0 " << k << " 0 1 0 0 0 0 1 0\n";
      est << "1 0 0 " << 1.02 * k << " 0 1 0 0 0 0 1 0\n";
      gt_tum << 0.1 * k << " " << k << " 0 0 0 0 0 1\n";
      est_tum << 0.1 * k + 0.004 << " " << k + 5 << " 1 0 0 0 0 1\n";  // rigidly shifted
    }
  }
  CliRun r = run_cli("eval --gt " + (dir / "gt.txt").string() + " --est " +
                     (dir / "est.txt").string() + " --format kitti --lengths 10,50 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  io::Json j = parse_json_line(r.out);
  const io::Json& ten = field(field(j, "rpe"), "10");
  EXPECT_NEAR(field(ten, "trans_pct").as_number(), 2.0, 1e-9);
  EXPECT_NEAR(field(ten, "trans_rmse_m").as_number(), 0.2, 1e-9);
  EXPECT_NEAR(field(ten, "rot_deg_per_m").as_number(), 0.0, 1e-9);
  EXPECT_EQ(field(ten, "segments").as_number(), 91);
  EXPECT_EQ(field(field(field(j, "rpe"), "50"), "segments").as_number(), 51);
  // A length longer than the 100 m drive has no segment, so no error: null in JSON, "-" in the
  // table (not 0, which would read as a perfect estimate).
  r = run_cli("eval --gt " + (dir / "gt.txt").string() + " --est " + (dir / "est.txt").string() +
              " --format kitti --lengths 10,200 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json short_drive = parse_json_line(r.out);
  const io::Json& too_long = field(field(short_drive, "rpe"), "200");
  EXPECT_EQ(field(too_long, "segments").as_number(), 0);
  EXPECT_TRUE(field(too_long, "trans_rmse_m").is_null());
  EXPECT_TRUE(field(too_long, "rot_deg_per_m").is_null());
  r = run_cli("eval --gt " + (dir / "gt.txt").string() + " --est " + (dir / "est.txt").string() +
              " --format kitti --lengths 200");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::size_t row = r.out.find("      200 ");
  ASSERT_NE(row, std::string::npos) << r.out;
  const std::string line = r.out.substr(row, r.out.find('\n', row) - row);
  EXPECT_EQ(line.back(), '-') << line;
  EXPECT_EQ(line.find("0.0"), std::string::npos) << line;

  // --time-window: an estimate exact for 50 m, then 2% long; each half evaluated alone (KITTI
  // poses are timed by frame index) shows only its own error.
  {
    std::ofstream late(dir / "late.txt");
    for (int k = 0; k <= 100; ++k) {
      late << "1 0 0 " << (k <= 50 ? k : 50 + 1.02 * (k - 50)) << " 0 1 0 0 0 0 1 0\n";
    }
  }
  const std::string halves = "eval --gt " + (dir / "gt.txt").string() + " --est " +
                             (dir / "late.txt").string() + " --format kitti --lengths 10 --json";
  r = run_cli(halves + " --time-window 0,50");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json first_run = parse_json_line(r.out);
  const io::Json& first_half = field(field(first_run, "rpe"), "10");
  EXPECT_NEAR(field(first_half, "trans_rmse_m").as_number(), 0.0, 1e-9);
  EXPECT_EQ(field(first_half, "segments").as_number(), 41);
  r = run_cli(halves + " --time-window 50,100");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(field(field(field(parse_json_line(r.out), "rpe"), "10"), "trans_pct").as_number(),
              2.0, 1e-9);
  r = run_cli(halves + " --time-window 200,300");
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "0 matched poses inside");
  r = run_cli(halves + " --time-window 5,1");
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "T0 < T1");

  r = run_cli("eval --gt " + (dir / "gt.tum").string() + " --est " + (dir / "est.tum").string() +
              " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = parse_json_line(r.out);
  EXPECT_NEAR(field(j, "ate_rmse_m").as_number(), 0.0, 1e-9);  // SE(3)-aligned away
  EXPECT_EQ(field(j, "poses").as_number(), 101);
  r = run_cli("eval --gt " + (dir / "gt.tum").string() + " --est " + (dir / "est.tum").string() +
              " --align none --json");
  EXPECT_NEAR(field(parse_json_line(r.out), "ate_rmse_m").as_number(), std::sqrt(26.0), 1e-9);

  r = run_cli("eval --gt " + (dir / "missing.tum").string() + " --est " +
              (dir / "est.tum").string());
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "missing.tum: cannot open file");
  r = run_cli("eval --gt " + (dir / "gt.tum").string() + " --est " + (dir / "est.tum").string() +
              " --align umeyama");
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "valid: none, se3, sim3");
  std::filesystem::remove_all(dir);
}

// Translation (m) and rotation (rad) error of a `register --json` answer against the Velodyne
// pair's relative.txt; NaN when the answer has no 4x4 matrix (the test then fails).
std::pair<double, double> error_vs_velodyne_truth(const io::Json& answer) {
  const io::Json::Array& m = field(answer, "T_target_source").as_array();
  EXPECT_EQ(m.size(), 16u);
  if (m.size() != 16u) return {NAN, NAN};
  Eigen::Matrix4d estimate, truth;
  for (int k = 0; k < 16; ++k) estimate(k / 4, k % 4) = m[k].as_number();
  std::ifstream f(test::shared_data("velodyne_pair/relative.txt"));
  for (int k = 0; k < 16; ++k) f >> truth(k / 4, k % 4);
  const Eigen::Matrix4d error = truth.inverse() * estimate;
  return {error.topRightCorner(3, 1).norm(),
          std::acos(std::min(1.0, 0.5 * (error.topLeftCorner(3, 3).trace() - 1.0)))};
}

TEST(Cli, RegisterTheVelodynePair) {
  const std::string pair = test::shared_data("velodyne_pair/");
  CliRun r = run_cli("register --source " + pair + "251371071.pcd --target " + pair +
                     "251370668.pcd --voxel 0.25 --neighbors 20 --method gicp-pcm --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  const auto [translation_error, rotation_error] = error_vs_velodyne_truth(j);
  EXPECT_LT(translation_error, 0.05);
  EXPECT_LT(rotation_error, 0.6 * M_PI / 180.0);
  EXPECT_EQ(field(j, "strategy").as_string(), "pcm:mahalanobis:exact");
  EXPECT_GT(field(j, "inliers").as_number(), 100);

  r = run_cli("register --source " + pair + "nope.pcd --target " + pair + "251370668.pcd");
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "nope.pcd: no such file");
  r = run_cli("register --source " + pair + "251371071.pcd --target " + pair +
              "251370668.pcd --strategy pcm:euclidean:pmc");
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "unknown clique solver 'pmc'");

  // The point-to-plane cost on the same pair, and an unknown cost naming the valid ones.
  r = run_cli("register --source " + pair + "251371071.pcd --target " + pair +
              "251370668.pcd --voxel 0.25 --neighbors 20 --cost point-to-plane --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json plane = parse_json_line(r.out);
  EXPECT_EQ(field(plane, "cost").as_string(), "point-to-plane");
  const auto [plane_translation, plane_rotation] = error_vs_velodyne_truth(plane);
  EXPECT_LT(plane_translation, 0.05);
  EXPECT_LT(plane_rotation, 0.6 * M_PI / 180.0);
  r = run_cli("register --source " + pair + "251371071.pcd --target " + pair +
              "251370668.pcd --cost plane");
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "valid: gicp, point-to-plane, point-to-point");
}

// The vertices listed after the colon of the exported file's `c <label> ...: v1 v2 ...` line,
// 0-based.
std::vector<std::size_t> listed_vertices(const io::DimacsGraph& graph, const std::string& label) {
  for (const std::string& comment : graph.comments) {
    if (comment.rfind(label, 0) != 0) continue;
    std::istringstream list(comment.substr(comment.find(':') + 1));
    std::vector<std::size_t> out;
    for (std::size_t v; list >> v;) out.push_back(v - 1);
    return out;
  }
  ADD_FAILURE() << "no '" << label << "' comment";
  return {};
}

TEST(Cli, RegisterExportsEachIterationsConsistencyGraph) {
  const std::string pair = test::shared_data("velodyne_pair/");
  const auto dir =
      std::filesystem::temp_directory_path() / ("concord_cli_graphs_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  CliRun r = run_cli("register --source " + pair + "251371071.pcd --target " + pair +
                     "251370668.pcd --voxel 0.25 --neighbors 20 --method gicp-pcm --json "
                     "--export-graphs " +
                     dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  const auto iterations = static_cast<int>(field(j, "iterations").as_number());
  EXPECT_EQ(field(j, "exported_graphs").as_number(), iterations);
  for (int it = 0; it < iterations; ++it) {
    char name[32];
    std::snprintf(name, sizeof name, "iteration_%02d.clq", it);
    const std::filesystem::path path = dir / name;
    Result<io::DimacsGraph> graph = io::read_dimacs(path.string());
    ASSERT_TRUE(graph.ok()) << graph.status().message();
    EXPECT_TRUE(graph->warnings.empty());
    const std::vector<std::size_t> clique = listed_vertices(*graph, "clique found");
    EXPECT_TRUE(graph->graph.is_clique(clique)) << name;
    EXPECT_TRUE(graph->graph.is_clique(listed_vertices(*graph, "warm start"))) << name;
    // The exact solver on the file alone, without the registration's warm start, finds a clique
    // as large: the registration's was maximum.
    const CliRun solved = run_cli("clique --dimacs " + path.string() + " --json");
    ASSERT_EQ(solved.code, 0) << solved.err;
    EXPECT_EQ(field(parse_json_line(solved.out), "omega").as_number(),
              static_cast<double>(clique.size()))
        << name;
    // The last iteration's clique is the registration's inlier set.
    if (it + 1 == iterations) {
      EXPECT_EQ(static_cast<double>(clique.size()), field(j, "inliers").as_number());
    }
  }
  // bench-clique replays the calls from the files' warm starts and finds the same sizes.
  const CliRun replay =
      run_cli("bench-clique --dimacs-dir " + dir.string() + " --solvers exact --warm-start --json");
  ASSERT_EQ(replay.code, 0) << replay.err;
  const io::Json replayed = parse_json_line(replay.out);
  const io::Json::Array& rows = field(replayed, "rows").as_array();
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(iterations));
  for (const io::Json& row : rows) {
    Result<io::DimacsGraph> graph =
        io::read_dimacs((dir / (field(row, "instance").as_string() + ".clq")).string());
    ASSERT_TRUE(graph.ok()) << graph.status().message();
    EXPECT_EQ(field(row, "omega").as_number(),
              static_cast<double>(listed_vertices(*graph, "clique found").size()));
    EXPECT_TRUE(field(row, "proven_optimal").as_bool());
  }
  // A warm start naming a vertex the graph does not have is an error naming the file.
  {
    std::ofstream bad(dir / "bad.clq");
    bad << "c warm start (1 vertices): 9\np edge 2 1\ne 1 2\n";
  }
  const CliRun bad =
      run_cli("bench-clique --dimacs-dir " + dir.string() + " --solvers exact --warm-start");
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "bad.clq: warm start vertex '9' is not in 1..2");
  // So is a known clique number that is not a count, naming the table's line.
  {
    std::ofstream omega(dir / "OMEGA.tsv");
    omega << "instance\tvertices\tedges\tomega\ttier\nbad\t2\t1\t>=two\tfast\n";
  }
  const CliRun bad_omega = run_cli("bench-clique --dimacs-dir " + dir.string());
  EXPECT_EQ(bad_omega.code, 1);
  expect_one_line_error(bad_omega, "OMEGA.tsv:2: omega '>=two' is not a count or >=count");
  std::filesystem::remove_all(dir);

  r = run_cli("register --source " + pair + "251371071.pcd --target " + pair +
              "251370668.pcd --method gicp --export-graphs " + dir.string());
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "--export-graphs needs a strategy with a PCM stage");
}

TEST(Cli, PclGicpBaselineOnTheVelodynePair) {
  // PEERS.md: PCL's GICP lands at 2.6 cm / 0.47 deg on this pair; run in-process here.
  const std::string pair = test::shared_data("velodyne_pair/");
  const CliRun r = run_cli("register --source " + pair + "251371071.pcd --target " + pair +
                           "251370668.pcd --voxel 0.25 --neighbors 20 --method pcl-gicp --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  EXPECT_EQ(field(j, "strategy").as_string(), "pcl-gicp");
  const auto [translation_error, rotation_error] = error_vs_velodyne_truth(j);
  EXPECT_LT(translation_error, 0.05);
  EXPECT_LT(rotation_error, 0.6 * M_PI / 180.0);
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Cli, OdometryOnAShortSimulatedDrive) {
  const auto dir = std::filesystem::temp_directory_path() / "concord_cli_odometry";
  std::filesystem::remove_all(dir);
  const CliRun r = run_cli(
      "odometry --sequence 'sim:open_pit?frames=30&radar.trucks=0' "
      "--strategy pcm:mahalanobis:greedy --doppler-prior --out " +
      dir.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  EXPECT_EQ(field(j, "scans").as_number(), 30);
  EXPECT_TRUE(field(j, "rpe").contains("1"));
  // 30 frames at 8 m/s: a 24 m drive; with the Doppler prior the drift stays well below it.
  EXPECT_LT(field(j, "ate_rmse_m").as_number(), 2.0);
  const Result<io::Trajectory> tum = io::read_tum((dir / "trajectory.tum").string());
  ASSERT_TRUE(tum.ok()) << tum.status().message();
  EXPECT_EQ(tum->size(), 30u);
  const Result<io::Trajectory> kitti = io::read_kitti((dir / "trajectory.kitti").string());
  ASSERT_TRUE(kitti.ok()) << kitti.status().message();
  EXPECT_EQ(kitti->size(), 30u);
  const std::optional<io::Json> stats = io::Json::parse(read_text(dir / "stats.json"));
  ASSERT_TRUE(stats.has_value());
  EXPECT_EQ(field(*stats, "frames").as_array().size(), 30u);
  EXPECT_EQ(field(*stats, "strategy").as_string(), "pcm:mahalanobis:greedy");
  // Each registered scan reports its estimate's 1-sigma (the first scan starts the map).
  const io::Json& second = field(*stats, "frames").as_array()[1];
  ASSERT_TRUE(second.contains("sigma_deg")) << "no sigma in frame 1";
  for (const io::Json& v : field(second, "sigma_deg").as_array()) {
    EXPECT_GT(v.as_number(), 0.0);
    EXPECT_LT(v.as_number(), 10.0);
  }
  EXPECT_EQ(field(second, "sigma_m").as_array().size(), 3u);

  // With the rotation prior: runs and tracks; a non-positive spread is refused.
  const CliRun prior = run_cli(
      "odometry --sequence 'sim:open_pit?frames=30&radar.trucks=0' --strategy none "
      "--doppler-prior --rotation-prior --out " +
      (dir / "prior").string() + " --json");
  ASSERT_EQ(prior.code, 0) << prior.err;
  EXPECT_LT(field(parse_json_line(prior.out), "ate_rmse_m").as_number(), 2.0);

  // With the prediction gate as well (trucks in): runs and tracks; without both priors it is
  // refused, not silently off.
  const CliRun gate = run_cli(
      "odometry --sequence 'sim:open_pit?frames=30' --strategy none --doppler-prior "
      "--rotation-prior --prediction-gate --out " +
      (dir / "gate").string() + " --json");
  ASSERT_EQ(gate.code, 0) << gate.err;
  EXPECT_LT(field(parse_json_line(gate.out), "ate_rmse_m").as_number(), 2.0);
  // And the body gate, on a drive with eight trucks: fewer of their matches reach the strategy
  // than with the prediction gate alone, the static ones nearly all; what it held back is in
  // stats.json.
  std::map<std::string, io::Json> by_gate;
  for (const std::string extra : {"", " --body-gate"}) {
    const std::string out = (dir / (extra.empty() ? "trucks" : "trucks_body")).string();
    const CliRun run = run_cli(
        "odometry --sequence 'sim:open_pit?frames=120&radar.trucks=8' --strategy none "
        "--doppler-prior --rotation-prior --prediction-gate" +
        extra + " --out " + out + " --json");
    ASSERT_EQ(run.code, 0) << run.err;
    const std::optional<io::Json> stats = io::Json::parse(read_text(out + "/stats.json"));
    ASSERT_TRUE(stats.has_value());
    by_gate[extra] = *stats;
  }
  const auto matched = [&](const std::string& extra, const char* label) {
    return field(field(field(by_gate[extra], "labels"), label), "matched").as_number();
  };
  EXPECT_LT(matched(" --body-gate", "dynamic"), 0.75 * matched("", "dynamic"));  // 53% measured
  EXPECT_GT(matched(" --body-gate", "static"), 0.99 * matched("", "static"));
  double body_gated = 0.0;
  for (const io::Json& frame : field(by_gate[" --body-gate"], "frames").as_array()) {
    if (frame.contains("body_gated")) body_gated += field(frame, "body_gated").as_number();
  }
  EXPECT_GT(body_gated, 0.0);

  CliRun bad = run_cli(
      "odometry --sequence 'sim:open_pit?frames=5' --rotation-prior --angular-acceleration 0 "
      "--out " +
      (dir / "prior0").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "angular_acceleration_radps2");
  bad = run_cli(
      "odometry --sequence 'sim:open_pit?frames=5' --doppler-prior --doppler-model-sigma 0 "
      "--out " +
      (dir / "doppler0").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "doppler_model_sigma_m");
  bad = run_cli(
      "odometry --sequence 'sim:open_pit?frames=5' --doppler-prior --prediction-gate "
      "--out " +
      (dir / "gate0").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "needs both the doppler_prior and the rotation_prior");
  bad = run_cli(
      "odometry --sequence 'sim:open_pit?frames=5' --doppler-prior --rotation-prior "
      "--prediction-gate --prediction-gate-chi2 -1 --out " +
      (dir / "gate1").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "prediction_gate_chi2");
  bad = run_cli(
      "odometry --sequence 'sim:open_pit?frames=5' --doppler-prior --rotation-prior --body-gate "
      "--out " +
      (dir / "body0").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "body_gate needs prediction_gate");
  bad = run_cli(
      "odometry --sequence 'sim:open_pit?frames=5' --doppler-prior --rotation-prior "
      "--prediction-gate --body-gate --body-gate-radius 0 --out " +
      (dir / "body1").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "body_gate_radius_m must be > 0");
  bad = run_cli("odometry --sequence 'sim:open_pit?frames=5' --surface-scale -1 --out " +
                (dir / "surface").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "surface_scale_m2 must be >= 0");
  bad = run_cli("odometry --sequence 'sim:open_pit?frames=5' --in-plane nearest --out " +
                (dir / "in_plane").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "unknown in-plane variance 'nearest' (valid: spread, nearest-sample)");
  bad =
      run_cli("odometry --sequence sim:open_pit --strategy pcm:bogus:exact --out " + dir.string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "unknown invariant 'bogus'");
  bad = run_cli("odometry --sequence sim:open_pit --strategy mest:nope --out " + dir.string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "pcl-gicp, oracle");
  bad = run_cli("odometry --sequence " + (dir / "missing").string() + " --out " + dir.string());
  EXPECT_EQ(bad.code, 1);
  std::filesystem::remove_all(dir);
}

// The real TI mmWave recording (shared/data/radar_real), exported as one CSV row per detection
// with its scan times in a trigger table joined on header_seq, becomes a sequence folder that
// odometry runs on (no ground truth: metrics omitted, the path length reported).
TEST(Cli, ImportTurnsARecordedTableIntoASequence) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("concord_cli_import_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  const std::string data = test::shared_data("radar_real/rio_ti_mmwave/");
  const std::string import = "import --csv " + data + "radar_scans.csv --scan-column scan_idx ";
  const CliRun r = run_cli(import + "--times-csv " + data +
                           "radar_triggers.csv --join header_seq --time-columns "
                           "header_stamp_sec,header_stamp_nsec --out " +
                           (dir / "seq").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  // The data's README: 412 scans, 17872 detections, 19..87 per scan, ~40 s.
  EXPECT_EQ(field(j, "scans").as_number(), 412);
  EXPECT_EQ(field(j, "detections").as_number(), 17872);
  EXPECT_EQ(field(j, "min_per_scan").as_number(), 19);
  EXPECT_EQ(field(j, "max_per_scan").as_number(), 87);
  EXPECT_TRUE(field(j, "doppler").as_bool());
  EXPECT_NEAR(field(j, "duration_s").as_number(), 40.2, 0.5);
  // The first scan (header_seq 109) is at the stamp of the trigger with seq 109, its first row.
  const std::string times = read_text(dir / "seq" / "times.txt");
  EXPECT_EQ(times.substr(0, times.find('\n')), "1631895353.920825");

  const CliRun odometry = run_cli("odometry --sequence " + (dir / "seq").string() +
                                  " --strategy pcm:mahalanobis:exact --doppler-prior --out " +
                                  (dir / "odo").string() + " --json");
  ASSERT_EQ(odometry.code, 0) << odometry.err;
  const io::Json o = parse_json_line(odometry.out);
  EXPECT_EQ(field(o, "scans").as_number(), 412);
  EXPECT_EQ(o.find("rpe"), nullptr);
  // A hand-carried sensor over 40 s: a path of metres, not kilometres.
  EXPECT_GT(field(o, "path_length_m").as_number(), 5.0);
  EXPECT_LT(field(o, "path_length_m").as_number(), 100.0);
  EXPECT_GT(field(o, "doppler_distance_m").as_number(), 5.0);
  const Result<io::Trajectory> tum = io::read_tum((dir / "odo" / "trajectory.tum").string());
  ASSERT_TRUE(tum.ok()) << tum.status().message();
  EXPECT_EQ(tum->size(), 412u);
  // compare without ground truth: path lengths and failed scans instead of metrics, and the
  // distance the Doppler alone integrates to, as the reference for the path lengths.
  const CliRun compare =
      run_cli("compare --sequence " + (dir / "seq").string() +
              " --strategies none,mest:tukey --doppler-prior --out " + (dir / "compare").string());
  ASSERT_EQ(compare.code, 0) << compare.err;
  EXPECT_NE(compare.out.find("path m"), std::string::npos) << compare.out;
  EXPECT_EQ(compare.out.find("RPE"), std::string::npos) << compare.out;
  EXPECT_NE(compare.out.find("Doppler alone (no scan matching): "), std::string::npos)
      << compare.out;
  const std::optional<io::Json> summary =
      io::Json::parse(read_text(dir / "compare" / "summary.json"));
  ASSERT_TRUE(summary.has_value());
  EXPECT_GT(field(*summary, "doppler_distance_m").as_number(), 5.0);
  // The Doppler prior's settings are recorded with it.
  EXPECT_DOUBLE_EQ(field(field(*summary, "odometry"), "doppler_model_sigma_m").as_number(), 0.02);
  EXPECT_GT(field(field(*summary, "strategies").as_array()[0], "path_length_m").as_number(), 5.0);

  // Times that do not increase, and options that go together.
  const auto backwards = dir / "backwards.csv";
  std::ofstream(backwards) << "scan,t,x,y,z\na,2.0,1,0,0\nb,1.0,2,0,0\n";
  CliRun bad = run_cli("import --csv " + backwards.string() +
                       " --scan-column scan --time-columns t --out " + (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "scan 1 ('b') at 1.000000 s is not after scan 0 ('a')");
  bad = run_cli(import + "--times-csv " + data + "radar_triggers.csv --out " +
                (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "--times-csv and --join go together");
  bad = run_cli(import + "--times-csv " + data +
                "radar_triggers.csv --join point_idx --time-columns header_stamp_sec --out " +
                (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, ":3: scan '0' has another point_idx than on line 2");
  const auto millis = dir / "millis.csv";
  std::ofstream(millis) << "scan,t,x,y,z\na,1500,1,0,0\nb,1600,2,0,0\n";
  const CliRun ms =
      run_cli("import --csv " + millis.string() +
              " --scan-column scan --time-columns t --time-unit ms --out " + (dir / "ms").string());
  ASSERT_EQ(ms.code, 0) << ms.err;
  EXPECT_EQ(read_text(dir / "ms" / "times.txt"), "1.5\n1.6\n");
  const auto empty = dir / "empty.csv";
  std::ofstream(empty) << "scan,t,x,y,z\n";
  bad = run_cli("import --csv " + empty.string() + " --scan-column scan --out " +
                (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "no detection rows after the header");
  std::filesystem::remove_all(dir);
}

// The same recording read from its ROS bag gives the same sequence folder, file for file, as its
// CSV export above (the stager's own conversion); a bag's ground-truth topic is interpolated to
// the scan times; options of the other source are refused by name.
// The TI recording's driver has concord's Doppler sign (its geometry-only odometry, with no
// Doppler, moves towards the radar's boresight in 106 of 126 one-second windows, as its Doppler
// ego-velocities do in 78 of 78). Imported with --doppler-scale -1, as a driver of the other
// convention would have recorded it, every Doppler value is negated and the import says the
// Doppler looks reversed and what to give instead; odometry and compare with the Doppler prior
// say it again.
TEST(Cli, ImportTellsAReversedDopplerAndScalesIt) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("concord_cli_sign_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  const std::string bag = test::shared_data("radar_real/rio_ti_mmwave/ti_mmwave_rospkg_demo.bag");
  const std::string source =
      "import --bag " + bag + " --trigger-topic /sensor_platform/radar_right/trigger --json --out ";
  const CliRun as_recorded = run_cli(source + (dir / "as_recorded").string());
  ASSERT_EQ(as_recorded.code, 0) << as_recorded.err;
  const CliRun flipped = run_cli(source + (dir / "flipped").string() + " --doppler-scale -1");
  ASSERT_EQ(flipped.code, 0) << flipped.err;
  EXPECT_TRUE(field(parse_json_line(flipped.out), "doppler_looks_reversed").as_bool());
  EXPECT_NE(flipped.err.find("warning: the Doppler looks reversed: in 78 of the 78 scans"),
            std::string::npos)
      << flipped.err;
  EXPECT_NE(flipped.err.find("import it with --doppler-scale 1"), std::string::npos) << flipped.err;

  Result<io::Sequence> a = io::Sequence::open((dir / "as_recorded").string());
  Result<io::Sequence> b = io::Sequence::open((dir / "flipped").string());
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->size(), b->size());
  for (std::size_t i = 0; i < a->size(); i += 50) {
    Result<PointCloud> x = a->load_scan(i), y = b->load_scan(i);
    ASSERT_TRUE(x.ok() && y.ok());
    ASSERT_EQ(x->doppler.size(), y->doppler.size());
    ASSERT_FALSE(x->doppler.empty());
    for (std::size_t k = 0; k < x->doppler.size(); ++k) EXPECT_EQ(y->doppler[k], -x->doppler[k]);
    EXPECT_EQ(x->points, y->points);
  }

  const CliRun odometry = run_cli("odometry --sequence " + (dir / "flipped").string() +
                                  " --doppler-prior --json --out " + (dir / "odo").string());
  ASSERT_EQ(odometry.code, 0) << odometry.err;
  EXPECT_NE(odometry.err.find("the opposite --doppler-scale"), std::string::npos) << odometry.err;
  const CliRun no_prior = run_cli("odometry --sequence " + (dir / "flipped").string() +
                                  " --json --out " + (dir / "odo").string());
  ASSERT_EQ(no_prior.code, 0) << no_prior.err;
  EXPECT_EQ(no_prior.err.find("Doppler looks reversed"), std::string::npos) << no_prior.err;

  CliRun bad = run_cli(source + (dir / "bad").string() + " --doppler-scale 0");
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "--doppler-scale must be finite and not 0");
  std::filesystem::create_directories(dir / "plain");
  for (const char* name : {"1.csv", "2.csv"})
    std::ofstream(dir / "plain" / name) << "x,y,z\n1,2,3\n";
  bad = run_cli("import --scans-dir " + (dir / "plain").string() +
                " --times-from-names --doppler-scale -1 --out " + (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "--doppler-scale: the scans have no Doppler");
  std::filesystem::remove_all(dir);
}

TEST(Cli, ImportReadsTheRosBagAsItsCsvExport) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("concord_cli_bag_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  const std::string data = test::shared_data("radar_real/rio_ti_mmwave/");
  const std::string bag = data + "ti_mmwave_rospkg_demo.bag";
  const CliRun from_bag =
      run_cli("import --bag " + bag + " --trigger-topic /sensor_platform/radar_right/trigger " +
              "--out " + (dir / "bag").string() + " --json");
  ASSERT_EQ(from_bag.code, 0) << from_bag.err;
  const io::Json j = parse_json_line(from_bag.out);
  EXPECT_EQ(field(j, "scans").as_number(), 412);
  EXPECT_EQ(field(j, "detections").as_number(), 17872);
  EXPECT_EQ(field(j, "dropped_non_finite").as_number(), 0);
  EXPECT_NEAR(field(j, "doppler_distance_m").as_number(), 23.78, 0.01);  // results.md
  EXPECT_FALSE(field(j, "doppler_looks_reversed").as_bool());
  EXPECT_EQ(from_bag.err.find("Doppler looks reversed"), std::string::npos) << from_bag.err;
  const CliRun from_csv = run_cli(
      "import --csv " + data + "radar_scans.csv --scan-column scan_idx --times-csv " + data +
      "radar_triggers.csv --join header_seq --time-columns header_stamp_sec,header_stamp_nsec "
      "--out " +
      (dir / "csv").string());
  ASSERT_EQ(from_csv.code, 0) << from_csv.err;
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir / "csv")) {
    if (!entry.is_regular_file()) continue;
    const auto twin = dir / "bag" / std::filesystem::relative(entry.path(), dir / "csv");
    ASSERT_TRUE(std::filesystem::exists(twin)) << twin;
    ASSERT_EQ(read_text(entry.path()), read_text(twin)) << twin;
    ++files;
  }
  EXPECT_EQ(files, 2u + 412u);  // meta.yaml, times.txt and the scans

  // The listing names the trigger topic; --list needs a bag, an import needs --out.
  const CliRun listing = run_cli("import --bag " + bag + " --list");
  ASSERT_EQ(listing.code, 0) << listing.err;
  EXPECT_NE(listing.out.find("--trigger-topic (of /ti_mmwave/radar_scan_pcl)"), std::string::npos)
      << listing.out;
  CliRun bad = run_cli("import --csv " + data + "radar_scans.csv --list");
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "--list lists a bag's topics: it needs --bag");
  bad = run_cli("import --bag " + bag + " --trigger-topic /sensor_platform/radar_right/trigger");
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "--out is required");

  // Unstamped clouds: the error says what to give instead.
  bad = run_cli("import --bag " + bag + " --out " + (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "header stamp 0 (the driver does not stamp its clouds)");
  bad = run_cli("import --bag " + bag + " --scan-column scan_idx --out " + (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "--scan-column is for --csv, not --bag");
  bad =
      run_cli("import --csv " + data + "radar_scans.csv --scan-column scan_idx --topic /x --out " +
              (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "--topic is for --bag, not --csv");
  bad = run_cli("import --out " + (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "give one recording: --csv FILE, --bag FILE or --scans-dir DIR");
  bad = run_cli("import --bag " + bag + " --stamps record --trigger-topic /t --out " +
                (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "--stamps and --trigger-topic");

  // Ground truth from a topic: PoseStamped at 9.9 .. 10.3 s with x = 2 (t - 10), scans at 10.0,
  // 10.05 and 10.2 s: interpolated, x = 0, 0.1, 0.4.
  std::vector<test::TestMessage> messages;
  for (const std::uint32_t ms : {0u, 50u, 200u}) {
    messages.push_back(
        {1, 70, ms, test::radar_cloud(test::ros_header(ms, 10, ms * 1000000u), {{5, 1, 0, 0}})});
  }
  for (std::uint32_t k = 0; k < 5; ++k) {
    const double t = 9.9 + 0.1 * k;
    messages.push_back(
        {2, 70, 300 + k,
         test::ros_header(k, static_cast<std::uint32_t>(t),
                          static_cast<std::uint32_t>(std::lround((t - std::floor(t)) * 1e9))) +
             test::ros_pose(2 * (t - 10), 0, 0, 0, 0, 0, 1)});
  }
  const auto gt_bag = dir / "gt.bag";
  std::ofstream(gt_bag, std::ios::binary) << test::make_bag(
      {{1, "/radar", "sensor_msgs/PointCloud2"}, {2, "/gt", "geometry_msgs/PoseStamped"}},
      messages);
  const CliRun with_gt = run_cli("import --bag " + gt_bag.string() +
                                 " --groundtruth-topic /gt --out " + (dir / "gt").string());
  ASSERT_EQ(with_gt.code, 0) << with_gt.err;
  EXPECT_NE(with_gt.out.find("with ground truth"), std::string::npos) << with_gt.out;
  const Result<io::Trajectory> gt = io::read_tum((dir / "gt" / "groundtruth.txt").string());
  ASSERT_TRUE(gt.ok()) << gt.status().message();
  ASSERT_EQ(gt->size(), 3u);
  EXPECT_NEAR(gt->at(0).T_world_sensor.translation().x(), 0.0, 1e-6);
  EXPECT_NEAR(gt->at(1).T_world_sensor.translation().x(), 0.1, 1e-6);
  EXPECT_NEAR(gt->at(2).T_world_sensor.translation().x(), 0.4, 1e-6);
  std::filesystem::remove_all(dir);
}

// A simulated sequence exported as one CSV table and its ground truth as TUM comes back through
// import as the same sequence: odometry on it gives the original's trajectory and metrics; the
// ground truth is moved by --T-base-sensor and trimmed to its span on request.
// A folder of scan files becomes a sequence: the simulator's own scans and times.txt come back
// byte for byte; PCD files named by their times in ms are ordered by number (950 before 1050),
// not as text; mixed kinds, miscounted or repeated times and options of other sources are errors.
TEST(Cli, ImportReadsAFolderOfScanFiles) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("concord_cli_scans_dir_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  ASSERT_EQ(run_cli("simulate --frames 12 --seed 3 --out " + (dir / "sim").string()).code, 0);
  const Result<io::Sequence> sim = io::Sequence::open((dir / "sim").string());
  ASSERT_TRUE(sim.ok()) << sim.status().message();
  const std::string sim_dir = (dir / "sim").string();
  const CliRun bin =
      run_cli("import --scans-dir " + sim_dir + "/scans --times " + sim_dir +
              "/times.txt --bin-fields x,y,z,doppler,intensity --out " + (dir / "bin").string());
  ASSERT_EQ(bin.code, 0) << bin.err;
  EXPECT_EQ(read_text(dir / "bin" / "times.txt"), read_text(dir / "sim" / "times.txt"));
  for (std::size_t i = 0; i < sim->size(); ++i) {
    const std::string name = io::scan_file_name(i, "bin");
    EXPECT_EQ(read_text(dir / "bin" / name), read_text(dir / "sim" / name)) << name;
  }

  std::filesystem::create_directories(dir / "pcd");
  for (std::size_t i = 0; i < sim->size(); ++i) {
    const Result<PointCloud> scan = sim->load_scan(i);
    ASSERT_TRUE(scan.ok());
    const std::string name = std::to_string(950 + 100 * i) + ".pcd";
    ASSERT_TRUE(io::write_pcd(*scan, (dir / "pcd" / name).string()).ok());
  }
  const std::string pcd_dir = (dir / "pcd").string();
  const CliRun pcd = run_cli("import --scans-dir " + pcd_dir +
                             " --times-from-names --time-unit ms --out " + (dir / "seq").string());
  ASSERT_EQ(pcd.code, 0) << pcd.err;
  const Result<io::Sequence> seq = io::Sequence::open((dir / "seq").string());
  ASSERT_TRUE(seq.ok()) << seq.status().message();
  ASSERT_EQ(seq->size(), sim->size());
  for (std::size_t i = 0; i < seq->size(); ++i) {
    EXPECT_NEAR(seq->times()[i], 0.95 + 0.1 * static_cast<double>(i), 1e-9);
    const Result<PointCloud> a = seq->load_scan(i), b = sim->load_scan(i);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a->points, b->points) << i;
    EXPECT_EQ(a->doppler, b->doppler) << i;
  }

  // Without a time source: i / rate, with a warning.
  const CliRun untimed =
      run_cli("import --scans-dir " + pcd_dir + " --out " + (dir / "u").string());
  ASSERT_EQ(untimed.code, 0) << untimed.err;
  EXPECT_NE(untimed.err.find("no --times or --times-from-names"), std::string::npos);
  {
    const std::string times = read_text(dir / "sim" / "times.txt");
    std::ofstream(dir / "short.txt") << times.substr(0, times.rfind('\n', times.size() - 2) + 1);
  }
  CliRun bad = run_cli("import --scans-dir " + pcd_dir + " --times " +
                       (dir / "short.txt").string() + " --out " + (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "11 times for the 12 scans");
  std::ofstream(dir / "pcd" / "0.95e3.pcd") << read_text(dir / "pcd" / "950.pcd");
  bad = run_cli("import --scans-dir " + pcd_dir + " --times-from-names --time-unit ms --out " +
                (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "name the same time");
  std::filesystem::remove(dir / "pcd" / "0.95e3.pcd");
  std::ofstream(dir / "pcd" / "stray.csv") << "x,y,z\n1,2,3\n";
  bad = run_cli("import --scans-dir " + pcd_dir + " --out " + (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "both .pcd and .csv scans");
  bad = run_cli("import --scans-dir " + pcd_dir + " --trigger-topic /t --out " +
                (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "--trigger-topic is for --bag, not --scans-dir");
  std::filesystem::remove_all(dir);
}

TEST(Cli, ImportWithGroundTruthReproducesTheSequence) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("concord_cli_import_gt_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  ASSERT_EQ(run_cli("simulate --frames 40 --seed 2 --out " + (dir / "sim").string()).code, 0);
  const Result<io::Sequence> sim = io::Sequence::open((dir / "sim").string());
  ASSERT_TRUE(sim.ok()) << sim.status().message();
  {
    std::ofstream csv(dir / "scans.csv");
    csv << "scan,stamp,x,y,z,doppler,intensity\n" << std::setprecision(17);
    for (std::size_t i = 0; i < sim->size(); ++i) {
      const Result<PointCloud> scan = sim->load_scan(i);
      ASSERT_TRUE(scan.ok());
      for (std::size_t k = 0; k < scan->size(); ++k) {
        const Eigen::Vector3d& p = scan->points[k];
        csv << i << "," << sim->times()[i] << "," << p.x() << "," << p.y() << "," << p.z() << ","
            << scan->doppler[k] << "," << scan->intensity[k] << "\n";
      }
    }
  }
  const std::string import = "import --csv " + (dir / "scans.csv").string() +
                             " --scan-column scan --time-columns stamp --groundtruth " +
                             (dir / "sim" / "groundtruth.txt").string();
  ASSERT_EQ(run_cli(import + " --out " + (dir / "seq").string()).code, 0);
  const std::string odometry = " --strategy none --doppler-prior --json --out ";
  const CliRun original =
      run_cli("odometry --sequence " + (dir / "sim").string() + odometry + (dir / "a").string());
  const CliRun imported =
      run_cli("odometry --sequence " + (dir / "seq").string() + odometry + (dir / "b").string());
  ASSERT_EQ(original.code, 0) << original.err;
  ASSERT_EQ(imported.code, 0) << imported.err;
  // Equal up to the ground truth's round trip through TUM (quaternion -> matrix -> quaternion,
  // last bits), which moves the trajectory's starting pose by ~1e-16.
  const Result<io::Trajectory> ta = io::read_tum((dir / "a" / "trajectory.tum").string());
  const Result<io::Trajectory> tb = io::read_tum((dir / "b" / "trajectory.tum").string());
  ASSERT_TRUE(ta.ok() && tb.ok());
  ASSERT_EQ(ta->size(), 40u);
  ASSERT_EQ(tb->size(), 40u);
  for (std::size_t i = 0; i < ta->size(); ++i) {
    EXPECT_EQ((*ta)[i].time, (*tb)[i].time);
    EXPECT_TRUE((*ta)[i].T_world_sensor.isApprox((*tb)[i].T_world_sensor, 1e-9)) << i;
  }
  const io::Json a = parse_json_line(original.out), b = parse_json_line(imported.out);
  for (const char* length : {"1", "10"}) {
    EXPECT_NEAR(field(field(field(a, "rpe"), length), "trans_rmse_m").as_number(),
                field(field(field(b, "rpe"), length), "trans_rmse_m").as_number(), 1e-9);
  }
  EXPECT_NEAR(field(a, "ate_rmse_m").as_number(), field(b, "ate_rmse_m").as_number(), 1e-9);

  // The ground truth is of the base: the sensor sits 1 m ahead and 0.5 m up, turned 90 degrees.
  const CliRun moved =
      run_cli(import + " --T-base-sensor 0,-1,0,1,1,0,0,0,0,0,1,0.5,0,0,0,1 --out " +
              (dir / "moved").string());
  ASSERT_EQ(moved.code, 0) << moved.err;
  const Result<io::Sequence> moved_seq = io::Sequence::open((dir / "moved").string());
  ASSERT_TRUE(moved_seq.ok()) << moved_seq.status().message();
  Eigen::Isometry3d base_sensor = Eigen::Isometry3d::Identity();
  base_sensor.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).matrix();
  base_sensor.translation() = Eigen::Vector3d(1.0, 0.0, 0.5);
  for (const std::size_t i : {0u, 17u, 39u}) {
    const Eigen::Isometry3d expected = (*sim->groundtruth())[i].T_world_sensor * base_sensor;
    EXPECT_TRUE((*moved_seq->groundtruth())[i].T_world_sensor.isApprox(expected, 1e-6)) << i;
  }
  EXPECT_TRUE(moved_seq->meta().T_base_sensor.isApprox(base_sensor));
  // The same mounting as x y z qx qy qz qw (90 degrees about z: qz = qw = sqrt(1/2)).
  const CliRun moved7 =
      run_cli(import + " --T-base-sensor 1,0,0.5,0,0,0.70710678,0.70710678 --out " +
              (dir / "moved7").string());
  ASSERT_EQ(moved7.code, 0) << moved7.err;
  const Result<io::Sequence> moved7_seq = io::Sequence::open((dir / "moved7").string());
  ASSERT_TRUE(moved7_seq.ok()) << moved7_seq.status().message();
  for (const std::size_t i : {0u, 17u, 39u}) {
    EXPECT_TRUE((*moved7_seq->groundtruth())[i].T_world_sensor.isApprox(
        (*moved_seq->groundtruth())[i].T_world_sensor, 1e-6))
        << i;
  }

  // A ground truth covering scans 5..34 only: an error naming the first scan outside it, or,
  // with --trim-to-groundtruth, the 30 scans inside.
  {
    const io::Trajectory& gt = *sim->groundtruth();
    ASSERT_TRUE(
        io::write_tum(io::Trajectory(gt.begin() + 5, gt.begin() + 35), (dir / "part.tum").string())
            .ok());
  }
  const std::string partial = "import --csv " + (dir / "scans.csv").string() +
                              " --scan-column scan --time-columns stamp --groundtruth " +
                              (dir / "part.tum").string() + " --out " + (dir / "part").string();
  CliRun bad = run_cli(partial);
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "no ground truth at");
  EXPECT_NE(bad.err.find("--trim-to-groundtruth"), std::string::npos) << bad.err;
  const CliRun trimmed = run_cli(partial + " --trim-to-groundtruth --json");
  ASSERT_EQ(trimmed.code, 0) << trimmed.err;
  EXPECT_EQ(field(parse_json_line(trimmed.out), "scans").as_number(), 30);
  EXPECT_EQ(field(parse_json_line(trimmed.out), "trimmed_scans").as_number(), 10);
  EXPECT_TRUE(io::Sequence::open((dir / "part").string()).ok());
  bad = run_cli(import + " --T-base-sensor 1,0,0 --out " + (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "16 numbers");
  bad = run_cli(import + " --T-base-sensor 2,0,0,0,1,0,0,0,0,0,1,0,0,0,0,1 --out " +
                (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "is not a rotation");
  bad = run_cli(import + " --T-base-sensor 1,0,0,0,0,0,2 --out " + (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "has norm 2.0000, not 1");
  std::filesystem::remove_all(dir);
}

TEST(Cli, CompareWritesTablesAndPlotsIndependentOfJobs) {
  const auto dir = std::filesystem::temp_directory_path() / "concord_cli_compare";
  std::filesystem::remove_all(dir);
  const std::string common =
      "compare --sequence 'sim:open_pit?frames=25' --lengths 1,10 "
      "--strategies none,mest:tukey,pcm:euclidean:greedy,oracle --out ";
  CliRun one = run_cli(common + (dir / "one").string() + " --jobs 1");
  ASSERT_EQ(one.code, 0) << one.err;
  CliRun two = run_cli(common + (dir / "two").string() + " --jobs 3 --json");
  ASSERT_EQ(two.code, 0) << two.err;
  // The table: one row per strategy, the change vs plain GICP, the plot paths.
  for (const char* name : {"none", "mest:tukey", "pcm:euclidean:greedy", "oracle"}) {
    EXPECT_NE(one.out.find(std::string("\n") + name + " "), std::string::npos) << name;
  }
  EXPECT_NE(one.out.find("vs none"), std::string::npos);
  EXPECT_NE(one.out.find("rpe.svg"), std::string::npos);
  // Same trajectories whatever --jobs.
  for (const char* folder : {"none", "mest_tukey", "pcm_euclidean_greedy", "oracle"}) {
    const std::string a = read_text(dir / "one" / folder / "trajectory.tum");
    EXPECT_FALSE(a.empty()) << folder;
    EXPECT_EQ(a, read_text(dir / "two" / folder / "trajectory.tum")) << folder;
  }
  const io::Json j = parse_json_line(two.out);
  ASSERT_EQ(field(j, "strategies").as_array().size(), 4u);
  const io::Json& first = field(j, "strategies").as_array()[0];
  EXPECT_EQ(field(first, "name").as_string(), "none");
  EXPECT_TRUE(field(field(first, "rpe"), "10").contains("trans_rmse_m"));
  // Against the labels: plain GICP and the M-estimator keep every match they are handed, the
  // oracle is handed static detections only, PCM keeps a subset; and plain GICP's matches
  // summed over the labels are the matches its stats.json counts scan by scan.
  EXPECT_NE(one.out.find("Against the labels"), std::string::npos);
  std::map<std::string, std::size_t> matched_sum, kept_sum;
  for (const io::Json& strategy : field(j, "strategies").as_array()) {
    const std::string name = field(strategy, "name").as_string();
    const io::Json& labels = field(strategy, "labels");
    for (const char* label : {"static", "ghost", "clutter", "dynamic"}) {
      const auto matched =
          static_cast<std::size_t>(field(field(labels, label), "matched").as_number());
      const auto kept = static_cast<std::size_t>(field(field(labels, label), "kept").as_number());
      EXPECT_LE(kept, matched) << name << " " << label;
      if (name == "none" || name == "mest:tukey") {
        EXPECT_EQ(kept, matched) << name << " " << label;
      }
      if (name == "oracle" && std::string(label) != "static") {
        EXPECT_EQ(matched, 0u) << label;
      }
      matched_sum[name] += matched;
      kept_sum[name] += kept;
    }
  }
  EXPECT_GT(matched_sum["oracle"], 0u);
  EXPECT_LT(kept_sum["pcm:euclidean:greedy"], matched_sum["pcm:euclidean:greedy"]);
  std::size_t correspondences = 0;
  const std::optional<io::Json> stats =
      io::Json::parse(read_text(dir / "one" / "none" / "stats.json"));
  ASSERT_TRUE(stats.has_value());
  for (const io::Json& frame : field(*stats, "frames").as_array()) {
    correspondences += static_cast<std::size_t>(field(frame, "correspondences").as_number());
  }
  EXPECT_EQ(matched_sum["none"], correspondences);
  EXPECT_NE(read_text(dir / "one" / "summary.csv").find(",static_matched,static_kept,"),
            std::string::npos);
  // summary.json on disk parses; summary.csv has a header and one row per strategy.
  EXPECT_TRUE(io::Json::parse(read_text(dir / "one" / "summary.json")).has_value());
  EXPECT_EQ(count(read_text(dir / "one" / "summary.csv"), "\n"), 5u);
  // Each plot is an SVG document with one series per strategy.
  for (const char* plot : {"trajectories.svg", "rpe.svg", "error_time.svg"}) {
    const std::string svg = read_text(dir / "one" / plot);
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u) << plot;
    EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
    EXPECT_EQ(count(svg, "<g "), count(svg, "</g>")) << plot;
    for (const char* name : {"none", "mest:tukey", "pcm:euclidean:greedy", "oracle"}) {
      EXPECT_EQ(count(svg, std::string("id=\"series-") + name + "\""), 1u) << plot << " " << name;
    }
  }
  const CliRun bad = run_cli(
      "compare --sequence 'sim:open_pit?frames=5' --strategies none,magic "
      "--out " +
      (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "pcl-gicp, oracle");
  std::filesystem::remove_all(dir);
}

TEST(Cli, CompareWithoutGroundTruthOmitsMetrics) {
  const auto dir = std::filesystem::temp_directory_path() / "concord_cli_compare_nogt";
  std::filesystem::remove_all(dir);
  ASSERT_EQ(run_cli("simulate --frames 12 --out " + (dir / "seq").string()).code, 0);
  std::filesystem::remove(dir / "seq" / "groundtruth.txt");
  const CliRun r =
      run_cli("compare --sequence " + (dir / "seq").string() +
              " --strategies none,pcm:mahalanobis:greedy --out " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("no ground truth"), std::string::npos);
  EXPECT_EQ(r.out.find("RPE"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "none" / "trajectory.tum"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "rpe.svg"));
  // A label file with a line fewer than its scan's detections is named.
  const std::filesystem::path label_file = dir / "seq" / "labels" / "000003.txt";
  std::string labels = read_text(label_file);
  labels.erase(0, labels.find('\n') + 1);
  std::ofstream(label_file, std::ios::trunc) << labels;
  const CliRun short_labels = run_cli("compare --sequence " + (dir / "seq").string() +
                                      " --strategies none --out " + (dir / "out3").string());
  EXPECT_EQ(short_labels.code, 1);
  expect_one_line_error(short_labels, "labels/000003.txt: ");
  expect_one_line_error(short_labels, " labels for the ");
  // The oracle needs labels; this folder still has them, so it is accepted.
  std::filesystem::remove_all(dir / "seq" / "labels");
  const CliRun oracle = run_cli("compare --sequence " + (dir / "seq").string() +
                                " --strategies oracle --out " + (dir / "out2").string());
  EXPECT_EQ(oracle.code, 1);
  expect_one_line_error(oracle, "needs detection labels");
  std::filesystem::remove_all(dir);
}

// The columns of a sweep.csv row that do not depend on timing: everything but ms_per_scan
// (found by the header's name).
std::vector<std::string> csv_rows_without_timing(const std::string& csv) {
  std::vector<std::string> rows;
  std::istringstream lines(csv);
  std::string line;
  std::optional<std::size_t> timing;
  while (std::getline(lines, line)) {
    std::vector<std::string> fields;
    std::istringstream in(line);
    std::string f;
    while (std::getline(in, f, ',')) fields.push_back(f);
    if (!timing) {
      timing = static_cast<std::size_t>(std::find(fields.begin(), fields.end(), "ms_per_scan") -
                                        fields.begin());
    }
    if (*timing < fields.size()) fields.erase(fields.begin() + static_cast<long>(*timing));
    std::string joined;
    for (const std::string& x : fields) joined += x + ",";
    rows.push_back(joined);
  }
  return rows;
}

TEST(Cli, SweepWritesRowsPlotsAndResumes) {
  const auto dir = std::filesystem::temp_directory_path() / "concord_cli_sweep";
  std::filesystem::remove_all(dir);
  const std::string common =
      "sweep --sequence 'sim:open_pit?frames=25' --lengths 1,10 --grid outliers=all,none "
      "--grid pcm.tau=3.84,6.63 --strategies none,pcm:mahalanobis:greedy --out ";
  const CliRun one = run_cli(common + (dir / "one").string() + " --jobs 1");
  ASSERT_EQ(one.code, 0) << one.err;
  const CliRun two = run_cli(common + (dir / "two").string() + " --jobs 2 --json");
  ASSERT_EQ(two.code, 0) << two.err;
  // 2 x 2 settings x 2 strategies: a header and 8 rows, the swept keys as the first columns.
  const std::string csv = read_text(dir / "one" / "sweep.csv");
  EXPECT_EQ(count(csv, "\n"), 9u);
  EXPECT_EQ(csv.rfind("outliers,pcm.tau,strategy,seed,rpe1_trans_rmse_m", 0), 0u) << csv;
  EXPECT_NE(csv.find("\nnone,6.63,pcm:mahalanobis:greedy,1,"), std::string::npos) << csv;
  // Results do not depend on --jobs.
  EXPECT_EQ(csv_rows_without_timing(csv),
            csv_rows_without_timing(read_text(dir / "two" / "sweep.csv")));
  // The table per key and one plot per key, one series per strategy.
  EXPECT_NE(one.out.find("by outliers"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("pcm.tau=3.84"), std::string::npos) << one.out;
  for (const char* plot : {"sweep_outliers.svg", "sweep_pcm.tau.svg"}) {
    const std::string svg = read_text(dir / "one" / plot);
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u) << plot;
    EXPECT_EQ(count(svg, "<g "), count(svg, "</g>")) << plot;
    for (const char* name : {"none", "pcm:mahalanobis:greedy"}) {
      EXPECT_EQ(count(svg, std::string("id=\"series-") + name + "\""), 1u) << plot << " " << name;
    }
  }
  const io::Json j = parse_json_line(two.out);
  EXPECT_EQ(field(j, "cells").as_number(), 8.0);
  EXPECT_EQ(field(j, "axes").as_array().size(), 2u);
  // Resume: a lost cell is recomputed, the others are read back, the CSV is the same.
  std::vector<std::filesystem::path> cells;
  for (const auto& e : std::filesystem::directory_iterator(dir / "one" / "cells")) {
    if (e.path().filename() != "config.json") cells.push_back(e.path());
  }
  ASSERT_EQ(cells.size(), 8u);
  std::filesystem::remove(cells.front());
  const CliRun resumed = run_cli(common + (dir / "one").string());
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming: 7 of 8"), std::string::npos) << resumed.err;
  EXPECT_EQ(csv_rows_without_timing(csv),
            csv_rows_without_timing(read_text(dir / "one" / "sweep.csv")));
  // A cell whose CSV fields are another version's (the label columns missing) is run again.
  {
    std::optional<io::Json> cell = io::Json::parse(read_text(cells.back()));
    ASSERT_TRUE(cell.has_value());
    std::string fields = field(*cell, "csv").as_string();
    for (int k = 0; k < 8; ++k) fields.erase(fields.rfind(','));
    (*cell)["csv"] = fields;
    std::ofstream(cells.back(), std::ios::trunc) << cell->dump() << "\n";
  }
  const CliRun older = run_cli(common + (dir / "one").string());
  ASSERT_EQ(older.code, 0) << older.err;
  EXPECT_NE(older.err.find("resuming: 7 of 8"), std::string::npos) << older.err;
  EXPECT_EQ(csv_rows_without_timing(csv),
            csv_rows_without_timing(read_text(dir / "one" / "sweep.csv")));
  // Other base settings in the same folder are refused, not mixed in.
  const CliRun other = run_cli(common + (dir / "one").string() + " --doppler-prior");
  EXPECT_EQ(other.code, 1);
  expect_one_line_error(other, "other base settings");
  // Bad grids name the problem.
  CliRun bad = run_cli("sweep --grid colour=red --out " + (dir / "bad").string());
  EXPECT_EQ(bad.code, 1);
  expect_one_line_error(bad, "unknown key 'colour'");
  bad = run_cli("sweep --grid outliers=ghost --out " + (dir / "bad").string());
  expect_one_line_error(bad, "unknown kind 'ghost'");
  bad = run_cli("sweep --grid sim.radar.bogus=1 --out " + (dir / "bad").string());
  expect_one_line_error(bad, "radar.bogus");
  bad = run_cli("sweep --grid pcm.tau=-1 --out " + (dir / "bad").string());
  expect_one_line_error(bad, "mahalanobis_tau must be > 0");
  bad = run_cli("sweep --sequence ../shared/data/velodyne_pair --grid outliers=none --out " +
                (dir / "bad").string());
  expect_one_line_error(bad, "is not a sim: sequence");
  bad = run_cli("sweep --out " + (dir / "bad").string());
  expect_one_line_error(bad, "nothing to sweep");
  bad = run_cli("sweep --grid gicp.prediction_gate=16.27 --out " + (dir / "bad").string());
  expect_one_line_error(bad, "needs both the doppler_prior and the rotation_prior");
  // The prediction gate as a swept setting: off (0) and its chi2 bound.
  const CliRun gate = run_cli(
      "sweep --sequence 'sim:open_pit?frames=25' --lengths 1 --doppler-prior --rotation-prior "
      "--grid gicp.prediction_gate=0,16.27 --strategies none --out " +
      (dir / "gate").string());
  ASSERT_EQ(gate.code, 0) << gate.err;
  const std::string gate_csv = read_text(dir / "gate" / "sweep.csv");
  EXPECT_EQ(count(gate_csv, "\n"), 3u) << gate_csv;
  EXPECT_NE(gate_csv.find("\n0,none,1,"), std::string::npos) << gate_csv;
  EXPECT_NE(gate_csv.find("\n16.27,none,1,"), std::string::npos) << gate_csv;
  // The in-plane variance model as a swept setting: both rows, and they differ beyond the key.
  const CliRun in_plane = run_cli(
      "sweep --sequence 'sim:open_pit?frames=25' --lengths 1 "
      "--grid covariance.nearest_sample=0,1 --strategies none --out " +
      (dir / "in_plane").string());
  ASSERT_EQ(in_plane.code, 0) << in_plane.err;
  const std::string in_plane_csv = read_text(dir / "in_plane" / "sweep.csv");
  const std::size_t spread_row = in_plane_csv.find("\n0,none,1,");
  const std::size_t nearest_row = in_plane_csv.find("\n1,none,1,");
  ASSERT_NE(spread_row, std::string::npos) << in_plane_csv;
  ASSERT_NE(nearest_row, std::string::npos) << in_plane_csv;
  auto row_after_key = [&](std::size_t at) {
    const std::size_t begin = in_plane_csv.find(",none,1,", at) + 8;
    const std::size_t end = in_plane_csv.find('\n', begin);
    return in_plane_csv.substr(begin, end - begin);
  };
  EXPECT_NE(row_after_key(spread_row), row_after_key(nearest_row)) << in_plane_csv;
  std::filesystem::remove_all(dir);
}

TEST(Cli, PosegraphOptimisesAndWritesG2o) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("concord_pg_" + std::to_string(getpid()) + ".g2o");
  const CliRun r = run_cli(
      "posegraph --g2o ../shared/data/pose_graphs/pose3example-grid.txt "
      "--strategy none --out " +
      out.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  EXPECT_EQ(field(j, "dimension").as_number(), 3);
  EXPECT_EQ(field(j, "poses").as_number(), 27);
  EXPECT_EQ(field(j, "sparse_library").as_string(), "SUITE_SPARSE");
  EXPECT_EQ(field(j, "linear_solver").as_string(), "SPARSE_NORMAL_CHOLESKY");
  EXPECT_LE(field(j, "final_cost").as_number(), field(j, "initial_cost").as_number());
  const std::string written = read_file(out);
  EXPECT_EQ(std::count(written.begin(), written.end(), '\n'), 27 + 44);
  EXPECT_EQ(written.rfind("VERTEX_SE3:QUAT 0 ", 0), 0u);
  // The written graph reads back and is already optimal.
  const CliRun again = run_cli("posegraph --g2o " + out.string() + " --strategy none --json");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NEAR(field(parse_json_line(again.out), "initial_cost").as_number(),
              field(j, "final_cost").as_number(), 1e-6 * (1 + field(j, "final_cost").as_number()));
  std::filesystem::remove(out);
}

TEST(Cli, PosegraphRejectsInjectedClosures) {
  const CliRun r = run_cli(
      "posegraph --g2o ../shared/data/pose_graphs/pose3example-grid.txt "
      "--inject-outliers 6 --seed 3 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  EXPECT_EQ(field(j, "strategy").as_string(), "pcm:loop:exact+mest:cauchy");
  EXPECT_EQ(field(j, "loop_closures").as_number(), 18 + 6);
  EXPECT_EQ(field(j, "precision").as_number(), 1.0);
  EXPECT_GE(field(j, "recall").as_number(), 0.95);
  EXPECT_LT(field(j, "ate_to_outlier_free_m").as_number(), 1e-3);
  EXPECT_EQ(field(j, "odometry_chains").as_number(), 1);
  EXPECT_FALSE(j.contains("precision_between_robots"));  // one robot
  const CliRun none = run_cli(
      "posegraph --g2o ../shared/data/pose_graphs/pose3example-grid.txt "
      "--inject-outliers 6 --seed 3 --strategy none --json");
  ASSERT_EQ(none.code, 0) << none.err;
  EXPECT_LT(field(parse_json_line(none.out), "precision").as_number(), 1.0);
}

// Two robots driving side by side 5 m apart, keyed by GTSAM symbols ('a' << 56 + k, 'b' << 56 +
// k), joined by closures between them only: the graph reads as two odometry chains and PCM keeps
// the closures between the robots and rejects the injected wrong ones (which fall anywhere).
TEST(Cli, PosegraphMergesTwoRobots) {
  const long long a = 97LL << 56, b = 98LL << 56;
  std::ostringstream text;
  const std::string info = " 100 0 0 100 0 400\n";
  for (const long long robot : {a, b}) {
    for (long long k = 0; k + 1 < 40; ++k) {
      text << "EDGE_SE2 " << robot + k << " " << robot + k + 1 << " 1 0 0" << info;
    }
  }
  for (long long k = 0; k < 40; k += 3)
    text << "EDGE_SE2 " << a + k << " " << b + k << " 0 5 0" << info;
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("concord_two_robots_" + std::to_string(getpid()) + ".g2o"))
                               .string();
  std::ofstream(path) << text.str();
  const CliRun r = run_cli("posegraph --g2o " + path + " --inject-outliers 6 --seed 2 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  EXPECT_EQ(field(j, "odometry_chains").as_number(), 2);
  EXPECT_EQ(field(j, "loop_closures").as_number(), 14 + 6);
  EXPECT_EQ(field(j, "precision").as_number(), 1.0);
  EXPECT_EQ(field(j, "recall").as_number(), 1.0);
  // Wrong matches between the robots only, in consistent groups of 3 (perceptual aliasing): the
  // 14 correct ones outnumber any group.
  const CliRun grouped = run_cli("posegraph --g2o " + path +
                                 " --inject-outliers 6 --outliers-between-robots --outlier-mode "
                                 "grouped --group-size 3 --seed 4 --json");
  ASSERT_EQ(grouped.code, 0) << grouped.err;
  const io::Json g = parse_json_line(grouped.out);
  EXPECT_EQ(field(g, "precision").as_number(), 1.0);
  EXPECT_EQ(field(g, "recall").as_number(), 1.0);
  EXPECT_EQ(field(g, "precision_between_robots").as_number(), 1.0);
  EXPECT_EQ(field(g, "recall_between_robots").as_number(), 1.0);
  const CliRun one_robot = run_cli(
      "posegraph --g2o ../shared/data/pose_graphs/pose3example-grid.txt --inject-outliers 2 "
      "--outliers-between-robots");
  EXPECT_EQ(one_robot.code, 1);
  expect_one_line_error(one_robot, "outliers between odometry chains need a graph of several");
  const std::string svg_path = path + ".svg";
  const CliRun text_run = run_cli("posegraph --g2o " + path + " --plot " + svg_path);
  ASSERT_EQ(text_run.code, 0) << text_run.err;
  EXPECT_NE(text_run.out.find("2 odometry chains (robots)"), std::string::npos) << text_run.out;
  // One line per robot's trajectory, none from one robot's last pose to the other's first.
  const std::string svg = read_file(svg_path);
  const std::size_t group = svg.find("id=\"series-trajectory\"");
  ASSERT_NE(group, std::string::npos);
  EXPECT_EQ(count(svg.substr(group, svg.find("</g>", group) - group), "<polyline"), 2u);
  std::filesystem::remove(path);
  std::filesystem::remove(svg_path);
}

// w100 states sigma = 1 m / 1 rad per 1 m step: as read, PCM admits the wrong closures; the
// information calibrated from the closures (--information-scale auto) makes the default exact.
TEST(Cli, PosegraphCalibratesW100sInformation) {
  const std::string common =
      "posegraph --g2o ../shared/data/pose_graphs/w100.graph --inject-outliers 86 --seed 1 --json";
  const CliRun as_read = run_cli(common);
  ASSERT_EQ(as_read.code, 0) << as_read.err;
  EXPECT_NE(as_read.err.find("--information-scale auto"), std::string::npos) << as_read.err;
  EXPECT_LT(field(parse_json_line(as_read.out), "precision").as_number(), 0.9);
  const CliRun calibrated = run_cli(common + " --information-scale auto");
  ASSERT_EQ(calibrated.code, 0) << calibrated.err;
  const io::Json j = parse_json_line(calibrated.out);
  EXPECT_GT(field(j, "information_scale").as_number(), 100.0);
  EXPECT_EQ(field(j, "precision").as_number(), 1.0);
  EXPECT_GE(field(j, "recall").as_number(), 0.95);
  const CliRun bad = run_cli(common + " --information-scale -2");
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(
      bad.err.find("error: --information-scale: expected a positive number, 'auto' or 'blocks'"),
      std::string::npos)
      << bad.err;
}

// The three starts of pose3example-grid (its vertices, the odometry chain, the fewest-edges tree)
// differ, and least squares reaches the same optimum from each.
TEST(Cli, PosegraphInitialGuessesReachTheSameOptimum) {
  const std::string common =
      "posegraph --g2o ../shared/data/pose_graphs/pose3example-grid.txt --strategy none --json "
      "--initial-guess ";
  std::vector<double> initial_costs, final_costs;
  for (const std::string guess : {"file", "odometry", "spanning-tree"}) {
    const CliRun r = run_cli(common + guess);
    ASSERT_EQ(r.code, 0) << r.err;
    const io::Json j = parse_json_line(r.out);
    EXPECT_EQ(field(j, "initial_guess").as_string(), guess);
    initial_costs.push_back(field(j, "initial_cost").as_number());
    final_costs.push_back(field(j, "final_cost").as_number());
  }
  EXPECT_GT(std::abs(initial_costs[1] - initial_costs[0]), 1.0);
  EXPECT_GT(std::abs(initial_costs[2] - initial_costs[1]), 1.0);
  for (const double f : final_costs) EXPECT_NEAR(f, final_costs[0], 1e-4 * final_costs[0]);
  const CliRun bad = run_cli(common + "gps");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("{file,spanning-tree,odometry}"), std::string::npos) << bad.err;
}

// --plot: the graph as SVG, one group per layer; the kept, wrong-kept and rejected closure groups
// hold one line per closure as the JSON counts them (PCM alone keeps wrong ones on w100 as read).
TEST(Cli, PosegraphPlotsTheGraph) {
  const std::filesystem::path svg_path = std::filesystem::temp_directory_path() /
                                         ("concord_pg_plot_" + std::to_string(getpid()) + ".svg");
  const CliRun r = run_cli(
      "posegraph --g2o ../shared/data/pose_graphs/w100.graph --inject-outliers 86 --seed 1 "
      "--strategy pcm:loop:exact --json --plot " +
      svg_path.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  const std::size_t kept = field(j, "kept").as_array().size();
  const std::size_t closures = static_cast<std::size_t>(field(j, "loop_closures").as_number());
  const std::size_t wrong_kept = static_cast<std::size_t>(
      std::lround(static_cast<double>(kept) * (1.0 - field(j, "precision").as_number())));
  EXPECT_GT(wrong_kept, 0u);  // as read, PCM alone admits wrong closures on w100
  const std::string svg = read_file(svg_path);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(count(svg, "<g "), count(svg, "</g>"));
  auto lines_in = [&](const std::string& id) {
    const std::size_t begin = svg.find("id=\"" + id + "\"");
    if (begin == std::string::npos) return std::string::npos;
    return count(svg.substr(begin, svg.find("</g>", begin) - begin), "<polyline");
  };
  EXPECT_EQ(lines_in("series-trajectory"), 1u);
  EXPECT_EQ(lines_in("series-reference"), 1u);
  EXPECT_EQ(lines_in("closures-kept"), kept - wrong_kept);
  EXPECT_EQ(lines_in("closures-wrong-kept"), wrong_kept);
  EXPECT_EQ(lines_in("closures-rejected"), closures - kept);
  std::filesystem::remove(svg_path);
  const CliRun bad = run_cli(
      "posegraph --g2o ../shared/data/pose_graphs/w100.graph --plot /nonexistent/dir/x.svg");
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("/nonexistent/dir/x.svg"), std::string::npos) << bad.err;
}

// --threads changes how fast, not what: the output of the default strategy with the calibration
// and the closure audit is the same to the last digit for 1 and 2 threads, timings aside.
TEST(Cli, PosegraphOutputDoesNotDependOnTheThreadCount) {
  const std::string common =
      "posegraph --g2o ../shared/data/pose_graphs/w100.graph --inject-outliers 86 --seed 1 "
      "--information-scale auto --audit-closures --json --threads ";
  const std::regex timing("\"[a-z_]*seconds\":[-0-9.e+]*");
  std::vector<std::string> outputs;
  for (const char* threads : {"1", "2"}) {
    const CliRun r = run_cli(common + threads);
    ASSERT_EQ(r.code, 0) << r.err;
    outputs.push_back(std::regex_replace(r.out, timing, "\"seconds\":_"));
  }
  EXPECT_NE(outputs[0].find("\"audit_candidates\""), std::string::npos);  // the audit ran
  EXPECT_EQ(outputs[0].find("seconds\":0"), std::string::npos);           // every timing masked
  EXPECT_EQ(outputs[0], outputs[1]);
}

// The per-block calibration on w100 (a file whose stated information is off in scale and shape):
// the JSON reports the four factors, and the default strategy is exact in precision.
TEST(Cli, PosegraphCalibratesPerBlock) {
  const CliRun r = run_cli(
      "posegraph --g2o ../shared/data/pose_graphs/w100.graph --inject-outliers 86 --seed 1 "
      "--information-scale blocks --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  const io::Json& b = field(j, "information_blocks");
  EXPECT_TRUE(field(b, "converged").as_bool());
  for (const char* name :
       {"odometry_translation", "odometry_rotation", "closure_translation", "closure_rotation"}) {
    EXPECT_GT(field(b, name).as_number(), 10.0) << name;  // w100 states ~1000x too little
  }
  EXPECT_EQ(field(b, "log_error").as_array().size(), 4u);
  EXPECT_EQ(field(j, "precision").as_number(), 1.0);
  EXPECT_GE(field(j, "recall").as_number(), 0.95);
}

TEST(Cli, PosegraphErrorsNameTheProblem) {
  const std::filesystem::path bad = std::filesystem::temp_directory_path() /
                                    ("concord_pg_bad_" + std::to_string(getpid()) + ".g2o");
  std::ofstream(bad) << "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0\n";
  CliRun r = run_cli("posegraph --g2o " + bad.string());
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "line 3: EDGE_SE2 needs 11 numbers, got 7");
  r = run_cli(
      "posegraph --g2o ../shared/data/pose_graphs/noisyToyGraph.txt --strategy "
      "pcm:euclidean:exact");
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "valid: loop");
  std::filesystem::remove(bad);
}

// TEASER++'s benchmark_4 (bunny, scale ~1.9, 50% outliers): scale, rotation and the 25 exact
// inliers, checked against the folder's reference files read here independently.
TEST(Cli, MatchTeaserBenchmarkWithScale) {
  const std::string dir = "../shared/data/bunny_registration/test/benchmark/data/benchmark_4";
  const CliRun r = run_cli("match --teaser-benchmark " + dir + " --estimate-scale --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  double s_ref = 0.0;
  std::ifstream(dir + "/s_ref.csv") >> s_ref;
  EXPECT_NEAR(field(j, "scale").as_number(), s_ref, 1e-6);
  EXPECT_LT(field(j, "rotation_error_deg").as_number(), 1e-3);
  EXPECT_EQ(field(j, "inliers").as_array().size(), 25u);
  EXPECT_EQ(field(j, "inlier_precision").as_number(), 1.0);
  // The top-left block is the pure rotation (DESIGN.md §6), the scale is separate.
  const io::Json::Array& m = field(j, "T_target_source").as_array();
  ASSERT_EQ(m.size(), 16u);
  Eigen::Matrix3d rot;
  for (int k = 0; k < 9; ++k)
    rot(k / 3, k % 3) = m[static_cast<std::size_t>(4 * (k / 3) + k % 3)].as_number();
  EXPECT_NEAR((rot.transpose() * rot - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
  EXPECT_EQ(field(j, "covariance").as_array().size(), 49u);
}

// A hand-built problem: the 8 corners of a 2 m cube rotated 90 degrees about z and shifted by
// (1, 2, 3), plus 3 gross outliers; exact answer known analytically.
TEST(Cli, MatchCorrespondenceFileWithGroundTruth) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("concord_match_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "pairs.txt");
    f << "# xs ys zs xt yt zt\n";
    for (int k = 0; k < 8; ++k) {
      const double x = (k & 1) ? 1 : -1, y = (k & 2) ? 1 : -1, z = (k & 4) ? 1 : -1;
      f << x << " " << y << " " << z << " " << (-y + 1) << " " << (x + 2) << " " << (z + 3) << "\n";
    }
    f << "0 0 0 9 9 9\n0.5 0.5 0 -7 3 1\n-0.5 0.2 0.1 4 -4 4\n";
    std::ofstream(dir / "gt.txt") << "0 -1 0 1\n1 0 0 2\n0 0 1 3\n0 0 0 1\n";
  }
  const CliRun r = run_cli("match --correspondences " + (dir / "pairs.txt").string() + " --gt " +
                           (dir / "gt.txt").string() + " --noise-bound 0.01 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  const io::Json::Array& inliers = field(j, "inliers").as_array();
  ASSERT_EQ(inliers.size(), 8u);
  for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(inliers[k].as_number(), static_cast<double>(k));
  const io::Json::Array& m = field(j, "T_target_source").as_array();
  const double expected[16] = {0, -1, 0, 1, 1, 0, 0, 2, 0, 0, 1, 3, 0, 0, 0, 1};
  for (int k = 0; k < 16; ++k)
    EXPECT_NEAR(m[static_cast<std::size_t>(k)].as_number(), expected[k], 1e-9) << k;
  EXPECT_LT(field(j, "rotation_error_deg").as_number(), 1e-6);
  EXPECT_FALSE(j.contains("scale"));
  // Every strategy form runs on it; RANSAC is seeded.
  for (const char* strategy :
       {"ransac", "gnc:tls", "pcm:euclidean:greedy", "pcm:euclidean:kcore+mest:tukey"}) {
    const CliRun s = run_cli("match --correspondences " + (dir / "pairs.txt").string() +
                             " --noise-bound 0.01 --strategy " + strategy + " --json");
    ASSERT_EQ(s.code, 0) << strategy << ": " << s.err;
    EXPECT_EQ(field(parse_json_line(s.out), "inliers").as_array().size(), 8u) << strategy;
  }
  std::filesystem::remove_all(dir);
}

TEST(Cli, MatchErrorsNameTheProblem) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("concord_match_err_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  CliRun r = run_cli("match --json");
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "exactly one input");
  std::ofstream(dir / "bad.txt") << "0 0 0 1 1 1\n0 0 0 1 1\n";
  r = run_cli("match --correspondences " + (dir / "bad.txt").string());
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "bad.txt: line 2: 5 numbers");
  std::ofstream(dir / "few.txt") << "0 0 0 1 1 1\n1 0 0 2 1 1\n";
  r = run_cli("match --correspondences " + (dir / "few.txt").string() + " --noise-bound 0.1");
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "needs >= 3 correspondences");
  r = run_cli("match --correspondences " + (dir / "few.txt").string() + " --strategy pcm:x");
  EXPECT_EQ(r.code, 1);
  expect_one_line_error(r, "ransac[:<max_iterations>]");
  // No noise bound: a guessed one with a warning on stderr, and still a result.
  std::ofstream(dir / "ok.txt") << "0 0 0 0 0 0\n1 0 0 1 0 0\n0 1 0 0 1 0\n0 0 1 0 0 1\n";
  r = run_cli("match --correspondences " + (dir / "ok.txt").string() + " --json");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: no --noise-bound"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

TEST(Cli, BenchMatchReportsSuccessRates) {
  const CliRun r = run_cli(
      "bench-match --n 200 --trials 2 --outlier-ratios 0.5,0.9 --noise 0.002 "
      "--strategies pcm:euclidean:exact+gnc:tls,none,oracle --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Json j = parse_json_line(r.out);
  const io::Json::Array& rows = field(j, "rows").as_array();
  ASSERT_EQ(rows.size(), 6u);
  for (const io::Json& row : rows) {
    const std::string strategy = field(row, "strategy").as_string();
    const double rate = field(row, "success_rate").as_number();
    if (strategy == "none") {
      EXPECT_LT(rate, 1.0) << "least squares on 50-90% outliers";
    } else {
      EXPECT_EQ(rate, 1.0) << strategy << " at " << field(row, "outlier_ratio").as_number();
    }
  }
}

// The thin front end (src/cli/main.cpp) runs `clique` and `--version` by itself and loads the
// full command line (libconcord_cli.so) for the rest: a copy of the executable alone still solves
// cliques, and any other command then fails with an error naming where it looked.
TEST(Cli, CliqueRunsWithoutTheFullCommandLineModule) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("concord_thin_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path alone = dir / "concord";
  std::filesystem::copy_file(CONCORD_CLI, alone, std::filesystem::copy_options::overwrite_existing);
  const CliRun clique = run_cli(
      "clique --dimacs " + test::shared_data("dimacs/hamming6-4.clq") + " --json", alone.string());
  EXPECT_EQ(clique.code, 0) << clique.err;
  EXPECT_EQ(field(parse_json_line(clique.out), "omega").as_number(), 4.0);
  const CliRun version = run_cli("--version", alone.string());
  EXPECT_EQ(version.code, 0);
  const CliRun info = run_cli("info", alone.string());
  EXPECT_NE(info.code, 0);
  EXPECT_NE(info.err.find("libconcord_cli.so"), std::string::npos) << info.err;
  EXPECT_NE(info.err.find(dir.string()), std::string::npos) << info.err;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace concord
