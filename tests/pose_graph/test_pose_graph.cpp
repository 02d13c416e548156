// Pose graphs: file formats, SE(3) maps, the optimiser against known optima, the PCM loop
// invariant's calibration, outlier injection and loop-closure rejection.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "concord/core/random.h"
#include "concord/geometry/se3.h"
#include "concord/io/g2o.h"
#include "concord/pose_graph/calibration.h"
#include "concord/pose_graph/leave_one_out.h"
#include "concord/pose_graph/loop_invariant.h"
#include "concord/pose_graph/optimizer.h"
#include "concord/pose_graph/outliers.h"
#include "concord/pose_graph/pose_graph.h"
#include "concord/pose_graph/solve.h"

namespace concord::pose_graph {
namespace {

const std::string kData = "../shared/data/pose_graphs/";

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "/concord_pg_" + name;
}

// A seeded 3D (or planar) trajectory with odometry and loop closures whose noise matches the
// stated information exactly (right perturbations), and the true poses.
struct Synthetic {
  io::PoseGraphData data;
  std::vector<Eigen::Isometry3d> truth;
};
// The closures' noise is sigma_t / sigma_r too unless closure_sigma_t / closure_sigma_r (> 0) say
// otherwise; the stated information is the odometry's for every edge. Closures join random pose
// pairs, or with `revisit` the trajectory's second half drives the first half again (within
// 0.3 m / 0.05 rad) and each closure joins a pose of the first half to one of its neighbours on
// the second pass, as a robot's loop closures do.
Synthetic make_synthetic(int n, int closures, bool planar, std::uint64_t seed,
                         double sigma_t = 0.05, double sigma_r = 0.01, double closure_sigma_t = 0.0,
                         double closure_sigma_r = 0.0, bool revisit = false) {
  Rng rng(seed);
  Synthetic s;
  s.data.dimension = planar ? 2 : 3;
  s.truth.assign(static_cast<std::size_t>(n), Eigen::Isometry3d::Identity());
  auto step = [&]() {
    geometry::Vector6d xi;
    xi << 1.0, 0.2 * rng.normal(), planar ? 0.0 : 0.1 * rng.normal(),
        planar ? 0.0 : 0.05 * rng.normal(), planar ? 0.0 : 0.05 * rng.normal(), 0.3 * rng.normal();
    return geometry::se3_exp(xi);
  };
  const int half = n / 2;
  for (int k = 1; k < n; ++k) {
    if (revisit && k >= half) {
      geometry::Vector6d offset = geometry::Vector6d::Zero();
      offset[1] = 0.3 * rng.normal();
      offset[5] = 0.05 * rng.normal();
      s.truth[static_cast<std::size_t>(k)] =
          s.truth[static_cast<std::size_t>(k - half)] * geometry::se3_exp(offset);
    } else {
      s.truth[static_cast<std::size_t>(k)] = s.truth[static_cast<std::size_t>(k - 1)] * step();
    }
  }
  io::Matrix6d info = io::Matrix6d::Zero();
  info.diagonal() << 1 / (sigma_t * sigma_t), 1 / (sigma_t * sigma_t), 1 / (sigma_t * sigma_t),
      1 / (sigma_r * sigma_r), 1 / (sigma_r * sigma_r), 1 / (sigma_r * sigma_r);
  if (planar) {
    for (const int k : {2, 3, 4}) info(k, k) = 0.0;
  }
  auto noisy = [&](const Eigen::Isometry3d& t, bool closure) {
    const double st = closure && closure_sigma_t > 0.0 ? closure_sigma_t : sigma_t;
    const double sr = closure && closure_sigma_r > 0.0 ? closure_sigma_r : sigma_r;
    geometry::Vector6d xi = geometry::Vector6d::Zero();
    for (int a = 0; a < 3; ++a) xi[a] = st * rng.normal();
    for (int a = 3; a < 6; ++a) xi[a] = sr * rng.normal();
    if (planar) xi[2] = xi[3] = xi[4] = 0.0;
    return t * geometry::se3_exp(xi);
  };
  auto add = [&](int i, int j) {
    io::PoseGraphEdge e;
    e.from = i;
    e.to = j;
    e.measurement =
        noisy(s.truth[static_cast<std::size_t>(i)].inverse() * s.truth[static_cast<std::size_t>(j)],
              std::abs(i - j) > 1);
    e.information = info;
    s.data.edges.push_back(e);
  };
  for (int k = 0; k + 1 < n; ++k) add(k, k + 1);
  for (int c = 0; c < closures;) {
    int i = 0, j = 0;
    if (revisit) {
      i = static_cast<int>(rng.below(static_cast<std::uint64_t>(half)));
      j = std::clamp(i + half + static_cast<int>(rng.below(3)) - 1, half, n - 1);
    } else {
      i = static_cast<int>(rng.below(static_cast<std::uint64_t>(n)));
      j = static_cast<int>(rng.below(static_cast<std::uint64_t>(n)));
    }
    if (std::abs(i - j) <= 1) continue;
    add(i, j);
    ++c;
  }
  return s;
}

// The CLI's default strategy on `g`; `correct` counts the kept closures that were not injected.
struct DefaultSolve {
  Solution solution;
  std::size_t correct = 0;
};
Result<DefaultSolve> solve_with_default(const PoseGraph& g, const std::vector<bool>& injected) {
  SolveParams params;
  params.strategy = *RejectionStrategy::parse("pcm:loop:exact+mest:cauchy");
  Result<Solution> r = solve_pose_graph(g, params);
  if (!r.ok()) return r.status();
  DefaultSolve out{std::move(*r), 0};
  for (const std::size_t c : out.solution.kept) out.correct += !injected[c];
  return out;
}

double rmse(const std::vector<Eigen::Isometry3d>& a, const std::vector<Eigen::Isometry3d>& b) {
  double sum = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k)
    sum += (a[k].translation() - b[k].translation()).squaredNorm();
  return std::sqrt(sum / static_cast<double>(a.size()));
}

TEST(Se3, ExpLogAndAdjoint) {
  Rng rng(1);
  for (int k = 0; k < 100; ++k) {
    geometry::Vector6d xi, eta;
    for (int a = 0; a < 6; ++a) {
      xi[a] = rng.uniform(-2, 2);
      eta[a] = rng.uniform(-0.5, 0.5);
    }
    const Eigen::Isometry3d t = geometry::se3_exp(xi);
    EXPECT_LT((geometry::se3_log(t) - xi).norm(), 1e-9) << k;
    // T exp(eta) T^-1 = exp(Ad_T eta).
    const Eigen::Isometry3d lhs = t * geometry::se3_exp(eta) * t.inverse();
    const Eigen::Isometry3d rhs = geometry::se3_exp(geometry::se3_adjoint(t) * eta);
    EXPECT_LT((lhs.matrix() - rhs.matrix()).norm(), 1e-9) << k;
  }
  EXPECT_LT(geometry::se3_log(Eigen::Isometry3d::Identity()).norm(), 1e-15);
}

TEST(G2o, ReadsEverySharedPoseGraph) {
  struct Case {
    const char* file;
    int dimension;
    std::size_t vertices, edges;
  };
  for (const Case& c :
       {Case{"w100.graph", 2, 100, 300}, Case{"w20000.txt", 2, 0, 26831},
        Case{"sphere2500.txt", 3, 0, 4949}, Case{"sphere_smallnoise.graph", 3, 2200, 8647},
        Case{"pose3example.txt", 3, 5, 6}, Case{"noisyToyGraph.txt", 2, 4, 5},
        Case{"pose2example.txt", 2, 11, 12}, Case{"toyExample.g2o", 3, 5, 6},
        Case{"Klaus3.g2o", 3, 3, 3}, Case{"pose3example-offdiagonal.txt", 3, 2, 1}}) {
    const Result<io::PoseGraphData> g = io::read_pose_graph(kData + c.file);
    ASSERT_TRUE(g.ok()) << c.file << ": " << g.status().to_string();
    EXPECT_EQ(g->dimension, c.dimension) << c.file;
    EXPECT_EQ(g->vertices.size(), c.vertices) << c.file;
    EXPECT_EQ(g->edges.size(), c.edges) << c.file;
  }
  // Quirks are handled and reported.
  const io::PoseGraphData w100 = *io::read_pose_graph(kData + "w100.graph");
  EXPECT_EQ(w100.skipped_lines, 40u);  // EQUIV
  const io::PoseGraphData w20000 = *io::read_pose_graph(kData + "w20000.txt");
  ASSERT_FALSE(w20000.warnings.empty());
  EXPECT_NE(w20000.warnings[0].find("g2o order"), std::string::npos);
  EXPECT_DOUBLE_EQ(w20000.edges[0].information(5, 5), 5.0);
  const io::PoseGraphData small = *io::read_pose_graph(kData + "sphere_smallnoise.graph");
  EXPECT_EQ(small.edges[0].information, io::Matrix6d::Identity());
  // sphere2500 stores square-root information: squared on request.
  const io::PoseGraphData sqrt = *io::read_pose_graph(kData + "sphere2500.txt", {true});
  EXPECT_DOUBLE_EQ(sqrt.edges[0].information(0, 0), 100.0);
  EXPECT_DOUBLE_EQ(sqrt.edges[0].information(5, 5), 625.0);
}

TEST(G2o, QuaternionInformationIsConverted) {
  // g2o's SE3 information is over the quaternion vector part (half the rotation vector).
  const std::string path = temp_path("quat.g2o");
  std::ofstream(path)
      << "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
         "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 4 0 0 0 0 0 4 0 0 0 0 4 0 0 0 400 0 0 400 0 400\n";
  const io::PoseGraphData g = *io::read_pose_graph(path);
  EXPECT_DOUBLE_EQ(g.edges[0].information(0, 0), 4.0);
  EXPECT_DOUBLE_EQ(g.edges[0].information(3, 3), 100.0);
  // Written back in g2o's convention and read again: the same graph.
  const std::string out = temp_path("quat_out.g2o");
  ASSERT_TRUE(io::write_g2o(g, out).ok());
  const io::PoseGraphData again = *io::read_pose_graph(out);
  EXPECT_TRUE(again.edges[0].information.isApprox(g.edges[0].information, 1e-12));
  EXPECT_TRUE(again.vertices.at(1).isApprox(g.vertices.at(1), 1e-12));
}

