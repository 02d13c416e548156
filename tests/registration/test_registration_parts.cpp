// The pieces of correspondence registration against independent oracles: brute-force maximum
// consensus for the scale, RANSAC and every strategy on known answers, covariance against Monte
// Carlo, the file formats, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "concord/core/random.h"
#include "concord/geometry/se3.h"
#include "concord/registration/correspondence_io.h"
#include "concord/registration/ransac.h"
#include "concord/registration/refine.h"
#include "concord/registration/registration.h"
#include "concord/registration/scale_estimation.h"
#include "concord/registration/scale_search.h"
#include "concord/registration/synthetic.h"

namespace concord::registration {
namespace {

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "/concord_registration_" + name;
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// Brute force: the deepest point of closed intervals is one of their lower ends.
std::size_t brute_force_depth(const CorrespondenceSet& set, double b) {
  std::vector<std::pair<double, double>> intervals;
  for (std::size_t i = 0; i < set.size(); ++i) {
    for (std::size_t j = i + 1; j < set.size(); ++j) {
      const double dp = (set.source[i] - set.source[j]).norm();
      if (!(dp > 0.0)) continue;
      const double dq = (set.target[i] - set.target[j]).norm();
      intervals.push_back({std::max(0.0, (dq - 2 * b) / dp), (dq + 2 * b) / dp});
    }
  }
  std::size_t best = 0;
  for (const auto& candidate : intervals) {
    std::size_t depth = 0;
    for (const auto& iv : intervals)
      depth += iv.first <= candidate.first && candidate.first <= iv.second;
    best = std::max(best, depth);
  }
  return best;
}

std::size_t depth_at(const CorrespondenceSet& set, double b, double s) {
  std::size_t depth = 0;
  for (std::size_t i = 0; i < set.size(); ++i) {
    for (std::size_t j = i + 1; j < set.size(); ++j) {
      const double dp = (set.source[i] - set.source[j]).norm();
      const double dq = (set.target[i] - set.target[j]).norm();
      depth += dp > 0.0 && std::max(0.0, (dq - 2 * b) / dp) <= s && s <= (dq + 2 * b) / dp;
    }
  }
  return depth;
}

TEST(ScaleEstimation, SupportEqualsBruteForceMaximumConsensus) {
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    SyntheticCorrespondenceParams gen;
    gen.num_correspondences = 12 + seed % 20;
    gen.outlier_ratio = 0.1 * static_cast<double>(seed % 9);
    gen.scale = 0.3 + 0.1 * static_cast<double>(seed % 25);
    gen.noise_sigma_m = 0.005;
    gen.seed = seed;
    const SyntheticCorrespondences data = *make_synthetic_correspondences(gen);
    const double b = 0.02;
    const Result<ScaleEstimate> s = estimate_scale(data.set, b);
    ASSERT_TRUE(s.ok()) << s.status().to_string();
    EXPECT_EQ(s->support, brute_force_depth(data.set, b)) << "seed " << seed;
    EXPECT_EQ(depth_at(data.set, b, s->scale), s->support) << "seed " << seed;
  }
}

TEST(ScaleEstimation, CandidatesAreSeparateAndOrdered) {
  SyntheticCorrespondenceParams gen;
  gen.num_correspondences = 200;
  gen.outlier_ratio = 0.5;
  gen.scale = 1.9;
  gen.seed = 3;
  const SyntheticCorrespondences data = *make_synthetic_correspondences(gen);
  const Result<std::vector<ScaleEstimate>> c = scale_candidates(data.set, 0.05, 4);
  ASSERT_TRUE(c.ok());
  ASSERT_GE(c->size(), 2u);
  // Voting resolves the scale to the intersection of the intervals (a few % here); the joint
  // closed form and refinement on the clique then fix it (end-to-end check below).
  EXPECT_NEAR(c->front().scale, 1.9, 0.05);
  for (std::size_t k = 1; k < c->size(); ++k) {
    EXPECT_LE((*c)[k].support, (*c)[k - 1].support);
    for (std::size_t m = 0; m < k; ++m) {
      EXPECT_GT(std::abs(std::log((*c)[k].scale / (*c)[m].scale)), 0.05);
    }
  }
  RegistrationParams p;
  p.strategy = *RejectionStrategy::parse("pcm:euclidean:exact");
  p.noise_bound = 0.05;
  p.estimate_scale = true;
  const RegistrationResult r = register_correspondences(data.set, p);
  ASSERT_TRUE(r.status.ok()) << r.status.to_string();
  EXPECT_NEAR(r.estimate.scale, 1.9, 0.005);
  EXPECT_LT(geometry::rotation_distance(r.estimate.rotation, data.T_target_source.linear()), 0.01);
}

TEST(ScaleEstimation, BadInput) {
  CorrespondenceSet one;
  one.add({0, 0, 0}, {1, 1, 1});
  EXPECT_EQ(estimate_scale(one, 0.1).status().code(), StatusCode::kTooFewCorrespondences);
  CorrespondenceSet same;
  for (int i = 0; i < 4; ++i) same.add({1, 2, 3}, {i * 1.0, 0, 0});
  EXPECT_EQ(estimate_scale(same, 0.1).status().code(), StatusCode::kDegenerate);
  EXPECT_EQ(estimate_scale(same, 0.0).status().code(), StatusCode::kInvalidArgument);
}

TEST(ScaleSearch, FindsTheScaleWhereVotingFails) {
  // 1000 correspondences, 95% outliers, scale 1.9: the 1225 inlier pairs are outvoted, but the
  // clique-scored grid finds the scale and the inlier clique.
  SyntheticCorrespondenceParams gen;
  gen.num_correspondences = 1000;
  gen.outlier_ratio = 0.95;
  gen.scale = 1.9;
  gen.noise_sigma_m = 0.002;
  gen.seed = 5;
  gen.attach_covariances = false;
  const SyntheticCorrespondences data = *make_synthetic_correspondences(gen);
  ScaleSearchParams p;
  p.noise_bound = 0.011;
  const Result<ScaleSearchResult> r = search_scale(data.set, p);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_NEAR(r->scale, 1.9, 0.005);
  EXPECT_GT(r->hypotheses, 10u);
  std::size_t true_kept = 0;
  for (const std::size_t i : r->clique) true_kept += data.is_inlier[i];
  EXPECT_EQ(true_kept, data.num_inliers());
  p.log_step = 0.0;
  EXPECT_EQ(search_scale(data.set, p).status().code(), StatusCode::kInvalidArgument);
  p.log_step = 0.02;
  p.solver = "nope";
  EXPECT_EQ(search_scale(data.set, p).status().code(), StatusCode::kInvalidArgument);
}

TEST(Ransac, RecoversMotionAndIsSeeded) {
  SyntheticCorrespondenceParams gen;
  gen.num_correspondences = 300;
  gen.outlier_ratio = 0.6;
  gen.noise_sigma_m = 0.005;
  gen.seed = 11;
  const SyntheticCorrespondences data = *make_synthetic_correspondences(gen);
  RansacParams p;
  p.noise_bound = 0.03;
  p.seed = 5;
  const Result<RansacResult> a = ransac_register(data.set, p);
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  EXPECT_LT(geometry::rotation_distance(a->estimate.rotation, data.T_target_source.linear()), 0.01);
  EXPECT_FALSE(a->hit_iteration_limit);
  // The consensus set: every true inlier (|e| < 6 sigma < bound) and few others.
  std::size_t true_kept = 0;
  for (const std::size_t i : a->inliers) true_kept += data.is_inlier[i];
  EXPECT_EQ(true_kept, data.num_inliers());
  const Result<RansacResult> b = ransac_register(data.set, p);
  EXPECT_EQ(a->inliers, b->inliers);
  EXPECT_EQ(a->iterations, b->iterations);
  // Adaptive stopping: w = 0.4 at 99.9% needs log(0.001) / log(1 - 0.064) = 104.5 draws after
  // the best is found; the count must be near that, far below the cap.
  EXPECT_LT(a->iterations, 1000);
}

TEST(Ransac, ReportsTheIterationLimit) {
  SyntheticCorrespondenceParams gen;
  gen.num_correspondences = 1000;
  gen.outlier_ratio = 0.99;
  gen.seed = 2;
  const SyntheticCorrespondences data = *make_synthetic_correspondences(gen);
  RansacParams p;
  p.noise_bound = 0.05;
  p.max_iterations = 200;
  const Result<RansacResult> r = ransac_register(data.set, p);
  if (r.ok()) {
    EXPECT_TRUE(r->hit_iteration_limit);
    EXPECT_EQ(r->iterations, 200);
  } else {
    EXPECT_EQ(r.status().code(), StatusCode::kTooFewCorrespondences);
  }
}

TEST(Refine, CovarianceMatchesMonteCarloSpread) {
  // 40 fixed source points, target noise sigma = 1 cm: the predicted covariance of
  // [rotation vector, translation] against the spread of 400 noisy re-estimates.
  SyntheticCorrespondenceParams gen;
  gen.num_correspondences = 40;
  gen.outlier_ratio = 0.0;
  gen.noise_sigma_m = 0.0;
  gen.seed = 7;
  const SyntheticCorrespondences clean = *make_synthetic_correspondences(gen);
  geometry::Similarity truth;
  truth.rotation = clean.T_target_source.linear();
  truth.translation = clean.T_target_source.translation();
  const double sigma = 0.01;
  RefineParams params;
  params.isotropic_sigma = sigma;
  Rng rng(99);
  Eigen::Matrix<double, 6, 6> empirical = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::MatrixXd predicted;
  const int draws = 400;
  for (int d = 0; d < draws; ++d) {
    CorrespondenceSet noisy = clean.set;
    noisy.source_covariance.clear();
    noisy.target_covariance.clear();
    for (Eigen::Vector3d& q : noisy.target)
      q += sigma * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    const Result<RefineResult> r = refine_similarity(noisy, {}, truth, params);
    ASSERT_TRUE(r.ok()) << r.status().to_string();
    ASSERT_EQ(r->covariance.rows(), 6);
    if (d == 0) predicted = r->covariance;
    Eigen::Matrix<double, 6, 1> e;
    // Left perturbation: R_est = exp(w) R_true.
    e.head<3>() = geometry::so3_log(r->estimate.rotation * truth.rotation.transpose());
    e.tail<3>() = r->estimate.translation - truth.translation;
    empirical += e * e.transpose() / draws;
  }
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(empirical(k, k) / predicted(k, k), 1.0, 0.25) << "diagonal " << k;
  }
}

