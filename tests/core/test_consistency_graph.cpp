#include <gtest/gtest.h>

#include <utility>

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

// symmetrize_from_upper (by 64 x 64 bit-block transposes) against the definition, bit by bit:
// every set bit (i, j) with j > i is mirrored to (j, i), bits below the diagonal stay, nothing
// else changes. Sizes across word boundaries (1-200 vertices), random densities, some bits set
// below the diagonal beforehand.
TEST(ConsistencyGraph, SymmetrizeFromUpperMirrorsEveryUpperBit) {
  Rng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 1 + rng.below(200);
    const double upper = rng.uniform(), lower = trial % 4 == 0 ? 0.1 : 0.0;
    ConsistencyGraph g(n);
    std::vector<std::vector<bool>> expected(n, std::vector<bool>(n, false));
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        if (i == j || rng.uniform() >= (j > i ? upper : lower)) continue;
        g.mutable_row(i)[j >> 6] |= std::uint64_t{1} << (j & 63);
        expected[i][j] = true;
        if (j > i) expected[j][i] = true;
      }
    }
    g.symmetrize_from_upper();
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        ASSERT_EQ(g.has_edge(i, j), expected[i][j]) << "trial " << trial << " n " << n;
      }
      // Padding bits past n stay clear.
      const std::uint64_t last = g.row(i)[g.words_per_row() - 1];
      if (n % 64 != 0) {
        ASSERT_EQ(last >> (n % 64), 0u) << "trial " << trial;
      }
    }
  }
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

// The bitset test against pairwise lookups, on random graphs over several words per row with
// random subsets (cliques grown greedily, and the same with one vertex swapped for another).
TEST(ConsistencyGraph, IsCliqueEqualsPairwiseCheck) {
  Rng rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = 1 + rng.below(200);
    const ConsistencyGraph g = test::random_graph(n, 0.5 + 0.5 * rng.uniform(), trial);
    std::vector<std::size_t> subset;
    for (std::size_t v = rng.below(n); v < n; v += 1 + rng.below(4)) {
      bool adjacent = true;
      for (const std::size_t u : subset) adjacent = adjacent && g.has_edge(u, v);
      if (adjacent || trial % 3 == 0) subset.push_back(v);
    }
    if (trial % 5 == 0 && !subset.empty()) subset[rng.below(subset.size())] = rng.below(n);
    bool pairwise = true;
    for (std::size_t a = 0; a < subset.size(); ++a) {
      for (std::size_t b = a + 1; b < subset.size(); ++b) {
        pairwise = pairwise && subset[a] != subset[b] && g.has_edge(subset[a], subset[b]);
      }
    }
    ASSERT_EQ(g.is_clique(subset), pairwise) << "trial " << trial;
  }
}