TEST(G2o, ErrorsNameTheLine) {
  struct Case {
    const char* text;
    const char* expected;
  };
  for (const Case& c :
       {Case{"VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0\n", "line 2: VERTEX_SE2 needs 4 numbers, got 3"},
        Case{"VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 x\n", "line 2: 'x' is not a number"},
        Case{"VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 -1 0 1\n",
             "line 3: information matrix is not positive definite"},
        Case{"VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 7 1 0 0 1 0 0 1 0 1\n",
             "vertex 7, which has no VERTEX line"},
        Case{"VERTEX_SE2 0 0 0 0\nVERTEX3 1 0 0 0 0 0 0\n", "mixes 2D and 3D"},
        Case{"EDGE_SE2 0 0 1 0 0 1 0 0 1 0 1\n", "from a vertex to itself"},
        Case{"VERTEX_SE2 0 nan 0 0\n", "not finite"}, Case{"# nothing\n", "no pose vertices"},
        Case{"VERTEX_SE2 2.5 0 0 0\n", "line 1: id '2.5' is not an integer"},
        Case{"VERTEX_SE2 99999999999999999999 0 0 0\n",
             "line 1: id '99999999999999999999' is beyond 64-bit integers"}}) {
    const std::string path = temp_path("bad.g2o");
    std::ofstream(path) << c.text;
    const Result<io::PoseGraphData> g = io::read_pose_graph(path);
    ASSERT_FALSE(g.ok()) << c.text;
    EXPECT_NE(g.status().message().find(c.expected), std::string::npos) << g.status().message();
  }
  EXPECT_EQ(io::read_pose_graph("/nonexistent.g2o").status().code(), StatusCode::kIoError);
}

// Multi-robot graphs key poses by GTSAM symbols (the robot's letter in the top byte): ids beyond
// a double's 53 bits, read exactly, each robot's consecutive keys its odometry. As doubles, 'a'0
// and 'a'1 would be one vertex.
TEST(G2o, ReadsSymbolKeysExactly) {
  const long long a = 97LL << 56, b = 98LL << 56;  // 'a' << 56, 'b' << 56
  std::ostringstream text;
  const std::string info = " 1 0 0 1 0 1";
  for (const long long robot : {a, b}) {
    for (long long k = 0; k < 3; ++k) text << "VERTEX_SE2 " << robot + k << " " << k << " 0 0\n";
    for (long long k = 0; k < 2; ++k) {
      text << "EDGE_SE2 " << robot + k << " " << robot + k + 1 << " 1 0 0" << info << "\n";
    }
  }
  text << "EDGE_SE2 " << a + 2 << " " << b << " -2 0 0" << info << "\n";  // between the robots
  text << "EDGE_SE2 3.0 4e0 1 0 0" << info << "\nVERTEX_SE2 3 0 0 0\nVERTEX_SE2 4 1 0 0\n";
  const std::string path = temp_path("symbols.g2o");
  std::ofstream(path) << text.str();
  const Result<io::PoseGraphData> data = io::read_pose_graph(path);
  ASSERT_TRUE(data.ok()) << data.status().message();
  ASSERT_EQ(data->vertices.size(), 8u);
  EXPECT_EQ(data->vertices.begin()->first, 3);
  EXPECT_EQ(data->vertices.rbegin()->first, b + 2);
  EXPECT_TRUE(data->vertices.count(a + 1));
  ASSERT_EQ(data->edges.size(), 6u);
  EXPECT_EQ(data->edges[4].from, a + 2);
  EXPECT_EQ(data->edges[4].to, b);
  EXPECT_EQ(data->edges[5].from, 3);  // "3.0" and "4e0": whole numbers
  EXPECT_EQ(data->edges[5].to, 4);
  const Result<PoseGraph> g = make_pose_graph(*data);
  ASSERT_FALSE(g.ok());  // poses 3 and 4 are not joined to the robots
  io::PoseGraphData joined = *data;
  joined.edges.pop_back();
  joined.vertices.erase(3);
  joined.vertices.erase(4);
  const Result<PoseGraph> robots = make_pose_graph(joined);
  ASSERT_TRUE(robots.ok()) << robots.status().message();
  EXPECT_EQ(robots->num_poses(), 6u);
  EXPECT_EQ(robots->loop_closures, (std::vector<std::size_t>{4}));  // the inter-robot edge

  // Written back with the same keys.
  const std::string written = temp_path("symbols_out.g2o");
  ASSERT_TRUE(io::write_g2o(joined, written).ok());
  const Result<io::PoseGraphData> again = io::read_pose_graph(written);
  ASSERT_TRUE(again.ok()) << again.status().message();
  EXPECT_EQ(again->vertices.rbegin()->first, b + 2);
  EXPECT_EQ(again->edges[4].to, b);
}

TEST(PoseGraph, EdgeOnlyFilesStartFromComposedOdometry) {
  const io::PoseGraphData data = *io::read_pose_graph(kData + "sphere2500.txt");
  const Result<PoseGraph> g = make_pose_graph(data);
  ASSERT_TRUE(g.ok()) << g.status().to_string();
  EXPECT_EQ(g->num_poses(), 2500u);
  EXPECT_EQ(g->loop_closures.size(), 2450u);
  // Pose 1 = pose 0 composed with the first edge's measurement.
  EXPECT_TRUE(g->initial[1].isApprox(data.edges[0].measurement, 1e-12));
}

// The two spanning trees on hand-built graphs whose closures disagree with the odometry, so each
// pose's guess shows which edges it was composed along.
TEST(PoseGraph, InitialGuessesComposeAlongTheChosenTree) {
  auto step = [](double x, double yaw) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(x, 0.0, 0.0);
    t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return t;
  };
  auto edge = [](long long from, long long to, const Eigen::Isometry3d& m) {
    io::PoseGraphEdge e;
    e.from = from;
    e.to = to;
    e.measurement = m;
    return e;
  };
  // Chain 0-1-2-3-4 of 1 m / 0.1 rad steps plus a closure 0 -> 3 that says 5 m straight ahead,
  // and (stored backwards) 4 -> 1.
  io::PoseGraphData data;
  for (int k = 0; k < 4; ++k) data.edges.push_back(edge(k, k + 1, step(1.0, 0.1)));
  data.edges.push_back(edge(0, 3, step(5.0, 0.0)));
  data.edges.push_back(edge(4, 1, step(-2.0, 0.0)));
  PoseGraph g = *make_pose_graph(data);
  const Result<std::vector<Eigen::Isometry3d>> odometry =
      compose_along_tree(g, GuessTree::kOdometryFirst);
  const Result<std::vector<Eigen::Isometry3d>> fewest =
      compose_along_tree(g, GuessTree::kFewestEdges);
  ASSERT_TRUE(odometry.ok() && fewest.ok());
  Eigen::Isometry3d chain = Eigen::Isometry3d::Identity();
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_TRUE((*odometry)[k].isApprox(chain, 1e-12)) << k;
    chain = chain * step(1.0, 0.1);
  }
  // Fewest edges, breadth-first from 0 (odometry explored first at each pose): 1 by odometry, 3
  // through the closure, then from 1: 2 by odometry and 4 back through the closure 4 -> 1.
  EXPECT_TRUE((*fewest)[3].isApprox(step(5.0, 0.0), 1e-12));
  EXPECT_TRUE((*fewest)[4].isApprox(step(1.0, 0.1) * step(-2.0, 0.0).inverse(), 1e-12));
  EXPECT_TRUE((*fewest)[2].isApprox(step(1.0, 0.1) * step(1.0, 0.1), 1e-12));
  // The file without vertices starts from the fewest-edges tree.
  for (std::size_t k = 0; k < 5; ++k) EXPECT_TRUE(g.initial[k].isApprox((*fewest)[k], 1e-12));

  // A broken chain (0-1-2, 3-4-5) is bridged by the fewest closures: 5 -> 1 (stored backwards)
  // is the only bridge; the closure 0 -> 2 inside the first part stays unused.
  io::PoseGraphData broken;
  broken.edges = {edge(0, 1, step(1.0, 0.1)), edge(1, 2, step(1.0, 0.1)),
                  edge(3, 4, step(1.0, 0.1)), edge(4, 5, step(1.0, 0.1)),
                  edge(0, 2, step(7.0, 0.0)), edge(5, 1, step(0.0, 0.5))};
  g = *make_pose_graph(broken);
  const std::vector<Eigen::Isometry3d> bridged = *compose_along_tree(g, GuessTree::kOdometryFirst);
  EXPECT_TRUE(bridged[2].isApprox(step(1.0, 0.1) * step(1.0, 0.1), 1e-12));
  const Eigen::Isometry3d five = step(1.0, 0.1) * step(0.0, 0.5).inverse();
  EXPECT_TRUE(bridged[5].isApprox(five, 1e-12));
  EXPECT_TRUE(bridged[3].isApprox(five * (step(1.0, 0.1) * step(1.0, 0.1)).inverse(), 1e-12));

  // Disconnected: the error names a pose without a path.
  g.edges.pop_back();
  const Result<std::vector<Eigen::Isometry3d>> split =
      compose_along_tree(g, GuessTree::kOdometryFirst);
  ASSERT_FALSE(split.ok());
  EXPECT_NE(split.status().message().find("id 3"), std::string::npos) << split.status().message();
}

TEST(PoseGraph, DisconnectedGraphsAreRejected) {
  const std::string path = temp_path("split.g2o");
  std::ofstream(path) << "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 5 6 1 0 0 1 0 0 1 0 1\n";
  const Result<PoseGraph> g = make_pose_graph(*io::read_pose_graph(path));
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.status().message().find("disconnected"), std::string::npos) << g.status().message();
}

