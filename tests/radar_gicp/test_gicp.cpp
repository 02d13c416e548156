#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <limits>

#include "concord/core/random.h"
#include "concord/geometry/se3.h"
#include "concord/geometry/voxel_grid.h"
#include "concord/io/pcd.h"
#include "concord/radar_gicp/gicp.h"
#include "support/test_support.h"

namespace concord::radar_gicp {
namespace {

// A corner of a room: floor and two walls, plus a few boxes; seeded.
PointCloud structured_scene(std::uint64_t seed, double noise) {
  Rng rng(seed);
  PointCloud c;
  for (int i = 0; i < 1500; ++i) {
    const double u = rng.uniform(0, 20), v = rng.uniform(-10, 10), h = rng.uniform(0, 4);
    switch (i % 3) {
      case 0:
        c.points.emplace_back(u, v, 0.0);
        break;
      case 1:
        c.points.emplace_back(20.0, v, h);
        break;
      default:
        c.points.emplace_back(u, -10.0 + 0.05 * u, h);
        break;
    }
  }
  for (int b = 0; b < 4; ++b) {
    const Eigen::Vector3d corner(rng.uniform(3, 15), rng.uniform(-6, 6), 0.0);
    for (int i = 0; i < 100; ++i) {
      c.points.push_back(corner +
                         Eigen::Vector3d(rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1)));
    }
  }
  for (Eigen::Vector3d& p : c.points)
    p += noise * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
  return c;
}

PointCloud transformed(const PointCloud& c, const Eigen::Isometry3d& t) {
  PointCloud out = c;
  for (Eigen::Vector3d& p : out.points) p = t * p;
  return out;
}

// The registration landed on `truth` within 1 cm and 0.1 deg, and saw no degeneracy.
void expect_recovered(const GicpResult& r, const Eigen::Isometry3d& truth,
                      const std::string& label) {
  EXPECT_TRUE(r.status.ok() || r.status.code() == StatusCode::kNotConverged)
      << label << ": " << r.status.to_string();
  const Eigen::Isometry3d error = truth.inverse() * r.T_target_source;
  EXPECT_LT(error.translation().norm(), 0.01) << label;
  EXPECT_LT(geometry::rotation_angle(error.linear()), 0.1 * M_PI / 180) << label;
  EXPECT_FALSE(r.degenerate) << label;
}

TEST(Gicp, RecoversAKnownMotionOnAStructuredScene) {
  const PointCloud target = structured_scene(1, 0.01);
  const Eigen::Isometry3d truth =
      Eigen::Translation3d(0.4, -0.3, 0.05) * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ());
  // source = truth^{-1} target (re-noised), so T_target_source = truth.
  const PointCloud source = transformed(structured_scene(1, 0.01), truth.inverse());
  const CovarianceParams cp;
  const Result<PreparedCloud> s = prepare_cloud(source, cp), t = prepare_cloud(target, cp);
  ASSERT_TRUE(s.ok() && t.ok());
  for (const char* strategy :
       {"none", "mest:huber", "gnc:tls", "gnc:gm", "pcm:euclidean:exact:0.1+gnc:tls"}) {
    GicpParams params;
    params.strategy = *RejectionStrategy::parse(strategy);
    const GicpResult r = align(*s, *t, Eigen::Isometry3d::Identity(), params);
    expect_recovered(r, truth, strategy);
    EXPECT_GT(r.inliers.size(), 100u) << strategy;
  }
  // PCM with and without the warm start from the last iteration's clique.
  for (const bool warm : {true, false}) {
    GicpParams params;
    params.strategy = *RejectionStrategy::parse("pcm:euclidean:exact:0.1");
    params.pcm_warm_start = warm;
    const GicpResult r = align(*s, *t, Eigen::Isometry3d::Identity(), params);
    expect_recovered(r, truth, warm ? "pcm warm" : "pcm fresh");
    EXPECT_GT(r.inliers.size(), 100u) << warm;
  }
}