TEST(Refine, ScaleIsEstimatedWhenAsked) {
  SyntheticCorrespondenceParams gen;
  gen.num_correspondences = 50;
  gen.outlier_ratio = 0.0;
  gen.scale = 2.5;
  gen.noise_sigma_m = 0.001;
  gen.seed = 4;
  const SyntheticCorrespondences data = *make_synthetic_correspondences(gen);
  RefineParams params;
  params.estimate_scale = true;
  params.isotropic_sigma = 0.001;
  geometry::Similarity start;  // identity, unit scale: far from the truth
  start.rotation = data.T_target_source.linear() * geometry::so3_exp({0.05, -0.03, 0.02});
  const Result<RefineResult> r = refine_similarity(data.set, {}, start, params);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->estimate.scale, 2.5, 1e-3);
  EXPECT_EQ(r->covariance.rows(), 7);
}

TEST(Registration, StrategiesOnTheSameData) {
  // 40% outliers: every strategy that claims robustness must succeed; plain least squares is
  // the control and must not.
  SyntheticCorrespondenceParams gen;
  gen.num_correspondences = 400;
  gen.outlier_ratio = 0.4;
  gen.noise_sigma_m = 0.005;
  gen.seed = 21;
  const SyntheticCorrespondences data = *make_synthetic_correspondences(gen);
  for (const char* name :
       {"pcm:euclidean:exact", "pcm:euclidean:greedy", "pcm:mahalanobis:exact", "ransac", "gnc:tls",
        "gnc:gm", "pcm:euclidean:exact+mest:tukey", "ransac+gnc:tls", "none"}) {
    RegistrationParams p;
    p.strategy = *RejectionStrategy::parse(name);
    p.noise_bound = 0.03;
    const RegistrationResult r = register_correspondences(data.set, p);
    ASSERT_TRUE(r.status.ok()) << name << ": " << r.status.to_string();
    const double rot =
        geometry::rotation_distance(r.estimate.rotation, data.T_target_source.linear());
    if (std::string(name) == "none") {
      EXPECT_GT(rot * 180 / M_PI, 1.0) << "least squares on 40% outliers should fail";
    } else {
      EXPECT_LT(rot * 180 / M_PI, 0.5) << name;
      EXPECT_LT((r.estimate.translation - data.T_target_source.translation()).norm(), 0.01) << name;
    }
  }
}