TEST(Optimizer, RecoversNoiseFreeGraphsFromAPerturbedStart) {
  for (const bool planar : {true, false}) {
    Synthetic s = make_synthetic(60, 20, planar, 3, 1e-12, 1e-12);
    // Noise-free measurements (tiny sigma keeps the information finite), then a perturbed start.
    for (io::PoseGraphEdge& e : s.data.edges) {
      e.measurement = s.truth[static_cast<std::size_t>(e.from)].inverse() *
                      s.truth[static_cast<std::size_t>(e.to)];
      e.information = planar
                          ? io::Matrix6d(Eigen::Matrix<double, 6, 1>(1, 1, 0, 0, 0, 1).asDiagonal())
                          : io::Matrix6d::Identity();
    }
    PoseGraph g = *make_pose_graph(s.data);
    Rng rng(2);
    for (std::size_t k = 1; k < g.initial.size(); ++k) {
      geometry::Vector6d xi = geometry::Vector6d::Zero();
      xi[0] = 0.3 * rng.normal();
      xi[1] = 0.3 * rng.normal();
      xi[5] = 0.05 * rng.normal();
      g.initial[k] = g.initial[k] * geometry::se3_exp(xi);
    }
    const Result<OptimizeResult> r = optimize(g, g.initial, {}, {});
    ASSERT_TRUE(r.ok()) << r.status().to_string();
    EXPECT_LT(rmse(r->poses, s.truth), 1e-6) << (planar ? "2D" : "3D");
    EXPECT_EQ(r->linear_solver, "SPARSE_NORMAL_CHOLESKY");
    EXPECT_EQ(r->sparse_library, "SUITE_SPARSE");
    EXPECT_LT(r->final_cost, 1e-12);
  }
}

TEST(Optimizer, MatchesGtsamsOptimumOfTheNoisyToyGraph) {
  // GTSAM's optimizedNoisyToyGraph.txt is the optimum of noisyToyGraph.txt under GTSAM's Pose2
  // error (SE(2) log); concord uses g2o's error (translation of Z^-1 T_i^-1 T_j), so the optima
  // agree to first order only (residuals here are ~0.1 rad): within 5 mm and 2 mrad, and
  // concord's is the lower cost under its own error.
  const PoseGraph g = *make_pose_graph(*io::read_pose_graph(kData + "noisyToyGraph.txt"));
  const io::PoseGraphData reference = *io::read_pose_graph(kData + "optimizedNoisyToyGraph.txt");
  const Result<OptimizeResult> r = optimize(g, g.initial, {}, {});
  ASSERT_TRUE(r.ok());
  for (std::size_t k = 0; k < g.num_poses(); ++k) {
    const Eigen::Isometry3d& ref = reference.vertices.at(g.ids[k]);
    EXPECT_LT((r->poses[k].translation() - ref.translation()).norm(), 5e-3) << k;
    EXPECT_LT(geometry::rotation_distance(r->poses[k].linear(), ref.linear()), 2e-3) << k;
  }
  std::vector<Eigen::Isometry3d> gtsam(g.num_poses());
  for (std::size_t k = 0; k < g.num_poses(); ++k) gtsam[k] = reference.vertices.at(g.ids[k]);
  double ours = 0.0, theirs = 0.0;
  for (const double e : edge_errors(g, r->poses)) ours += e;
  for (const double e : edge_errors(g, gtsam)) theirs += e;
  EXPECT_LT(ours, theirs);
  EXPECT_NEAR(0.5 * ours, r->final_cost, 1e-9);
}

TEST(LoopInvariant, ScoresOfCorrectClosuresFollowChiSquare) {
  // Correct closures whose two odometry chains do not overlap: the loop error's propagated
  // covariance is then exact to first order, so scores follow chi^2(d): mean d. Pairs whose
  // chains overlap share noise the invariant ignores (conservative: smaller scores). 99.9% of
  // all pairs pass the default threshold.
  for (const bool planar : {true, false}) {
    const Synthetic s = make_synthetic(200, 80, planar, 5);
    const PoseGraph g = *make_pose_graph(s.data);
    const int dof = planar ? 3 : 6;
    const LoopClosureInvariant inv = *LoopClosureInvariant::create(g, chi2_999(dof));
    double disjoint_sum = 0.0;
    std::size_t disjoint = 0, pairs = 0, passed = 0;
    for (std::size_t a = 0; a < inv.size(); ++a) {
      for (std::size_t b = a + 1; b < inv.size(); ++b) {
        const PoseGraph::Edge& ea = g.edges[g.loop_closures[a]];
        const PoseGraph::Edge& eb = g.edges[g.loop_closures[b]];
        const double score = inv.score(a, b);
        ++pairs;
        passed += inv.consistent(a, b);
        // Chains [j_a, j_b] and [i_b, i_a] (as index intervals) disjoint?
        const std::size_t lo1 = std::min(ea.to, eb.to), hi1 = std::max(ea.to, eb.to);
        const std::size_t lo2 = std::min(eb.from, ea.from), hi2 = std::max(eb.from, ea.from);
        if (hi1 < lo2 || hi2 < lo1) {
          disjoint_sum += score;
          ++disjoint;
        }
      }
    }
    ASSERT_GT(disjoint, 200u);
    const double mean = disjoint_sum / static_cast<double>(disjoint);
    EXPECT_NEAR(mean, dof, 0.25 * dof) << dof << "-dof, " << disjoint << " disjoint pairs";
    EXPECT_GT(static_cast<double>(passed) / static_cast<double>(pairs), 0.995) << dof;
  }
}

// A closure against the odometry alone: one chain, no overlap, so the score is chi^2(d) to first
// order (mean d) for correct closures.
TEST(LoopInvariant, ClosureScoresFollowChiSquare) {
  for (const bool planar : {true, false}) {
    const Synthetic s = make_synthetic(200, 300, planar, 6);
    const PoseGraph g = *make_pose_graph(s.data);
    const int dof = planar ? 3 : 6;
    const LoopClosureInvariant inv = *LoopClosureInvariant::create(g, chi2_999(dof));
    double sum = 0.0;
    for (std::size_t c = 0; c < inv.size(); ++c) sum += inv.closure_score(c);
    EXPECT_NEAR(sum / static_cast<double>(inv.size()), dof, 0.2 * dof) << dof;
  }
}

// The information scale is recovered from the data when the file understates it 10^4x (sigma
// stated 100x too wide, as w100's 1 m per 1 m step), with wrong closures, and stays near 1 when the
// file is right; applied, it turns PCM's admit-everything test back into a working one.
TEST(Calibration, RecoversAGlobalInformationFactor) {
  for (const bool planar : {true, false}) {
    const Synthetic s = make_synthetic(200, 80, planar, 8);
    const PoseGraph right = *make_pose_graph(s.data);
    const Result<InformationScale> near_one = estimate_information_scale(right);
    ASSERT_TRUE(near_one.ok()) << near_one.status().to_string();
    EXPECT_GT(near_one->scale, 0.5);
    EXPECT_LT(near_one->scale, 4.0);
    PoseGraph loose = right;
    scale_information(loose, 1e-4);
    OutlierParams p;
    p.count = 34;  // 30% of the closures
    p.seed = 3;
    const std::vector<bool> injected = *inject_outliers(loose, p, &s.truth);
    const Result<InformationScale> k = estimate_information_scale(loose);
    ASSERT_TRUE(k.ok());
    EXPECT_GT(k->scale, 0.5e4) << (planar ? "2D" : "3D");
    EXPECT_LT(k->scale, 4e4) << (planar ? "2D" : "3D");
    EXPECT_NEAR(k->inlier_share, 80.0 / 114.0, 0.1);
    SolveParams params;
    params.strategy = *RejectionStrategy::parse("pcm:loop:exact");
    auto precision_recall = [&](const PoseGraph& g) {
      const Solution r = *solve_pose_graph(g, params);
      std::size_t true_kept = 0;
      for (const std::size_t c : r.kept) true_kept += !injected[c];
      return std::pair{static_cast<double>(true_kept) / static_cast<double>(r.kept.size()),
                       static_cast<double>(true_kept) / 80.0};
    };
    PoseGraph calibrated = loose;
    scale_information(calibrated, k->scale);
    const auto [precision, recall] = precision_recall(calibrated);
    EXPECT_EQ(precision, 1.0) << (planar ? "2D" : "3D");
    EXPECT_GE(recall, 0.95) << (planar ? "2D" : "3D");
    EXPECT_LT(precision_recall(loose).first, 1.0)
        << "uncalibrated control, " << (planar ? "2D" : "3D");
  }
  const Synthetic tiny = make_synthetic(30, 4, true, 1);
  EXPECT_EQ(estimate_information_scale(*make_pose_graph(tiny.data)).status().code(),
            StatusCode::kTooFewCorrespondences);
}

// Per-block calibration against the generator's noise on a trajectory driven twice, closures
// between the passes (each closure's neighbours a step away, as a robot's): the odometry at
// sigma 0.05 m / 0.01 rad (stated), the closures at 0.1 m / 0.005 rad, every information stated
// 100x too small, 30% wrong closures. True factors 100, 100, 100 (0.05/0.1)^2 = 25 and
// 100 (0.01/0.005)^2 = 400. The single factor cannot fit both shapes; with the four, PCM keeps
// the correct closures the single factor costs it.
TEST(Calibration, PerBlockFactorsFitTheNoiseShape) {
  for (const bool planar : {true, false}) {
    const std::string where = planar ? "2D" : "3D";
    const Synthetic s = make_synthetic(1000, 500, planar, 2, 0.05, 0.01, 0.1, 0.005, true);
    PoseGraph g = *make_pose_graph(s.data);
    scale_information(g, 1e-2);
    OutlierParams p;
    p.count = 214;  // 30% of the closures
    p.seed = 3;
    const std::vector<bool> injected = *inject_outliers(g, p, &s.truth);
    const Result<InformationBlocks> b = estimate_information_blocks(g);
    ASSERT_TRUE(b.ok()) << b.status().to_string();
    EXPECT_TRUE(b->converged) << where;
    const double truth[4] = {100.0, 100.0, 25.0, 400.0};
    const double found[4] = {b->odometry_translation, b->odometry_rotation, b->closure_translation,
                             b->closure_rotation};
    for (int k = 0; k < 4; ++k) {
      EXPECT_GT(found[k], truth[k] / 2.5) << where << " block " << k;
      EXPECT_LT(found[k], truth[k] * 2.5) << where << " block " << k;
    }
    EXPECT_NEAR(static_cast<double>(b->closures), 500.0, 25.0) << where;
    SolveParams params;
    params.strategy = *RejectionStrategy::parse("pcm:loop:exact+mest:cauchy");  // the CLI's default
    auto recall = [&](PoseGraph graph, bool blocks) {
      if (blocks) {
        scale_information(graph, *b);
      } else {
        scale_information(graph, estimate_information_scale(graph)->scale);
      }
      const Solution r = *solve_pose_graph(graph, params);
      std::size_t true_kept = 0;
      for (const std::size_t c : r.kept) true_kept += !injected[c];
      EXPECT_EQ(true_kept, r.kept.size()) << where << (blocks ? " blocks" : " single");
      return static_cast<double>(true_kept) / 500.0;
    };
    const double with_blocks = recall(g, true), with_single = recall(g, false);
    EXPECT_GE(with_blocks, 0.95) << where;
    EXPECT_GT(with_blocks, with_single) << where;
  }
}

