#include <gtest/gtest.h>

#include "concord/core/random.h"
#include "concord/geometry/se3.h"
#include "concord/geometry/umeyama.h"

namespace concord::geometry {
namespace {

struct Pairs {
  std::vector<Eigen::Vector3d> src, dst;
  Similarity truth;
};

Pairs random_pairs(std::uint64_t seed, int n, double scale) {
  Rng rng(seed);
  Pairs p;
  p.truth.scale = scale;
  p.truth.rotation = so3_exp({rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)});
  p.truth.translation = {rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)};
  for (int i = 0; i < n; ++i) {
    p.src.emplace_back(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    p.dst.push_back(p.truth.apply(p.src.back()));
  }
  return p;
}

TEST(Umeyama, RecoversExactSimilarities) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const Pairs p =
        random_pairs(seed, 3 + static_cast<int>(seed % 10), 0.2 + 0.1 * static_cast<double>(seed));
    const Result<Similarity> s = umeyama(p.src, p.dst, true);
    ASSERT_TRUE(s.ok());
    EXPECT_NEAR(s->scale, p.truth.scale, 1e-9);
    EXPECT_LT(rotation_distance(s->rotation, p.truth.rotation), 1e-9);
    EXPECT_LT((s->translation - p.truth.translation).norm(), 1e-8);
    EXPECT_NEAR(s->rotation.determinant(), 1.0, 1e-12);
  }
}

TEST(Umeyama, WeightsActLikeRepetitionAndZeroIgnores) {
  Pairs p = random_pairs(7, 8, 1.0);
  Rng rng(1);
  for (Eigen::Vector3d& q : p.dst)
    q += 0.05 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
  // Weight 2 on pair 0 == pair 0 listed twice.
  std::vector<double> w(p.src.size(), 1.0);
  w[0] = 2.0;
  Pairs repeated = p;
  repeated.src.push_back(p.src[0]);
  repeated.dst.push_back(p.dst[0]);
  const Similarity a = *umeyama(p.src, p.dst, true, w);
  const Similarity b = *umeyama(repeated.src, repeated.dst, true);
  EXPECT_LT(rotation_distance(a.rotation, b.rotation), 1e-12);
  EXPECT_NEAR(a.scale, b.scale, 1e-12);
  // A gross outlier with weight 0 changes nothing.
  Pairs with_outlier = p;
  with_outlier.src.push_back({0, 0, 0});
  with_outlier.dst.push_back({100, -100, 50});
  std::vector<double> w0(with_outlier.src.size(), 1.0);
  w0.back() = 0.0;
  const Similarity c = *umeyama(with_outlier.src, with_outlier.dst, false, w0);
  const Similarity d = *umeyama(p.src, p.dst, false);
  EXPECT_LT(rotation_distance(c.rotation, d.rotation), 1e-12);
  EXPECT_LT((c.translation - d.translation).norm(), 1e-12);
}

TEST(Umeyama, ReflectedDataStillGiveARotation) {
  Pairs p = random_pairs(3, 10, 1.0);
  for (Eigen::Vector3d& q : p.dst) q.z() = -q.z();  // a mirror image: best proper rotation
  const Result<Similarity> s = umeyama(p.src, p.dst, false);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s->rotation.determinant(), 1.0, 1e-12);
}

TEST(Umeyama, BadInput) {
  const Pairs p = random_pairs(2, 5, 1.0);
  EXPECT_EQ(umeyama({p.src[0], p.src[1]}, {p.dst[0], p.dst[1]}, false).status().code(),
            StatusCode::kTooFewCorrespondences);
  EXPECT_EQ(umeyama(p.src, {p.dst[0]}, false).status().code(), StatusCode::kInvalidInput);
  const std::vector<Eigen::Vector3d> same(4, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(
      umeyama(
          same,
          p.dst.size() >= 4 ? std::vector<Eigen::Vector3d>(p.dst.begin(), p.dst.begin() + 4) : same,
          false)
          .status()
          .code(),
      StatusCode::kDegenerate);
  EXPECT_EQ(umeyama(p.src, p.dst, false, {1, 1, 1, 1, -1}).status().code(),
            StatusCode::kInvalidInput);
  EXPECT_EQ(umeyama(p.src, p.dst, false, {1, 1, 0, 0, 0}).status().code(),
            StatusCode::kTooFewCorrespondences);
}

}  // namespace
}  // namespace concord::geometry
