#include <gtest/gtest.h>

#include "concord/core/consistency_graph.h"
#include "concord/core/euclidean_invariant.h"
#include "support/test_support.h"

namespace concord {
namespace {

TEST(ConsistencyGraph, EdgesAreSymmetric) {
  ConsistencyGraph g(70);  // spans two words per row
  g.add_edge(0, 69);
  g.add_edge(63, 64);
  g.add_edge(5, 5);  // self-loop ignored
  EXPECT_TRUE(g.has_edge(69, 0));
  EXPECT_TRUE(g.has_edge(64, 63));
  EXPECT_FALSE(g.has_edge(5, 5));
  EXPECT_EQ(g.num_edges(), 2u);
  EXPECT_EQ(g.degree(0), 1u);
  EXPECT_EQ(g.neighbors(63), std::vector<std::size_t>{64});
  EXPECT_EQ(g.words_per_row(), 2u);
  EXPECT_NEAR(g.density(), 2.0 / (70.0 * 69.0 / 2.0), 1e-15);
}

TEST(ConsistencyGraph, IsClique) {
  ConsistencyGraph g(4);
  g.add_edge(0, 1);
  g.add_edge(1, 2);
  g.add_edge(0, 2);
  EXPECT_TRUE(g.is_clique({0, 1, 2}));
  EXPECT_TRUE(g.is_clique({}));
  EXPECT_TRUE(g.is_clique({3}));
  EXPECT_FALSE(g.is_clique({0, 1, 3}));
  EXPECT_FALSE(g.is_clique({0, 0}));  // repeated vertex
  EXPECT_FALSE(g.is_clique({0, 9}));  // out of range
}

class RandomPoints : public PairwiseInvariant {
 public:
  explicit RandomPoints(std::size_t n, std::uint64_t seed) {
    Rng rng(seed);
    for (std::size_t i = 0; i < n; ++i) value_.push_back(rng.uniform());
  }
  std::size_t size() const override { return value_.size(); }
  std::string name() const override { return "random-points"; }
  double score(std::size_t i, std::size_t j) const override {
    return std::abs(value_[i] - value_[j]);
  }
  double threshold() const override { return 0.1; }

 private:
  std::vector<double> value_;
};

// Oracle: the builder's graph equals the pair-by-pair loop over consistent().
void expect_matches_bruteforce(const PairwiseInvariant& inv, const ConsistencyGraph& g) {
  ASSERT_EQ(g.num_vertices(), inv.size());
  for (std::size_t i = 0; i < inv.size(); ++i) {
    for (std::size_t j = 0; j < inv.size(); ++j) {
      ASSERT_EQ(g.has_edge(i, j), i != j && inv.consistent(i, j)) << i << "," << j;
    }
  }
}

TEST(BuildConsistencyGraph, MatchesBruteForceWithDefaultTestRow) {
  for (const std::size_t n : {0u, 1u, 2u, 63u, 64u, 65u, 200u}) {
    const RandomPoints inv(n, n + 1);
    Result<ConsistencyGraph> g = build_consistency_graph(inv, {1});
    ASSERT_TRUE(g.ok());
    expect_matches_bruteforce(inv, *g);
  }
}

TEST(BuildConsistencyGraph, MatchesBruteForceWithEuclidean) {
  Rng rng(3);
  CorrespondenceSet set;
  for (int i = 0; i < 300; ++i) {
    set.add({rng.uniform(), rng.uniform(), rng.uniform()},
            {rng.uniform(), rng.uniform(), rng.uniform()});
  }
  Result<EuclideanInvariant> inv = EuclideanInvariant::create(set, {0.05});
  ASSERT_TRUE(inv.ok());
  Result<ConsistencyGraph> g = build_consistency_graph(*inv, {1});
  ASSERT_TRUE(g.ok());
  expect_matches_bruteforce(*inv, *g);
}

TEST(BuildConsistencyGraph, IdenticalForAnyThreadCount) {
  const RandomPoints inv(1000, 9);
  Result<ConsistencyGraph> reference = build_consistency_graph(inv, {1});
  ASSERT_TRUE(reference.ok());
  for (const int threads : {0, 2, 3, 7}) {
    Result<ConsistencyGraph> g = build_consistency_graph(inv, {threads});
    ASSERT_TRUE(g.ok());
    for (std::size_t v = 0; v < inv.size(); ++v) {
      for (std::size_t k = 0; k < g->words_per_row(); ++k) {
        ASSERT_EQ(g->row(v)[k], reference->row(v)[k]) << "threads " << threads;
      }
    }
  }
}

TEST(BuildConsistencyGraph, RejectsNegativeThreads) {
  const RandomPoints inv(10, 1);
  EXPECT_EQ(build_consistency_graph(inv, {-2}).status().code(), StatusCode::kInvalidArgument);
}

TEST(BuildConsistencyGraph, MemoryIsOneBitPerPair) {
  const ConsistencyGraph g(10000);
  // N^2 / 8 bytes (rows padded to 64 bits): 10000 * 157 words * 8 bytes.
  EXPECT_EQ(g.memory_bytes(), 10000u * 157u * 8u);
}

}  // namespace
}  // namespace concord