// Bounded where the loops do not constrain a block: a short trajectory (150 closures).
TEST(Calibration, PerBlockFactorsStayWithinTheSpread) {
  for (const bool planar : {true, false}) {
    const Synthetic s = make_synthetic(200, 150, planar, 23, 0.05, 0.01, 0.1, 0.005, true);
    PoseGraph g = *make_pose_graph(s.data);
    const Result<InformationBlocks> b = estimate_information_blocks(g);
    ASSERT_TRUE(b.ok());
    for (const double f : {b->odometry_translation, b->odometry_rotation, b->closure_translation,
                           b->closure_rotation}) {
      EXPECT_GE(f, b->single / 100.0 * (1 - 1e-9));
      EXPECT_LE(f, b->single * 100.0 * (1 + 1e-9));
      EXPECT_TRUE(std::isfinite(f) && f > 0.0);
    }
  }
}

// sphere2500 states its information right (method.md): the four factors come out near 1; with
// the blocks scaled by known factors (within the 100x spread) they come out divided by those.
TEST(Calibration, PerBlockFactorsOnSphere2500) {
  PoseGraph g = *make_pose_graph(*io::read_pose_graph(kData + "sphere2500.txt", {true}));
  const Result<InformationBlocks> right = estimate_information_blocks(g);
  ASSERT_TRUE(right.ok()) << right.status().to_string();
  for (const double f : {right->odometry_translation, right->odometry_rotation,
                         right->closure_translation, right->closure_rotation}) {
    EXPECT_NEAR(f, 1.0, 0.2);
  }
  InformationBlocks applied;
  applied.odometry_translation = 0.1;
  applied.odometry_rotation = 3.0;
  applied.closure_translation = 10.0;
  applied.closure_rotation = 0.3;
  scale_information(g, applied);
  const Result<InformationBlocks> off = estimate_information_blocks(g);
  ASSERT_TRUE(off.ok());
  // Not exactly: the pairs are drawn among the closures presumed correct at the start, which the
  // scaling moves; within two standard errors.
  const double ratio[4] = {off->odometry_translation * 0.1 / right->odometry_translation,
                           off->odometry_rotation * 3.0 / right->odometry_rotation,
                           off->closure_translation * 10.0 / right->closure_translation,
                           off->closure_rotation * 0.3 / right->closure_rotation};
  for (int k = 0; k < 4; ++k) {
    EXPECT_LE(std::abs(std::log(ratio[k])), 2.0 * right->log_error[k] + 0.02) << "block " << k;
  }
}

// Against the published chi-square tables (and the fixed quantiles' full-precision values).
TEST(LoopInvariant, ChiSquareUpperQuantilesMatchTheTables) {
  const struct {
    int dof;
    double tail, value, tolerance;
  } table[] = {{3, 0.05, 7.815, 1e-3},         {3, 0.01, 11.345, 1e-3},
               {6, 0.05, 12.592, 1e-3},        {6, 0.01, 16.812, 1e-3},
               {3, 0.001, chi2_999(3), 1e-9},  {6, 0.001, chi2_999(6), 1e-9},
               {3, 0.5, chi2_median(3), 1e-9}, {6, 0.5, chi2_median(6), 1e-9}};
  for (const auto& row : table) {
    EXPECT_NEAR(chi2_upper_quantile(row.dof, row.tail), row.value, row.tolerance)
        << row.dof << " dof, tail " << row.tail;
  }
  // Far tails (a family-wise level over thousands of tests) keep growing, finite.
  for (const int dof : {3, 6}) {
    double previous = chi2_999(dof);
    for (const double tail : {1e-4, 1e-6, 1e-8, 1e-12}) {
      const double x = chi2_upper_quantile(dof, tail);
      EXPECT_GT(x, previous + 1.0) << dof << " " << tail;
      EXPECT_TRUE(std::isfinite(x));
      previous = x;
    }
  }
}

// g2o's FIX lines: the named vertices are held, and no other. A noise-free chain started from a
// guess shifted by 1 m everywhere except the fixed vertex 5 comes back to the truth exactly
// (least squares has one solution once pose 5 is held), pose 0 included; written and read
// back, the FIX line stays.
TEST(G2o, FixedVerticesAreHeld) {
  std::ostringstream text;
  for (int k = 0; k < 10; ++k) {
    text << "VERTEX_SE2 " << k << " " << k + (k == 5 ? 0.0 : 1.0) << " 0.5 0\n";
  }
  for (int k = 0; k + 1 < 10; ++k)
    text << "EDGE_SE2 " << k << " " << k + 1 << " 1 0 0 1 0 0 1 0 1\n";
  text << "EDGE_SE2 2 7 5 0 0 1 0 0 1 0 1\nFIX 5\n";
  const std::string path = temp_path("fix.g2o");
  std::ofstream(path) << text.str();
  const Result<io::PoseGraphData> data = io::read_pose_graph(path);
  ASSERT_TRUE(data.ok()) << data.status().message();
  EXPECT_TRUE(data->warnings.empty());
  ASSERT_EQ(data->fixed.size(), 1u);
  EXPECT_EQ(data->fixed[0].first, 5);
  const PoseGraph g = *make_pose_graph(*data);
  EXPECT_EQ(g.fixed, (std::vector<std::size_t>{5}));
  const Result<OptimizeResult> r = optimize(g, g.initial, {}, OptimizeParams{});
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_NEAR((r->poses[k].translation() - Eigen::Vector3d(double(k), 0.5, 0)).norm(), 0.0, 1e-6)
        << k;
  }
  const std::string written = temp_path("fix_out.g2o");
  ASSERT_TRUE(io::write_g2o(to_data(g, r->poses), written).ok());
  const Result<io::PoseGraphData> again = io::read_pose_graph(written);
  ASSERT_TRUE(again.ok()) << again.status().message();
  ASSERT_EQ(again->fixed.size(), 1u);
  EXPECT_EQ(again->fixed[0].first, 5);

  for (const auto& [bad, expected] : std::vector<std::pair<std::string, std::string>>{
           {"VERTEX_SE2 0 0 0 0\nFIX 3\n", "line 2: FIX names vertex 3"},
           {"VERTEX_SE2 0 0 0 0\nFIX\n", "line 2: FIX needs at least one vertex id"},
           {"VERTEX_SE2 0 0 0 0\nFIX 0.5\n", "line 2: id '0.5' is not an integer"}}) {
    std::ofstream(path) << bad;
    const Result<io::PoseGraphData> g2 = io::read_pose_graph(path);
    ASSERT_FALSE(g2.ok()) << bad;
    EXPECT_NE(g2.status().message().find(expected), std::string::npos) << g2.status().message();
  }
}

// A gap in the odometry splits it into chains; a closure across the gap has no loop of its own.
TEST(LoopInvariant, AGapInTheOdometrySplitsTheChain) {
  const std::string path = temp_path("gap.g2o");
  std::ofstream(path) << "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 1 3 1 0 0 1 0 0 1 0 1\n"
                         "EDGE_SE2 3 4 1 0 0 1 0 0 1 0 1\n";
  const PoseGraph g = *make_pose_graph(*io::read_pose_graph(path));
  const Result<LoopClosureInvariant> inv = LoopClosureInvariant::create(g, 16.0);
  ASSERT_TRUE(inv.ok()) << inv.status().message();
  EXPECT_EQ(inv->num_chains(), 2u);
  ASSERT_EQ(inv->size(), 1u);
  EXPECT_FALSE(inv->closure_within_chain(0));
  EXPECT_TRUE(std::isinf(inv->closure_score(0)));
  EXPECT_EQ(odometry_chains(g), 2u);
  EXPECT_EQ(poses_without_odometry(g), 0u);
  // Keyframes numbered 0, 5, 10: no edge joins consecutive ids, every pose is a chain of its own.
  std::ofstream(path) << "EDGE_SE2 0 5 1 0 0 1 0 0 1 0 1\nEDGE_SE2 5 10 1 0 0 1 0 0 1 0 1\n";
  const PoseGraph gaps = *make_pose_graph(*io::read_pose_graph(path));
  EXPECT_EQ(odometry_chains(gaps), 3u);
  EXPECT_EQ(poses_without_odometry(gaps), 3u);
}

// Two robots: the synthetic trajectory cut in two after pose n - 1, the second half keyed as
// robot b's GTSAM symbols ('b' << 56 + k), the odometry edge between the halves dropped. The
// closures (random pose pairs) fall within robot a, within b and between them.
constexpr long long kRobotA = 97LL << 56, kRobotB = 98LL << 56;
Synthetic two_robots(Synthetic s, int n) {
  const auto key = [n](long long k) { return k < n ? kRobotA + k : kRobotB + (k - n); };
  std::vector<io::PoseGraphEdge> edges;
  for (io::PoseGraphEdge e : s.data.edges) {
    if (e.from == n - 1 && e.to == n) continue;
    e.from = key(e.from);
    e.to = key(e.to);
    edges.push_back(e);
  }
  s.data.edges = std::move(edges);
  return s;
}