TEST(Registration, ResultDoesNotDependOnThreads) {
  SyntheticCorrespondenceParams gen;
  gen.num_correspondences = 600;
  gen.outlier_ratio = 0.9;
  gen.seed = 8;
  const SyntheticCorrespondences data = *make_synthetic_correspondences(gen);
  RegistrationParams p;
  p.strategy = *RejectionStrategy::parse("pcm:euclidean:exact");
  p.noise_bound = 0.05;
  p.threads = 1;
  const RegistrationResult a = register_correspondences(data.set, p);
  p.threads = 4;
  const RegistrationResult b = register_correspondences(data.set, p);
  ASSERT_TRUE(a.status.ok() && b.status.ok());
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.estimate.rotation, b.estimate.rotation);
}

TEST(Registration, BadInputGivesStatuses) {
  RegistrationParams p;
  p.strategy = *RejectionStrategy::parse("pcm:euclidean:exact");
  CorrespondenceSet two;
  two.add({0, 0, 0}, {0, 0, 0});
  two.add({1, 0, 0}, {1, 0, 0});
  EXPECT_EQ(register_correspondences(two, p).status.code(), StatusCode::kTooFewCorrespondences);
  CorrespondenceSet line;
  for (int i = 0; i < 10; ++i) line.add({i * 0.1, 0, 0}, {i * 0.1, 1, 0});
  EXPECT_EQ(register_correspondences(line, p).status.code(), StatusCode::kDegenerate);
  CorrespondenceSet nan = line;
  nan.source[3].y() = std::nan("");
  EXPECT_EQ(register_correspondences(nan, p).status.code(), StatusCode::kInvalidInput);
  // Nothing consistent: targets scattered far beyond the noise bound.
  CorrespondenceSet scattered;
  Rng rng(1);
  for (int i = 0; i < 30; ++i) {
    scattered.add({rng.uniform(), rng.uniform(), rng.uniform()},
                  {100 * rng.uniform(), 100 * rng.uniform(), 100 * rng.uniform()});
  }
  p.noise_bound = 1e-6;
  EXPECT_EQ(register_correspondences(scattered, p).status.code(),
            StatusCode::kTooFewCorrespondences);
  p.noise_bound = -1;
  EXPECT_EQ(register_correspondences(line, p).status.code(), StatusCode::kInvalidArgument);
  p.noise_bound = 0.1;
  p.strategy = *RejectionStrategy::parse("pcm:hausdorff:exact");
  EXPECT_EQ(register_correspondences(line, p).status.code(), StatusCode::kInvalidArgument);
  p.strategy = *RejectionStrategy::parse("pcm:euclidean:fastest");
  const RegistrationResult r = register_correspondences(line, p);
  EXPECT_EQ(r.status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status.message().find("exact"), std::string::npos) << r.status.message();
  // Mahalanobis without covariances.
  p.strategy = *RejectionStrategy::parse("pcm:mahalanobis:exact");
  CorrespondenceSet plain;
  for (int i = 0; i < 10; ++i)
    plain.add({rng.uniform(), rng.uniform(), rng.uniform()}, {rng.uniform(), 0, 0});
  EXPECT_FALSE(register_correspondences(plain, p).status.ok());
}