// Every cost variant (registration_cost.h) recovers the motion on the structured scene, with
// and without a robust kernel; a single plane leaves point-to-plane (and GICP) three
// unconstrained directions (in-plane translation, rotation about the normal), which the
// degeneracy report must show.
TEST(Gicp, EveryCostRecoversTheMotionAndPointToPlaneSeesAPlaneIsDegenerate) {
  const PointCloud target = structured_scene(3, 0.01);
  const Eigen::Isometry3d truth =
      Eigen::Translation3d(0.3, -0.2, 0.05) * Eigen::AngleAxisd(0.04, Eigen::Vector3d::UnitZ());
  const PointCloud source = transformed(structured_scene(3, 0.01), truth.inverse());
  const CovarianceParams cp;
  const Result<PreparedCloud> s = prepare_cloud(source, cp), t = prepare_cloud(target, cp);
  ASSERT_TRUE(s.ok() && t.ok());
  for (RegistrationCost cost : {RegistrationCost::kGicp, RegistrationCost::kPointToPlane,
                                RegistrationCost::kPointToPoint}) {
    for (const char* strategy : {"none", "mest:cauchy"}) {
      GicpParams params;
      params.cost = cost;
      params.strategy = *RejectionStrategy::parse(strategy);
      expect_recovered(align(*s, *t, Eigen::Isometry3d::Identity(), params), truth,
                       std::string(to_string(cost)) + " " + strategy);
    }
  }
  Rng rng(4);
  PointCloud plane;
  for (int i = 0; i < 800; ++i) {
    plane.points.emplace_back(rng.uniform(0, 20), rng.uniform(-10, 10), 0.0);
  }
  const Result<PreparedCloud> p = prepare_cloud(plane, cp);
  ASSERT_TRUE(p.ok());
  GicpParams params;
  params.cost = RegistrationCost::kPointToPlane;
  const GicpResult r = align(*p, *p, Eigen::Isometry3d::Identity(), params);
  EXPECT_TRUE(r.degenerate);
  // Exactly three directions carry the information: z, roll, pitch.
  EXPECT_LT(r.hessian_eigenvalues(2), 1e-6 * r.hessian_eigenvalues(5));
  EXPECT_GT(r.hessian_eigenvalues(3), 1e-4 * r.hessian_eigenvalues(5));
}

// Association through the hint's neighbour row must give exactly the k-d tree's answer (index
// and distance, ties by index, the gate inclusive), for hints near and far from the query and
// clouds smaller than k (every row the whole cloud).
TEST(Gicp, HintedNearestEqualsTheTreeSearch) {
  Rng rng(21);
  for (const std::size_t n : {5u, 40u, 1500u}) {
    PointCloud cloud = structured_scene(5, 0.01);
    cloud.points.resize(n);
    for (std::size_t i = 0; i + 1 < n; i += 7) cloud.points[i + 1] = cloud.points[i];  // ties
    const Result<PreparedCloud> prepared = prepare_cloud(cloud, CovarianceParams{});
    ASSERT_TRUE(prepared.ok());
    for (int trial = 0; trial < 3000; ++trial) {
      const auto base = static_cast<std::uint32_t>(rng.below(n));
      // Far, near, and very near the base point (the hint alone decides there).
      const double spread = trial % 3 == 0 ? 2.0 : (trial % 3 == 1 ? 0.05 : 0.002);
      const Eigen::Vector3d query =
          prepared->points[base] +
          rng.uniform(0, spread) * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
      const auto hint = trial % 5 == 0 ? static_cast<std::uint32_t>(rng.below(n)) : base;
      const double gate = trial % 4 == 0 ? 0.02 : 1.0;
      const geometry::Neighbor want = prepared->tree.nearest(query, gate);
      const geometry::Neighbor got = prepared->nearest(query, gate, hint);
      ASSERT_EQ(got.index, want.index) << "n " << n << " trial " << trial;
      ASSERT_EQ(got.squared_distance, want.squared_distance) << "n " << n << " trial " << trial;
    }
  }
}