// Every pair of closures is scored through the loop their chains close, whichever way each is
// written: with the inter-robot closures of the file written the other way round (from and to
// swapped, the measurement inverted, the information moved to the other end), each pair scores
// what it scored before. Closures on different pairs of robots are not compared (score 0), and
// a closure between the robots has no loop of its own. Pairs with disjoint chains follow chi^2(6)
// (the noise matches the information), as in the single-robot test above.
TEST(LoopInvariant, PairsClosuresBetweenRobots) {
  const int n = 100;
  const Synthetic s = two_robots(make_synthetic(2 * n, 80, false, 21), n);
  const PoseGraph g = *make_pose_graph(s.data);
  const LoopClosureInvariant inv = *LoopClosureInvariant::create(g, chi2_999(6));
  EXPECT_EQ(inv.num_chains(), 2u);
  const auto robot = [&](std::size_t pose) { return g.ids[pose] >= kRobotB ? 1 : 0; };
  const auto ends = [&](std::size_t c) {
    const PoseGraph::Edge& e = g.edges[g.loop_closures[c]];
    const int x = robot(e.from), y = robot(e.to);
    return std::make_pair(std::min(x, y), std::max(x, y));
  };
  std::size_t between = 0;
  for (std::size_t c = 0; c < inv.size(); ++c) {
    const bool across = ends(c).first != ends(c).second;
    between += across;
    EXPECT_EQ(inv.closure_within_chain(c), !across);
    EXPECT_EQ(std::isinf(inv.closure_score(c)), across);
  }
  ASSERT_GT(between, 20u);
  ASSERT_LT(between, inv.size() - 20u);

  // Every other closure between the robots written the other way round.
  io::PoseGraphData flipped = s.data;
  std::vector<bool> is_flipped;  // per loop closure, in order
  std::size_t seen = 0;
  for (io::PoseGraphEdge& e : flipped.edges) {
    if (e.to == e.from + 1) continue;  // odometry
    const bool across = (e.from >= kRobotB) != (e.to >= kRobotB);
    is_flipped.push_back(across && seen++ % 2 == 1);
    if (!is_flipped.back()) continue;
    std::swap(e.from, e.to);
    const geometry::Matrix6d ad = geometry::se3_adjoint(e.measurement);
    const geometry::Matrix6d ad_inv = ad.inverse();
    e.information = ad_inv.transpose() * e.information * ad_inv;
    e.measurement = e.measurement.inverse();
  }
  const PoseGraph gf = *make_pose_graph(flipped);
  const LoopClosureInvariant flipped_inv = *LoopClosureInvariant::create(gf, chi2_999(6));
  ASSERT_EQ(flipped_inv.size(), inv.size());

  double disjoint_sum = 0.0;
  std::size_t disjoint = 0, compared = 0, exact = 0;
  for (std::size_t a = 0; a < inv.size(); ++a) {
    for (std::size_t b = a + 1; b < inv.size(); ++b) {
      const bool same_robots = ends(a) == ends(b);
      EXPECT_EQ(inv.comparable(a, b), same_robots) << a << " " << b;
      const double score = inv.score(a, b);
      if (!same_robots) {
        EXPECT_EQ(score, 0.0);
        EXPECT_TRUE(inv.consistent(a, b));
        continue;
      }
      ++compared;
      // b flipped back by the invariant is b itself: the same loop, the same score. With a
      // flipped the loop is traversed from its other end, equal to first order only.
      const double tolerance = is_flipped[a] ? 0.02 * (1.0 + score) : 1e-6 * (1.0 + score);
      EXPECT_NEAR(flipped_inv.score(a, b), score, tolerance) << a << " " << b;
      exact += !is_flipped[a] && is_flipped[b];
      if (inv.chains_disjoint(a, b)) {
        disjoint_sum += score;
        ++disjoint;
      }
    }
  }
  ASSERT_GT(disjoint, 300u);
  const double mean = disjoint_sum / static_cast<double>(disjoint);
  EXPECT_GT(mean, 0.8 * 6.0) << disjoint;
  EXPECT_LT(mean, 1.2 * 6.0) << disjoint;
  EXPECT_GT(compared, disjoint);
  EXPECT_GT(exact, 50u);
}

// Three robots (the trajectory cut in three, keyed 'a', 'b', 'c'): closures are compared only
// with those on the same pair of robots, six classes (aa, bb, cc, ab, ac, bc), and PCM on the
// whole graph rejects wrong closures injected anywhere.
TEST(LoopInvariant, ThreeRobotsFormSixClasses) {
  const int n = 60;
  Synthetic s = make_synthetic(3 * n, 90, true, 41);
  const auto robot_of = [n](long long k) { return static_cast<int>(k / n); };
  const auto key = [&](long long k) { return ((97LL + robot_of(k)) << 56) + k % n; };
  std::vector<io::PoseGraphEdge> edges;
  for (io::PoseGraphEdge e : s.data.edges) {
    if (e.to == e.from + 1 && robot_of(e.from) != robot_of(e.to)) continue;
    e.from = key(e.from);
    e.to = key(e.to);
    edges.push_back(e);
  }
  s.data.edges = std::move(edges);
  PoseGraph g = *make_pose_graph(s.data);
  const LoopClosureInvariant inv = *LoopClosureInvariant::create(g, chi2_999(3));
  EXPECT_EQ(inv.num_chains(), 3u);
  const auto robots = [&](std::size_t c) {
    const PoseGraph::Edge& e = g.edges[g.loop_closures[c]];
    const int x = static_cast<int>(g.ids[e.from] >> 56), y = static_cast<int>(g.ids[e.to] >> 56);
    return std::make_pair(std::min(x, y), std::max(x, y));
  };
  std::set<std::pair<int, int>> classes;
  for (std::size_t a = 0; a < inv.size(); ++a) {
    classes.insert(robots(a));
    for (std::size_t b = a + 1; b < inv.size(); ++b) {
      EXPECT_EQ(inv.comparable(a, b), robots(a) == robots(b)) << a << " " << b;
    }
  }
  EXPECT_EQ(classes.size(), 6u);
  OutlierParams p;
  p.count = 30;
  p.seed = 5;
  const std::vector<bool> injected = *inject_outliers(g, p, &s.truth);
  const Result<DefaultSolve> r = solve_with_default(g, injected);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->correct, r->solution.kept.size()) << "precision";
  EXPECT_GE(static_cast<double>(r->correct), 0.95 * 90.0) << "recall";
}

// PCM on two robots' graph with wrong closures injected anywhere (within either robot and between
// them): every wrong closure is rejected and the correct ones of all three kinds kept, in one
// clique search; the optimised poses of both robots are near the truth (robot b's frame comes
// from the closures between them).
TEST(Solve, PcmRejectsWrongClosuresOfTwoRobots) {
  const int n = 100;
  const Synthetic s = two_robots(make_synthetic(2 * n, 60, false, 31), n);
  PoseGraph g = *make_pose_graph(s.data);
  OutlierParams p;
  p.count = 40;
  p.seed = 4;
  const std::vector<bool> injected = *inject_outliers(g, p, &s.truth);
  const Result<DefaultSolve> r = solve_with_default(g, injected);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  std::size_t between_kept = 0;
  for (const std::size_t c : r->solution.kept) {
    const PoseGraph::Edge& e = g.edges[c];  // kept: edge indices
    between_kept += (g.ids[e.from] >= kRobotB) != (g.ids[e.to] >= kRobotB);
  }
  EXPECT_EQ(r->correct, r->solution.kept.size()) << "precision";
  EXPECT_GE(static_cast<double>(r->correct), 0.95 * 60.0) << "recall";
  EXPECT_GT(between_kept, 10u);
  EXPECT_LT(rmse(r->solution.poses, s.truth), 0.5);
  SolveParams none;
  const Result<Solution> ls = solve_pose_graph(g, none);
  ASSERT_TRUE(ls.ok());
  EXPECT_GT(rmse(ls->poses, s.truth), 5.0 * rmse(r->solution.poses, s.truth));
}

// Wrong closures between the robots only (random, and grouped: consistent among themselves, as
// perceptual aliasing between two robots' places): every one joins the two robots, and PCM on
// the merged graph rejects all of them. A single robot has no "between"; a graph whose chains
// are shorter than a group is an error, not a search without end.
TEST(Outliers, BetweenRobotsOnly) {
  const int n = 100;
  const Synthetic s = two_robots(make_synthetic(2 * n, 60, false, 33), n);
  for (const OutlierMode mode : {OutlierMode::kRandom, OutlierMode::kGrouped}) {
    PoseGraph g = *make_pose_graph(s.data);
    OutlierParams p;
    p.count = 30;
    p.mode = mode;
    p.seed = 6;
    p.between_chains = true;
    const Result<std::vector<bool>> injected = inject_outliers(g, p, &s.truth);
    ASSERT_TRUE(injected.ok()) << injected.status().to_string();
    std::size_t count = 0;
    for (std::size_t e = 0; e < g.edges.size(); ++e) {
      if (!(*injected)[e]) continue;
      ++count;
      EXPECT_NE(g.ids[g.edges[e].from] >= kRobotB, g.ids[g.edges[e].to] >= kRobotB) << e;
    }
    EXPECT_EQ(count, 30u);
    const Result<DefaultSolve> r = solve_with_default(g, *injected);
    ASSERT_TRUE(r.ok()) << r.status().to_string();
    EXPECT_EQ(r->correct, r->solution.kept.size()) << "precision, mode " << int(mode);
    EXPECT_GE(static_cast<double>(r->correct), 0.95 * 60.0) << "recall, mode " << int(mode);
  }
  Result<PoseGraph> one = make_pose_graph(make_synthetic(50, 10, true, 2).data);
  ASSERT_TRUE(one.ok()) << one.status().to_string();
  OutlierParams p;
  p.count = 3;
  p.between_chains = true;
  EXPECT_EQ(inject_outliers(*one, p).status().code(), StatusCode::kInvalidArgument);
  Result<PoseGraph> joined = make_pose_graph(two_robots(make_synthetic(8, 6, true, 2), 4).data);
  ASSERT_TRUE(joined.ok()) << joined.status().to_string();  // closures join the two robots
  PoseGraph& short_chains = *joined;
  p.mode = OutlierMode::kGrouped;
  p.group_size = 3;
  const Result<std::vector<bool>> none = inject_outliers(short_chains, p);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("draws"), std::string::npos) << none.status().message();
}