TEST(CorrespondenceFile, ReadsSixEightAndTwentyFourColumns) {
  const std::string six = temp_path("six.txt");
  write_text(six, "# xs ys zs xt yt zt\n0 0 0 1 1 1\n\n1,2,3, 4,5,6\n");
  const Result<CorrespondenceSet> a = read_correspondences(six);
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  ASSERT_EQ(a->size(), 2u);
  EXPECT_EQ(a->target[1], Eigen::Vector3d(4, 5, 6));
  EXPECT_FALSE(a->has_covariances());
  const std::string eight = temp_path("eight.txt");
  write_text(eight, "0 0 0 1 1 1 0.1 0.2\n");
  const Result<CorrespondenceSet> b = read_correspondences(eight);
  ASSERT_TRUE(b.ok());
  EXPECT_NEAR(b->target_covariance[0](1, 1), 0.04, 1e-15);
  // Round trip with full covariances through the writer.
  SyntheticCorrespondenceParams gen;
  gen.num_correspondences = 5;
  const SyntheticCorrespondences data = *make_synthetic_correspondences(gen);
  const std::string full = temp_path("full.txt");
  ASSERT_TRUE(write_correspondences(data.set, full).ok());
  const Result<CorrespondenceSet> c = read_correspondences(full);
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  EXPECT_EQ(c->source, data.set.source);
  EXPECT_EQ(c->target_covariance, data.set.target_covariance);
}