// A moving object: a dense block seen in both clouds but displaced 0.5 m along x between
// them, inside the association gate. Least squares averages it into the pose; GNC-TLS (and
// PCM before it) must reject it and land on the static scene's motion.
TEST(Gicp, GncRejectsAMovingObjectThatBiasesLeastSquares) {
  PointCloud target = structured_scene(2, 0.01);
  const Eigen::Isometry3d truth =
      Eigen::Translation3d(0.3, 0.2, 0.0) * Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitZ());
  PointCloud source = transformed(structured_scene(2, 0.01), truth.inverse());
  Rng rng(7);
  for (int i = 0; i < 900; ++i) {
    const Eigen::Vector3d p(rng.uniform(8, 11), rng.uniform(-2, 1), rng.uniform(0, 2));
    target.points.push_back(p);
    source.points.push_back(truth.inverse() * (p + Eigen::Vector3d(0.5, 0.0, 0.0)));
  }
  const CovarianceParams cp;
  const Result<PreparedCloud> s = prepare_cloud(source, cp), t = prepare_cloud(target, cp);
  ASSERT_TRUE(s.ok() && t.ok());
  const auto error_of = [&](const char* strategy) {
    GicpParams params;
    params.strategy = *RejectionStrategy::parse(strategy);
    const GicpResult r = align(*s, *t, Eigen::Isometry3d::Identity(), params);
    EXPECT_TRUE(r.status.ok() || r.status.code() == StatusCode::kNotConverged)
        << strategy << ": " << r.status.to_string();
    return (truth.inverse() * r.T_target_source).translation().norm();
  };
  const double plain = error_of("none");
  EXPECT_GT(plain, 0.03) << "the moving block should bias plain GICP";
  // The rejections name the block (its source points are the last 900): inside a dense block
  // most displaced points still find a close neighbour of the block, the rest are rejected,
  // and hardly anything of the static scene is.
  GicpParams gnc;
  gnc.strategy = *RejectionStrategy::parse("gnc:tls");
  const GicpResult r = align(*s, *t, Eigen::Isometry3d::Identity(), gnc);
  const std::size_t block_start = source.points.size() - 900;
  std::size_t in_block = 0;
  for (const std::size_t i : r.rejected) in_block += i >= block_start;
  EXPECT_GT(in_block, 50u) << r.rejected.size() << " rejected";
  EXPECT_GE(in_block, 9 * r.rejected.size() / 10) << "mostly the block";
  for (const std::size_t i : r.inliers) {
    EXPECT_EQ(std::count(r.rejected.begin(), r.rejected.end(), i), 0) << "inlier " << i;
  }
  GicpParams plain_params;
  EXPECT_TRUE(align(*s, *t, Eigen::Isometry3d::Identity(), plain_params).rejected.empty());
  EXPECT_LT(error_of("gnc:tls"), 0.01);
  EXPECT_LT(error_of("gnc:gm"), 0.01);
}