// With every closure between the robots left out, each robot's part keeps its own gauge (the
// system would be singular with the first pose alone held).
TEST(Optimizer, AnchorsEachPartOfTheGraph) {
  const int n = 30;
  const Synthetic s = two_robots(make_synthetic(2 * n, 20, true, 8), n);
  const PoseGraph g = *make_pose_graph(s.data);
  std::vector<double> weights(g.edges.size(), 1.0);
  std::size_t dropped = 0;
  for (std::size_t k = 0; k < g.edges.size(); ++k) {
    const bool across = (g.ids[g.edges[k].from] >= kRobotB) != (g.ids[g.edges[k].to] >= kRobotB);
    if (across) weights[k] = 0.0, ++dropped;
  }
  ASSERT_GT(dropped, 0u);
  const Result<OptimizeResult> r = optimize(g, g.initial, weights, OptimizeParams{});
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_TRUE(r->converged);
  // Both first poses stay where the initial guess put them.
  EXPECT_TRUE(r->poses[0].isApprox(g.initial[0], 1e-12));
  EXPECT_TRUE(r->poses[static_cast<std::size_t>(n)].isApprox(g.initial[static_cast<std::size_t>(n)],
                                                             1e-12));
}

TEST(Outliers, InjectionIsSeededAndWrong) {
  const Synthetic s = make_synthetic(100, 20, false, 7);
  for (const OutlierMode mode : {OutlierMode::kRandom, OutlierMode::kGrouped}) {
    PoseGraph a = *make_pose_graph(s.data), b = a;
    OutlierParams p;
    p.count = 10;
    p.mode = mode;
    p.seed = 4;
    const std::vector<bool> fa = *inject_outliers(a, p, &s.truth);
    const std::vector<bool> fb = *inject_outliers(b, p, &s.truth);
    EXPECT_EQ(fa, fb);
    EXPECT_EQ(std::count(fa.begin(), fa.end(), true), 10);
    EXPECT_EQ(a.loop_closures.size(), 30u);
    for (std::size_t e = 0; e < a.edges.size(); ++e) {
      if (!fa[e]) continue;
      EXPECT_FALSE(a.edges[e].odometry);
      EXPECT_EQ(a.edges[e].measurement.matrix(), b.edges[e].measurement.matrix());
      const Eigen::Isometry3d truth = s.truth[a.edges[e].from].inverse() * s.truth[a.edges[e].to];
      const Eigen::Isometry3d error = truth.inverse() * a.edges[e].measurement;
      EXPECT_TRUE(error.translation().norm() > 1.0 ||
                  geometry::rotation_angle(error.linear()) > 0.3);
    }
  }
}

TEST(Solve, PcmRejectsRandomWrongClosures) {
  // 2D and 3D, 10% to 50% wrong closures: PCM followed by GNC-TLS or by Cauchy (the CLI
  // default) keeps recall >= 0.95 at precision 1.
  for (const bool planar : {true, false}) {
    for (const double fraction : {0.1, 0.3, 0.5}) {
      const Synthetic s = make_synthetic(150, 60, planar, 11);
      PoseGraph g = *make_pose_graph(s.data);
      OutlierParams p;
      p.count = static_cast<std::size_t>(std::lround(fraction / (1.0 - fraction) * 60.0));
      p.seed = 9;
      const std::vector<bool> injected = *inject_outliers(g, p, &s.truth);
      Result<Solution> r = Status(StatusCode::kInternal, "not run");
      for (const char* strategy : {"pcm:loop:exact+gnc:tls", "pcm:loop:exact+mest:cauchy"}) {
        SolveParams params;
        params.strategy = *RejectionStrategy::parse(strategy);
        r = solve_pose_graph(g, params);
        ASSERT_TRUE(r.ok()) << r.status().to_string();
        std::size_t true_kept = 0;
        for (const std::size_t c : r->kept) true_kept += !injected[c];
        EXPECT_EQ(true_kept, r->kept.size())
            << strategy << " precision, " << fraction << (planar ? " 2D" : " 3D");
        EXPECT_GE(static_cast<double>(true_kept), 0.95 * 60.0)
            << strategy << " recall, " << fraction;
      }
      // And the control: least squares on everything is dragged away.
      SolveParams none;
      const Result<Solution> ls = solve_pose_graph(g, none);
      ASSERT_TRUE(ls.ok());
      EXPECT_GT(rmse(ls->poses, s.truth), 5.0 * rmse(r->poses, s.truth)) << fraction;
    }
  }
}

// The solution says when the clique search was cut short (what the CLI warns about); a
// heuristic that ran to its end is not "stopped", proven or not.
TEST(Solve, ReportsACliqueSearchStoppedByItsBudget) {
  // A chi^2 threshold of 1 (not 0.999's 16.3) breaks many pairs of correct closures, so the
  // greedy start is not provably maximum and the search has to branch.
  const Synthetic s = make_synthetic(300, 200, true, 11);
  PoseGraph g = *make_pose_graph(s.data);
  OutlierParams p;
  p.count = 100;
  p.seed = 9;
  ASSERT_TRUE(inject_outliers(g, p, &s.truth).ok());
  SolveParams params;
  params.strategy = *RejectionStrategy::parse("pcm:loop:exact:1");
  params.clique_node_limit = 0;
  const Solution full = *solve_pose_graph(g, params);
  EXPECT_FALSE(full.clique_stopped);
  EXPECT_TRUE(full.clique_proven_optimal);
  ASSERT_GT(full.clique_nodes, 1u) << "the search must need more than one node for this test";
  params.clique_node_limit = 1;
  const Solution cut = *solve_pose_graph(g, params);
  EXPECT_TRUE(cut.clique_stopped);
  EXPECT_FALSE(cut.clique_proven_optimal);
  params.strategy = *RejectionStrategy::parse("pcm:loop:greedy:1");
  const Solution heuristic = *solve_pose_graph(g, params);
  EXPECT_FALSE(heuristic.clique_proven_optimal);  // not proven ...
  EXPECT_FALSE(heuristic.clique_stopped);         // ... yet not stopped either
}

TEST(Solve, StrategiesAreValidated) {
  const PoseGraph g = *make_pose_graph(make_synthetic(20, 5, true, 1).data);
  SolveParams p;
  p.strategy = *RejectionStrategy::parse("pcm:euclidean:exact");
  EXPECT_EQ(solve_pose_graph(g, p).status().code(), StatusCode::kInvalidArgument);
  p.strategy = *RejectionStrategy::parse("ransac");
  EXPECT_EQ(solve_pose_graph(g, p).status().code(), StatusCode::kInvalidArgument);
  p.strategy = *RejectionStrategy::parse("pcm:loop:nope");
  EXPECT_EQ(solve_pose_graph(g, p).status().code(), StatusCode::kInvalidArgument);
  for (const char* ok : {"none", "mest:cauchy", "gnc:gm", "pcm:loop:greedy+mest:huber"}) {
    p.strategy = *RejectionStrategy::parse(ok);
    EXPECT_TRUE(solve_pose_graph(g, p).ok()) << ok;
  }
}

}  // namespace
}  // namespace concord::pose_graph