TEST(CorrespondenceFile, ErrorsNameFileAndLine) {
  struct Case {
    const char* text;
    const char* expected;
  };
  for (const Case& c :
       {Case{"0 0 0 1 1 1\n0 0 0 1 1\n", "line 2: 5 numbers"},
        Case{"0 0 0 1 1 1 1\n", "line 1: 7 numbers"},
        Case{"0 0 0 1 x 1\n", "line 1: 'x' is not a number"}, Case{"0 0 nan 1 1 1\n", "not finite"},
        Case{"# only a comment\n", "no correspondences"},
        Case{"0 0 0 1 1 1 -1 0.1\n", "negative standard deviation"}}) {
    const std::string path = temp_path("bad.txt");
    write_text(path, c.text);
    const Result<CorrespondenceSet> r = read_correspondences(path);
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_NE(r.status().message().find(c.expected), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find(path), std::string::npos);
  }
  EXPECT_EQ(read_correspondences("/nonexistent/file.txt").status().code(), StatusCode::kIoError);
}

TEST(CorrespondenceFile, GroundTruthMatrixCarriesTheScale) {
  const std::string path = temp_path("gt.txt");
  write_text(path, "0 -2 0 1\n2 0 0 2\n0 0 2 3\n0 0 0 1\n");
  const Result<geometry::Similarity> s = read_similarity(path);
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  EXPECT_NEAR(s->scale, 2.0, 1e-12);
  EXPECT_NEAR(s->rotation(1, 0), 1.0, 1e-12);
  EXPECT_EQ(s->translation, Eigen::Vector3d(1, 2, 3));
  write_text(path, "1 0 0 0\n0 1 0 0\n0 0 -1 0\n");
  EXPECT_FALSE(read_similarity(path).ok());
  write_text(path, "1 0 0 0\n");
  EXPECT_FALSE(read_similarity(path).ok());
}

TEST(CorrespondenceFile, RowMatchedPointFiles) {
  const std::string src = temp_path("src.txt"), dst = temp_path("dst.ply");
  write_text(src, "0 0 0\n1 0 0\n0 1 0\n");
  write_text(dst,
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
             "property float z\nend_header\n5 5 5\n6 5 5\n5 6 5\n");
  const Result<CorrespondenceSet> set = read_point_pairs(src, dst);
  ASSERT_TRUE(set.ok()) << set.status().to_string();
  EXPECT_EQ(set->target[2], Eigen::Vector3d(5, 6, 5));
  write_text(src, "0 0 0\n1 0 0\n");
  const Result<CorrespondenceSet> bad = read_point_pairs(src, dst);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("equal counts"), std::string::npos);
}

}  // namespace
}  // namespace concord::registration