class RandomPoints : public PairwiseInvariant {
 public:
  explicit RandomPoints(std::size_t n, std::uint64_t seed) {
    Rng rng(seed);
    for (std::size_t i = 0; i < n; ++i) value_.push_back(rng.uniform());
  }
  explicit RandomPoints(std::vector<double> values) : value_(std::move(values)) {}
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

// An ICP-like change of the set: some correspondences leave, new ones arrive, the rest persist
// (in shuffled order too, or in a few long runs as between ICP iterations); the updated graph must
// equal a fresh build, for any thread count, with the default test_row and with the Euclidean
// invariant's vectorised one.
TEST(UpdateConsistencyGraph, EqualsAFreshBuild) {
  Rng rng(17);
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t n = 1 + rng.below(trial % 2 ? 190 : 400);
    std::vector<Eigen::Vector3d> p, q;
    for (std::size_t i = 0; i < n; ++i) {
      p.emplace_back(rng.uniform(), rng.uniform(), rng.uniform());
      q.push_back(p.back() + 0.03 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()));
    }
    std::vector<std::size_t> keep;  // indices of the earlier set that persist
    for (std::size_t i = 0; i < n; ++i) {
      if (rng.uniform() < (trial % 2 ? 0.8 : 0.97)) keep.push_back(i);  // few long runs
    }
    if (trial % 3 == 0) {
      for (std::size_t i = keep.size(); i > 1; --i) std::swap(keep[i - 1], keep[rng.below(i)]);
    }
    std::vector<std::size_t> previous_vertex;
    CorrespondenceSet before, after;
    std::vector<double> values_before, values_after;
    for (std::size_t i = 0; i < n; ++i) {
      before.add(p[i], q[i]);
      values_before.push_back(p[i].x());
    }
    for (const std::size_t i : keep) {
      while (rng.uniform() < (trial % 2 ? 0.2 : 0.03)) {  // a new correspondence
        after.add({rng.uniform(), rng.uniform(), rng.uniform()},
                  {rng.uniform(), rng.uniform(), rng.uniform()});
        values_after.push_back(rng.uniform());
        previous_vertex.push_back(kNewVertex);
      }
      after.add(p[i], q[i]);
      values_after.push_back(p[i].x());
      previous_vertex.push_back(i);
    }
    const RandomPoints values_earlier(values_before), values_now(values_after);
    const Result<EuclideanInvariant> euclid_earlier = EuclideanInvariant::create(before, {0.05});
    const Result<EuclideanInvariant> euclid_now = EuclideanInvariant::create(after, {0.05});
    ASSERT_TRUE(euclid_earlier.ok() && euclid_now.ok());
    const std::vector<std::pair<const PairwiseInvariant*, const PairwiseInvariant*>> invariants{
        {&values_earlier, &values_now}, {&*euclid_earlier, &*euclid_now}};
    for (const auto& [earlier, now] : invariants) {
      const Result<ConsistencyGraph> previous = build_consistency_graph(*earlier, {1});
      const Result<ConsistencyGraph> fresh = build_consistency_graph(*now, {1});
      ASSERT_TRUE(previous.ok() && fresh.ok());
      for (const int threads : {1, 3}) {
        const Result<ConsistencyGraph> updated =
            update_consistency_graph(*now, *previous, previous_vertex, {threads});
        ASSERT_TRUE(updated.ok()) << updated.status().to_string();
        // A persisting pair keeps its earlier verdict. The Euclidean invariant tests in float
        // about the set's centroid, which moves with the set, so a fresh build may round a pair
        // within ~1e-7 of the threshold the other way; anywhere else the two graphs are equal.
        for (std::size_t v = 0; v < now->size(); ++v) {
          for (std::size_t u = 0; u < now->size(); ++u) {
            if (updated->has_edge(v, u) == fresh->has_edge(v, u)) continue;
            const std::size_t pv = previous_vertex[v], pu = previous_vertex[u];
            ASSERT_TRUE(pv != kNewVertex && pu != kNewVertex) << "trial " << trial << " v " << v;
            EXPECT_EQ(updated->has_edge(v, u), previous->has_edge(pv, pu));
            EXPECT_NEAR(now->score(v, u), now->threshold(), 1e-6)
                << "trial " << trial << " pair " << v << ", " << u;
          }
        }
      }
    }
  }
}

TEST(UpdateConsistencyGraph, RejectsABadVertexMap) {
  const RandomPoints earlier(10, 1), now(4, 2);
  const Result<ConsistencyGraph> previous = build_consistency_graph(earlier, {1});
  ASSERT_TRUE(previous.ok());
  const auto code = [&](const std::vector<std::size_t>& map) {
    return update_consistency_graph(now, *previous, map, {1}).status().code();
  };
  EXPECT_EQ(code({0, 1, 2, kNewVertex}), StatusCode::kOk);
  EXPECT_EQ(code({0, 1, 2}), StatusCode::kInvalidArgument);              // wrong size
  EXPECT_EQ(code({0, 1, 2, 10}), StatusCode::kInvalidArgument);          // past the earlier graph
  EXPECT_EQ(code({0, 1, 1, kNewVertex}), StatusCode::kInvalidArgument);  // used twice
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