namespace concord::pose_graph {
namespace {

// The global leave-one-out statistic of closure c: 2 (F - F without c), both optimised in full.
double global_leave_one_out(const PoseGraph& g, const std::vector<Eigen::Isometry3d>& start,
                            std::size_t c, std::vector<double> weights = {},
                            OptimizeParams params = {}) {
  if (weights.empty()) weights.assign(g.edges.size(), 1.0);
  params.max_iterations = 500;
  const Result<OptimizeResult> with = optimize(g, start, weights, params);
  weights[c] = 0.0;
  const Result<OptimizeResult> without = optimize(g, with->poses, weights, params);
  EXPECT_TRUE(with.ok() && without.ok());
  return 2.0 * (with->final_cost - without->final_cost);
}

// The synthetic graph with one seeded wrong closure injected (its flags in `injected`).
PoseGraph with_one_wrong_closure(const Synthetic& s, std::uint64_t seed,
                                 std::vector<bool>* injected) {
  PoseGraph g = *make_pose_graph(s.data);
  OutlierParams p;
  p.count = 1;
  p.seed = seed;
  *injected = *inject_outliers(g, p, &s.truth);
  return g;
}

// The least-squares optimum over every edge, from the true poses.
Result<OptimizeResult> least_squares_from_truth(const PoseGraph& g, const Synthetic& s) {
  OptimizeParams params;
  params.max_iterations = 500;
  return optimize(g, s.truth, {}, params);
}

// Optimisation to convergence with the default strategy's kernel, Cauchy at sqrt(chi^2_0.999(d)).
OptimizeParams cauchy_to_convergence(const PoseGraph& g) {
  OptimizeParams params;
  params.max_iterations = 500;
  params.loop_closure_loss =
      RobustLoss{RobustKernel::kCauchy, std::sqrt(chi2_999(g.residual_dof()))};
  return params;
}

// With a window over the whole trajectory the windowed statistic is the global one; with a short
// window it is at most the global one (fewer poses to absorb the removal); a wrong closure scores
// far above chi^2 while correct ones stay near it.
TEST(LeaveOneOut, WindowedStatisticAgreesWithTheGlobalOne) {
  // Also with a FIX pose in the middle instead of the first pose as the gauge: the windows hold
  // it as the global solves do.
  for (const auto& [planar, fixed] : std::vector<std::pair<bool, std::vector<std::size_t>>>{
           {true, {}}, {false, {}}, {true, {30}}, {false, {30}}}) {
    const Synthetic s = make_synthetic(60, 8, planar, 21);
    std::vector<bool> injected;
    PoseGraph g = with_one_wrong_closure(s, 3, &injected);
    g.fixed = fixed;
    const Result<OptimizeResult> solution = least_squares_from_truth(g, s);
    ASSERT_TRUE(solution.ok());
    LeaveOneOutParams whole;
    whole.window = g.num_poses();
    whole.max_iterations = 500;
    LeaveOneOutParams narrow = whole;
    narrow.window = 5;
    const Result<std::vector<double>> w_whole =
        windowed_leave_one_out(g, solution->poses, g.loop_closures, whole);
    const Result<std::vector<double>> w_narrow =
        windowed_leave_one_out(g, solution->poses, g.loop_closures, narrow);
    ASSERT_TRUE(w_whole.ok() && w_narrow.ok()) << w_whole.status().to_string();
    ASSERT_EQ(w_whole->size(), g.loop_closures.size());
    for (std::size_t i = 0; i < g.loop_closures.size(); ++i) {
      const std::size_t c = g.loop_closures[i];
      const double global = global_leave_one_out(g, solution->poses, c);
      EXPECT_NEAR((*w_whole)[i], global, 1e-6 * std::max(1.0, global)) << "closure " << c;
      EXPECT_LE((*w_narrow)[i], global * (1 + 1e-6) + 1e-9) << "closure " << c;
      if (injected[c]) {
        EXPECT_GT((*w_narrow)[i], 10.0 * chi2_999(g.residual_dof())) << "wrong closure " << c;
      }
    }
  }
}

// A rejected closure enters a window's cost only with both ends among its free poses: for a
// short window it changes no statistic of a closure whose window holds one of its ends only, and
// for a window over the whole trajectory it enters every one.
TEST(LeaveOneOut, RejectedClosuresEnterOnlyInsideTheWindow) {
  for (const bool planar : {true, false}) {
    const Synthetic s = make_synthetic(60, 8, planar, 23);
    std::vector<bool> injected;
    const PoseGraph g = with_one_wrong_closure(s, 5, &injected);
    const std::size_t wrong = g.loop_closures.back();
    ASSERT_TRUE(injected[wrong]);
    std::vector<std::size_t> kept(g.loop_closures.begin(), g.loop_closures.end() - 1);
    const OptimizeParams full = cauchy_to_convergence(g);
    const RobustLoss cauchy = *full.loop_closure_loss;
    const Result<OptimizeResult> solution = optimize(g, s.truth, *kept_edge_weights(g, kept), full);
    ASSERT_TRUE(solution.ok());
    for (const std::size_t window : {std::size_t{3}, g.num_poses()}) {
      LeaveOneOutParams without_rejected;
      without_rejected.window = window;
      without_rejected.max_iterations = 500;
      without_rejected.loop_closure_loss = cauchy;
      LeaveOneOutParams with_rejected = without_rejected;
      with_rejected.rejected_in_cost = {wrong};
      const Result<std::vector<double>> a =
          windowed_leave_one_out(g, solution->poses, kept, without_rejected);
      const Result<std::vector<double>> b =
          windowed_leave_one_out(g, solution->poses, kept, with_rejected);
      ASSERT_TRUE(a.ok() && b.ok());
      std::size_t changed = 0;
      for (std::size_t i = 0; i < kept.size(); ++i) {
        const PoseGraph::Edge& c = g.edges[kept[i]];
        auto free = [&](std::size_t x) {
          for (const std::size_t end : {c.from, c.to}) {
            if ((x > end ? x - end : end - x) <= window) return true;
          }
          return false;
        };
        const bool inside = free(g.edges[wrong].from) && free(g.edges[wrong].to);
        if (!inside) {
          EXPECT_EQ((*a)[i], (*b)[i]) << "closure " << kept[i] << ", window " << window;
        }
        changed += (*a)[i] != (*b)[i];
      }
      if (window == g.num_poses()) {
        EXPECT_GT(changed, 0u) << "inside every window, it changes the statistics";
      }
    }
  }
}

// The closures are tested in parallel, each local solve on one thread: the statistics are the
// same to the bit for any thread count, and so is the audit built on them.
TEST(LeaveOneOut, StatisticsDoNotDependOnTheThreadCount) {
  const Synthetic s = make_synthetic(80, 12, false, 29);
  std::vector<bool> injected;
  const PoseGraph g = with_one_wrong_closure(s, 7, &injected);
  const Result<OptimizeResult> solution = least_squares_from_truth(g, s);
  ASSERT_TRUE(solution.ok());
  LeaveOneOutParams one;
  one.window = 6;
  LeaveOneOutParams three = one;
  three.threads = 3;
  const Result<std::vector<double>> a =
      windowed_leave_one_out(g, solution->poses, g.loop_closures, one);
  const Result<std::vector<double>> b =
      windowed_leave_one_out(g, solution->poses, g.loop_closures, three);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->size(), g.loop_closures.size());
  for (std::size_t i = 0; i < a->size(); ++i) {
    EXPECT_EQ((*a)[i], (*b)[i]) << "closure " << g.loop_closures[i];
  }
  EXPECT_GT(*std::max_element(a->begin(), a->end()), 0.0);  // something was measured
  ClosureAuditParams audit_one;
  audit_one.window = 4;
  audit_one.wide_window = 16;
  ClosureAuditParams audit_two = audit_one;
  audit_two.threads = 2;
  const Result<ClosureAudit> x = audit_closures(g, solution->poses, g.loop_closures, audit_one);
  const Result<ClosureAudit> y = audit_closures(g, solution->poses, g.loop_closures, audit_two);
  ASSERT_TRUE(x.ok() && y.ok());
  EXPECT_FALSE(x->candidates.empty());  // the wrong closure is tested
  EXPECT_EQ(x->candidates, y->candidates);
  EXPECT_EQ(x->statistic, y->statistic);
  EXPECT_EQ(x->rejected, y->rejected);
  EXPECT_EQ(x->scale, y->scale);
}

TEST(LeaveOneOut, BadInputIsAnError) {
  const Synthetic s = make_synthetic(20, 3, true, 5);
  const PoseGraph g = *make_pose_graph(s.data);
  LeaveOneOutParams params;
  EXPECT_EQ(windowed_leave_one_out(g, s.truth, {0}, params).status().code(),
            StatusCode::kInvalidArgument);  // edge 0 is odometry
  EXPECT_EQ(windowed_leave_one_out(g, {}, g.loop_closures, params).status().code(),
            StatusCode::kInvalidArgument);
  params.window = 0;
  EXPECT_EQ(windowed_leave_one_out(g, s.truth, g.loop_closures, params).status().code(),
            StatusCode::kInvalidArgument);
  params.window = 5;
  params.threads = -1;
  EXPECT_EQ(windowed_leave_one_out(g, s.truth, g.loop_closures, params).status().code(),
            StatusCode::kInvalidArgument);
  params.threads = 1;
  ClosureAuditParams negative_threads;
  negative_threads.threads = -2;
  EXPECT_EQ(audit_closures(g, s.truth, g.loop_closures, negative_threads).status().code(),
            StatusCode::kInvalidArgument);
  const ClosureAuditParams audit;
  EXPECT_EQ(audit_closures(g, s.truth, {0}, audit).status().code(),
            StatusCode::kInvalidArgument);  // odometry
  EXPECT_EQ(audit_closures(g, s.truth, {g.edges.size()}, audit).status().code(),
            StatusCode::kInvalidArgument);  // past the edges
  EXPECT_EQ(audit_closures(g, {}, g.loop_closures, audit).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(windowed_leave_one_out(g, s.truth, {g.loop_closures[0]}, {g.loop_closures[1]}, params)
                .status()
                .code(),
            StatusCode::kInvalidArgument);  // tested but not kept
  params.window = 5;
  params.rejected_in_cost = {g.loop_closures[1]};
  EXPECT_EQ(windowed_leave_one_out(g, s.truth, {g.loop_closures[0]}, params).status().code(),
            StatusCode::kInvalidArgument);  // rejected closures in the cost need a kernel
  params.loop_closure_loss = RobustLoss{RobustKernel::kCauchy, 4.0};
  EXPECT_TRUE(windowed_leave_one_out(g, s.truth, {g.loop_closures[0]}, params).ok());
  params.rejected_in_cost = {g.loop_closures[0]};
  EXPECT_EQ(windowed_leave_one_out(g, s.truth, {g.loop_closures[0]}, params).status().code(),
            StatusCode::kInvalidArgument);  // kept and rejected at once
  params.rejected_in_cost = {0};
  EXPECT_EQ(windowed_leave_one_out(g, s.truth, {g.loop_closures[0]}, params).status().code(),
            StatusCode::kInvalidArgument);  // odometry
  OptimizeParams bad;
  bad.constant_poses = {g.num_poses()};
  EXPECT_EQ(optimize(g, s.truth, {}, bad).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace concord::pose_graph

namespace concord::pose_graph {
namespace {

// The graph's closure from `from` to `to`, moved by `offset` (tangent space) from the truth.
io::PoseGraphEdge wrong_closure(const Synthetic& s, std::size_t from, std::size_t to,
                                const geometry::Vector6d& offset) {
  io::PoseGraphEdge wrong = s.data.edges.back();
  wrong.from = static_cast<long long>(from);
  wrong.to = static_cast<long long>(to);
  wrong.measurement = s.truth[from].inverse() * s.truth[to] * geometry::se3_exp(offset);
  return wrong;
}

// Through solve_pose_graph: the default strategy keeps `wrong_edge`, with the audit it does not,
// and it keeps every other closure it kept without the audit.
void expect_audit_removes_only(const PoseGraph& g, std::size_t wrong_edge,
                               const std::string& label) {
  SolveParams solve;
  solve.strategy = *RejectionStrategy::parse("pcm:loop:exact+mest:cauchy");
  const Result<Solution> plain = solve_pose_graph(g, solve);
  solve.audit = ClosureAuditParams{};
  const Result<Solution> audited = solve_pose_graph(g, solve);
  ASSERT_TRUE(plain.ok() && audited.ok()) << label;
  EXPECT_TRUE(std::binary_search(plain->kept.begin(), plain->kept.end(), wrong_edge))
      << label << ": the strategy alone keeps it, the case the audit is for";
  EXPECT_FALSE(std::binary_search(audited->kept.begin(), audited->kept.end(), wrong_edge)) << label;
  for (const std::size_t c : plain->kept) {
    if (c != wrong_edge) {
      EXPECT_TRUE(std::binary_search(audited->kept.begin(), audited->kept.end(), c))
          << label << ": correct closure " << c;
    }
  }
}

// A graph whose file states its noise 10x looser than it is (as w20000's), with one wrong
// closure joining poses far apart that the stated model admits (PCM + Cauchy keep it): the audit
// removes it and no correct closure. Without the wrong closure it removes nothing.
TEST(ClosureAudit, RemovesAnAbsorbedWrongClosureAndNoCorrectOne) {
  for (const bool planar : {true, false}) {
    Synthetic s = make_synthetic(300, 40, planar, 31);
    for (io::PoseGraphEdge& e : s.data.edges) e.information *= 0.01;  // stated sigma 10x
    const std::size_t correct_closures = 40;
    for (const bool add_wrong : {false, true}) {
      io::PoseGraphData data = s.data;
      if (add_wrong) {
        geometry::Vector6d offset = geometry::Vector6d::Zero();
        offset << 2.0, -1.0, 0.0, 0.0, 0.0, 0.1;
        data.edges.push_back(wrong_closure(s, 10, 290, offset));
      }
      const PoseGraph g = *make_pose_graph(data);
      OptimizeParams full;
      full.max_iterations = 500;
      full.loop_closure_loss =
          RobustLoss{RobustKernel::kCauchy, std::sqrt(chi2_999(g.residual_dof()))};
      const Result<OptimizeResult> solution = optimize(g, s.truth, {}, full);
      ASSERT_TRUE(solution.ok());
      ClosureAuditParams params;
      params.loop_closure_loss = full.loop_closure_loss;
      const Result<ClosureAudit> audit =
          audit_closures(g, solution->poses, g.loop_closures, params);
      ASSERT_TRUE(audit.ok()) << audit.status().to_string();
      EXPECT_GT(audit->scale, 0.0);
      EXPECT_LT(audit->scale, 0.1) << "the stated noise is 10x the real one";
      if (!add_wrong) {
        EXPECT_TRUE(audit->rejected.empty()) << (planar ? "2D" : "3D");
        continue;
      }
      ASSERT_EQ(g.loop_closures.size(), correct_closures + 1);
      const std::size_t wrong_edge = g.edges.size() - 1;
      ASSERT_EQ(audit->rejected.size(), 1u) << (planar ? "2D" : "3D");
      EXPECT_EQ(audit->rejected[0], wrong_edge);
      expect_audit_removes_only(g, wrong_edge, planar ? "2D" : "3D");
    }
  }
}

// A wrong closure over a short loop, offset by ~18 real sigmas but inside the stated (10x too
// loose) noise, so PCM + Cauchy keep it: the graph cannot absorb it far away, so its statistic
// does not grow with the window, but it is large there. The audit removes it as a local
// candidate and no correct closure.
// An audit handed a solution that least squares bent around many wrong closures: far more
// closures grow with the window than its model allows (a few absorbed ones), so it stops with
// the reason, removes nothing and runs no full solve per candidate.
TEST(ClosureAudit, StopsWhenManyClosuresGrow) {
  const Synthetic s = make_synthetic(300, 40, true, 31);
  PoseGraph g = *make_pose_graph(s.data);
  OutlierParams wrong;
  wrong.count = 120;
  wrong.seed = 5;
  ASSERT_TRUE(inject_outliers(g, wrong, &s.truth).ok());
  const Result<OptimizeResult> bent = least_squares_from_truth(g, s);
  ASSERT_TRUE(bent.ok());
  ClosureAuditParams params;
  const Result<ClosureAudit> audit = audit_closures(g, bent->poses, g.loop_closures, params);
  ASSERT_TRUE(audit.ok()) << audit.status().to_string();
  EXPECT_GT(audit->growing, 10u);
  EXPECT_NE(audit->skipped.find("grow with the window"), std::string::npos) << audit->skipped;
  EXPECT_TRUE(audit->rejected.empty());
  EXPECT_TRUE(audit->candidates.empty() && audit->statistic.empty());  // none tested
  params.max_growing_share = 1.5;
  EXPECT_EQ(audit_closures(g, bent->poses, g.loop_closures, params).status().code(),
            StatusCode::kInvalidArgument);
}

TEST(ClosureAudit, RemovesALocallyRefutedWrongClosure) {
  for (const bool planar : {true, false}) {
    Synthetic s = make_synthetic(300, 40, planar, 37);
    for (io::PoseGraphEdge& e : s.data.edges) e.information *= 0.01;  // stated sigma 10x
    geometry::Vector6d offset = geometry::Vector6d::Zero();
    offset << 0.8, 0.4, 0.0, 0.0, 0.0, 0.05;
    s.data.edges.push_back(wrong_closure(s, 150, 156, offset));
    const PoseGraph g = *make_pose_graph(s.data);
    const std::size_t wrong_edge = g.edges.size() - 1;
    const RejectionStrategy strategy = *RejectionStrategy::parse("pcm:loop:exact+mest:cauchy");
    SolveParams solve;
    solve.strategy = strategy;
    const Result<Solution> plain = solve_pose_graph(g, solve);
    ASSERT_TRUE(plain.ok()) << plain.status().to_string();

    ClosureAuditParams params;
    params.loop_closure_loss = loop_closure_loss(strategy, g);
    const Result<ClosureAudit> audit = audit_closures(g, plain->poses, plain->kept, params);
    ASSERT_TRUE(audit.ok()) << audit.status().to_string();
    ASSERT_EQ(audit->rejected, std::vector<std::size_t>{wrong_edge}) << (planar ? "2D" : "3D");
    const auto at = std::find(audit->candidates.begin(), audit->candidates.end(), wrong_edge);
    ASSERT_NE(at, audit->candidates.end());
    EXPECT_GE(static_cast<std::size_t>(at - audit->candidates.begin()), audit->growing)
        << "a local candidate, not one that grew with the window";
    ASSERT_EQ(audit->statistic.size(), audit->candidates.size());
    EXPECT_GT(audit->statistic[static_cast<std::size_t>(at - audit->candidates.begin())],
              audit->local_threshold);
    EXPECT_GT(audit->local_threshold, audit->threshold) << "family-wise: above the per-closure";
    expect_audit_removes_only(g, wrong_edge, planar ? "2D" : "3D");
  }
}

}  // namespace
}  // namespace concord::pose_graph

namespace concord::pose_graph {
namespace {

// A wrong closure into the free end of a trajectory (no closure among its last 50 poses, and
// their odometry stated 100x looser still, as w20000's 0.2 rad), which the kept-closure optimum
// satisfies by swinging that end. That breaks the correct closure into the same end, which the
// strategy then rejected (given here as the kept set), and nothing kept resists the swing: the
// wrong closure's leave-one-out statistic over the kept closures is tiny and the audit keeps it.
// With the rejected closures in the cost under the kernel, removing the wrong one pays (the
// other closes again): the audit removes it and no other closure.
TEST(ClosureAudit, RejectedClosuresInTheCostExposeASwingingWrongClosure) {
  for (const bool planar : {true, false}) {
    Synthetic s = make_synthetic(300, 40, planar, 41);
    const long long tail = 250, last = 299;
    std::erase_if(s.data.edges, [&](const io::PoseGraphEdge& e) {
      return e.to != e.from + 1 && (e.from >= tail || e.to >= tail);
    });
    for (io::PoseGraphEdge& e : s.data.edges) {
      e.information *= 0.01;  // stated sigma 10x
      if (e.to == e.from + 1 && e.from >= tail) e.information *= 0.01;
    }
    io::PoseGraphEdge correct = s.data.edges.back();
    correct.from = 240;
    correct.to = last;
    correct.measurement = s.truth[240].inverse() * s.truth[last];
    s.data.edges.push_back(correct);
    geometry::Vector6d offset = geometry::Vector6d::Zero();
    offset << 3.0, 2.0, 0.0, 0.0, 0.0, 0.6;
    s.data.edges.push_back(wrong_closure(s, 20, last, offset));
    const PoseGraph g = *make_pose_graph(s.data);
    const std::size_t wrong_edge = g.edges.size() - 1, rejected_edge = g.edges.size() - 2;
    std::vector<std::size_t> kept;
    for (const std::size_t c : g.loop_closures) {
      if (c != rejected_edge) kept.push_back(c);
    }
    const OptimizeParams full = cauchy_to_convergence(g);
    const RobustLoss cauchy = *full.loop_closure_loss;
    const Result<OptimizeResult> solution = optimize(g, s.truth, *kept_edge_weights(g, kept), full);
    ASSERT_TRUE(solution.ok());
    const std::vector<double> errors = edge_errors(g, solution->poses);
    ASSERT_LT(errors[wrong_edge], 0.1) << "the kept optimum satisfies the wrong closure";
    ASSERT_LT(cauchy.weight(errors[rejected_edge]), 0.5)
        << "and breaks the correct one: the strategy's rule would not keep it";

    ClosureAuditParams params;
    params.loop_closure_loss = cauchy;
    params.rejected_in_cost = false;
    const Result<ClosureAudit> kept_only = audit_closures(g, solution->poses, kept, params);
    ASSERT_TRUE(kept_only.ok()) << kept_only.status().to_string();
    EXPECT_TRUE(kept_only->rejected.empty()) << "the case the rejected closures are for";
    params.rejected_in_cost = true;
    const Result<ClosureAudit> audit = audit_closures(g, solution->poses, kept, params);
    ASSERT_TRUE(audit.ok()) << audit.status().to_string();
    EXPECT_EQ(audit->rejected, std::vector<std::size_t>{wrong_edge}) << (planar ? "2D" : "3D");

    // The windowed statistic in the larger cost, with a window over the whole trajectory, is
    // the global one of that cost (brute force: both sides optimised in full).
    LeaveOneOutParams whole;
    whole.window = g.num_poses();
    whole.max_iterations = 500;
    whole.loop_closure_loss = cauchy;
    whole.rejected_in_cost = {rejected_edge};
    const Result<std::vector<double>> windowed =
        windowed_leave_one_out(g, solution->poses, kept, {wrong_edge}, whole);
    ASSERT_TRUE(windowed.ok()) << windowed.status().to_string();
    std::vector<double> weights = *kept_edge_weights(g, kept);
    weights[rejected_edge] = 1.0;
    const double global = global_leave_one_out(g, solution->poses, wrong_edge, weights, full);
    EXPECT_NEAR((*windowed)[0], global, 1e-6 * std::max(1.0, global));
    EXPECT_GT(global, 10.0 * audit->threshold);
  }
}

}  // namespace
}  // namespace concord::pose_graph
