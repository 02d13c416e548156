#include <gtest/gtest.h>

#include <algorithm>

#include "concord/core/random.h"
#include "concord/geometry/kdtree.h"

namespace concord::geometry {
namespace {

std::vector<Neighbor> brute_force_knn(const std::vector<Eigen::Vector3d>& points,
                                      const Eigen::Vector3d& q, std::size_t k) {
  std::vector<Neighbor> all;
  for (std::uint32_t i = 0; i < points.size(); ++i)
    all.push_back({i, (points[i] - q).squaredNorm()});
  std::sort(all.begin(), all.end(), [](const Neighbor& a, const Neighbor& b) {
    return a.squared_distance < b.squared_distance ||
           (a.squared_distance == b.squared_distance && a.index < b.index);
  });
  all.resize(std::min(k, all.size()));
  return all;
}

TEST(KdTree, KnnEqualsBruteForce) {
  Rng rng(1);
  for (const std::size_t n : {1u, 5u, 9u, 100u, 2000u}) {
    std::vector<Eigen::Vector3d> points;
    for (std::size_t i = 0; i < n; ++i) {
      // A grid with duplicates and ties as well as random points.
      if (i % 3 == 0) {
        points.emplace_back(std::floor(rng.uniform(0, 5)), std::floor(rng.uniform(0, 5)), 0.0);
      } else {
        points.emplace_back(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-1, 1));
      }
    }
    const KdTree tree(points);
    for (int q = 0; q < 200; ++q) {
      const Eigen::Vector3d query(rng.uniform(-12, 12), rng.uniform(-12, 12), rng.uniform(-2, 2));
      for (const std::size_t k : {1u, 7u, 20u}) {
        const std::vector<Neighbor> got = tree.knn(query, k);
        const std::vector<Neighbor> want = brute_force_knn(points, query, k);
        ASSERT_EQ(got.size(), want.size());
        for (std::size_t i = 0; i < got.size(); ++i) {
          ASSERT_EQ(got[i].index, want[i].index) << "n " << n << " k " << k;
          ASSERT_EQ(got[i].squared_distance, want[i].squared_distance);
        }
      }
      const Neighbor nn = tree.nearest(query);
      EXPECT_EQ(nn.index, brute_force_knn(points, query, 1)[0].index);
      // A hint (any index, near or not, or out of range) never changes the answer, gated or not.
      const auto hint = static_cast<std::uint32_t>(rng.uniform(0, static_cast<double>(n) + 2));
      EXPECT_EQ(tree.nearest(query, std::numeric_limits<double>::infinity(), hint).index, nn.index);
      EXPECT_EQ(tree.nearest(query, std::numeric_limits<double>::infinity(), nn.index).index,
                nn.index);
      const Neighbor gated = tree.nearest(query, 3.0);
      EXPECT_EQ(tree.nearest(query, 3.0, hint).index, gated.index);
    }
  }
}

TEST(KdTree, MemberKnnEqualsBruteForce) {
  // The members' rows are seeded with the previous row's bound: on clustered points with
  // duplicates and exact ties (a grid) they must still equal the brute-force rows exactly.
  Rng rng(2);
  for (const std::size_t n : {1u, 3u, 9u, 20u, 21u, 500u, 3000u}) {
    std::vector<Eigen::Vector3d> points;
    for (std::size_t i = 0; i < n; ++i) {
      if (i % 4 == 0) {
        points.emplace_back(std::floor(rng.uniform(0, 6)), std::floor(rng.uniform(0, 6)), 1.0);
      } else if (i % 4 == 1) {
        points.emplace_back(rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(-3, 3));
      } else {  // a dense cluster beside sparse points: the previous row's radius varies
        points.emplace_back(rng.uniform(5, 6), rng.uniform(5, 6), rng.uniform(0, 0.1));
      }
    }
    const KdTree tree(points);
    for (const std::size_t k : {1u, 8u, 20u}) {
      std::vector<int> visits(n, 0);
      tree.for_each_member_knn(k, [&](std::uint32_t i, const std::vector<Neighbor>& row) {
        ++visits[i];
        const std::vector<Neighbor> want = brute_force_knn(points, points[i], k);
        ASSERT_EQ(row.size(), want.size());
        for (std::size_t j = 0; j < row.size(); ++j) {
          ASSERT_EQ(row[j].index, want[j].index) << "n " << n << " k " << k << " point " << i;
          ASSERT_EQ(row[j].squared_distance, want[j].squared_distance);
        }
      });
      EXPECT_EQ(std::count(visits.begin(), visits.end(), 1), static_cast<long>(n));
    }
  }
  KdTree().for_each_member_knn(5, [](std::uint32_t, const std::vector<Neighbor>&) { FAIL(); });
}

TEST(KdTree, NearestRespectsTheGate) {
  const std::vector<Eigen::Vector3d> points{{0, 0, 0}, {10, 0, 0}};
  const KdTree tree(points);
  EXPECT_EQ(tree.nearest({1, 0, 0}, 2.0).index, 0u);
  EXPECT_EQ(tree.nearest({5, 0, 0}, 2.0).index, UINT32_MAX);
  EXPECT_EQ(KdTree().nearest({0, 0, 0}).index, UINT32_MAX);
  EXPECT_TRUE(KdTree().knn({0, 0, 0}, 3).empty());
}

TEST(KdTree, AllIdenticalPoints) {
  const std::vector<Eigen::Vector3d> points(50, Eigen::Vector3d(1, 2, 3));
  const KdTree tree(points);
  const std::vector<Neighbor> got = tree.knn({0, 0, 0}, 5);
  ASSERT_EQ(got.size(), 5u);
  for (std::uint32_t i = 0; i < 5; ++i) EXPECT_EQ(got[i].index, i);  // ties -> smaller index
}

}  // namespace
}  // namespace concord::geometry