// The real Velodyne pair (shared/data/velodyne_pair): target 251370668, source 251371071,
// relative.txt = T_target_source. Issue #5 target: within 5 cm and 0.6 deg (PCL GICP: 2.6 cm /
// 0.47 deg), voxel 0.25 m as in its PEERS.md, identity initial guess.
TEST(Gicp, VelodynePairWithinTolerance) {
  const Result<PointCloud> target = io::read_pcd(test::shared_data("velodyne_pair/251370668.pcd"));
  const Result<PointCloud> source = io::read_pcd(test::shared_data("velodyne_pair/251371071.pcd"));
  ASSERT_TRUE(target.ok() && source.ok());
  Eigen::Matrix4d truth_m;
  std::ifstream f(test::shared_data("velodyne_pair/relative.txt"));
  for (int i = 0; i < 16; ++i) f >> truth_m(i / 4, i % 4);
  ASSERT_TRUE(f) << "relative.txt";
  Eigen::Isometry3d truth;
  truth.matrix() = truth_m;
  CovarianceParams cp;
  cp.k_neighbors = 20;
  const Result<PreparedCloud> s = prepare_cloud(geometry::voxel_downsample(*source, 0.25), cp);
  const Result<PreparedCloud> t = prepare_cloud(geometry::voxel_downsample(*target, 0.25), cp);
  ASSERT_TRUE(s.ok() && t.ok());
  for (const char* strategy : {"none", "pcm:euclidean:exact", "pcm:mahalanobis:greedy"}) {
    GicpParams params;
    params.strategy = *RejectionStrategy::parse(strategy);
    const GicpResult r = align(*s, *t, Eigen::Isometry3d::Identity(), params);
    ASSERT_TRUE(r.status.ok()) << strategy << ": " << r.status.to_string();
    const Eigen::Isometry3d error = truth.inverse() * r.T_target_source;
    EXPECT_LT(error.translation().norm(), 0.05) << strategy;
    EXPECT_LT(geometry::rotation_angle(error.linear()), 0.6 * M_PI / 180) << strategy;
  }
}

TEST(Gicp, BadInputGivesAStatusNotACrash) {
  const CovarianceParams cp;
  PointCloud tiny;
  tiny.points = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_EQ(prepare_cloud(tiny, cp).status().code(), StatusCode::kTooFewCorrespondences);
  PointCloud with_nan = structured_scene(2, 0.0);
  with_nan.points[10].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(prepare_cloud(with_nan, cp).status().code(), StatusCode::kInvalidInput);
  EXPECT_EQ(prepare_cloud(PointCloud{}, cp).status().code(), StatusCode::kTooFewCorrespondences);

  const Result<PreparedCloud> scene = prepare_cloud(structured_scene(3, 0.01), cp);
  ASSERT_TRUE(scene.ok());
  // Far away: no match inside the gate.
  const Eigen::Isometry3d far(Eigen::Translation3d(500, 0, 0));
  const GicpResult none = align(*scene, *scene, far, GicpParams{});
  EXPECT_EQ(none.status.code(), StatusCode::kTooFewCorrespondences);
  EXPECT_TRUE(none.T_target_source.matrix().allFinite());
  // All points identical: every covariance is the isotropic floor; no crash, finite pose.
  PointCloud same;
  same.points.assign(50, Eigen::Vector3d(1, 2, 3));
  const Result<PreparedCloud> same_prepared = prepare_cloud(same, cp);
  ASSERT_TRUE(same_prepared.ok());
  const GicpResult degenerate =
      align(*same_prepared, *same_prepared, Eigen::Isometry3d::Identity(), GicpParams{});
  EXPECT_TRUE(degenerate.T_target_source.matrix().allFinite());
  EXPECT_TRUE(degenerate.degenerate);
  // Unknown strategy parts are reported.
  GicpParams bad;
  bad.strategy = *RejectionStrategy::parse("pcm:banana:exact");
  EXPECT_NE(align(*scene, *scene, Eigen::Isometry3d::Identity(), bad)
                .status.message()
                .find("unknown invariant 'banana'"),
            std::string::npos);
  bad.strategy = *RejectionStrategy::parse("pcm:euclidean:pmc");
  EXPECT_NE(align(*scene, *scene, Eigen::Isometry3d::Identity(), bad)
                .status.message()
                .find("unknown clique solver 'pmc'"),
            std::string::npos);
  Eigen::Isometry3d nan_guess = Eigen::Isometry3d::Identity();
  nan_guess(0, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(align(*scene, *scene, nan_guess, GicpParams{}).status.code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace concord::radar_gicp
