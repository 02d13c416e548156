#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "concord/solvers/boost_graph_view.h"
#include "concord/solvers/degeneracy.h"
#include "support/test_support.h"

namespace concord::solvers {
namespace {

TEST(Degeneracy, CoreNumbersMatchBoost) {
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const std::size_t n = 1 + seed * 3;
    const double p = 0.05 + 0.9 * ((seed * 37) % 100) / 100.0;
    const ConsistencyGraph g = test::random_graph(n, p, seed);
    const Degeneracy d = compute_degeneracy(g);
    EXPECT_EQ(d.core_number, boost_core_numbers(g)) << "seed " << seed;
    EXPECT_EQ(d.max_core, *std::max_element(d.core_number.begin(), d.core_number.end()));
  }
}

TEST(Degeneracy, RemovalOrderIsSmallestLastPermutation) {
  const ConsistencyGraph g = test::random_graph(150, 0.3, 7);
  const Degeneracy d = compute_degeneracy(g);
  std::vector<std::size_t> sorted = d.removal_order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);
  // Each removed vertex has at most max_core neighbours among those removed after it.
  std::vector<std::size_t> position(150);
  for (std::size_t k = 0; k < 150; ++k) position[d.removal_order[k]] = k;
  for (std::size_t v = 0; v < 150; ++v) {
    std::size_t later = 0;
    for (const std::size_t u : g.neighbors(v)) later += position[u] > position[v];
    EXPECT_LE(later, d.core_number[v]);
  }
}

// A core ordering, checked step by step by brute force: core numbers equal Boost's, never
// decrease along the removal order, and each vertex has at most its core number of neighbours
// among those not yet removed.
void expect_core_ordering(const ConsistencyGraph& g, const Degeneracy& d, const std::string& what) {
  const std::size_t n = g.num_vertices();
  ASSERT_EQ(d.removal_order.size(), n) << what;
  EXPECT_EQ(d.core_number, boost_core_numbers(g)) << what;
  std::vector<bool> left(n, true);
  std::size_t previous_core = 0;
  for (const std::size_t v : d.removal_order) {
    ASSERT_TRUE(left[v]) << what;
    std::size_t degree = 0;
    for (const std::size_t x : g.neighbors(v)) degree += left[x];
    EXPECT_LE(degree, d.core_number[v]) << what;
    EXPECT_GE(d.core_number[v], previous_core) << what;
    previous_core = d.core_number[v];
    left[v] = false;
  }
}

constexpr DegeneracyQueue kAllQueues[] = {DegeneracyQueue::kAuto, DegeneracyQueue::kByDegree,
                                          DegeneracyQueue::kByComplementDegree};

// Sparse graphs (degree bins) and dense ones (complement bins), each with either queue (the
// exact solver runs both).
TEST(Degeneracy, RemovalOrderIsACoreOrderingSparseAndDense) {
  int near_complete = 0;  // graphs ordered over the complement (average complement degree <= 32)
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const std::size_t n = 1 + seed % 7 * 23;
    const double p = seed % 2 == 0 ? 0.2 + 0.01 * seed : 0.55 + 0.007 * seed;
    const ConsistencyGraph g = test::random_graph(n, p, seed);
    near_complete += n * (n - 1) - 2 * g.num_edges() <= 32 * n;
    EXPECT_EQ(default_degeneracy_queue(g), n * (n - 1) - 2 * g.num_edges() <= 32 * n
                                               ? DegeneracyQueue::kByComplementDegree
                                               : DegeneracyQueue::kByDegree);
    for (const DegeneracyQueue queue : kAllQueues) {
      expect_core_ordering(g, compute_degeneracy(g, queue), "seed " + std::to_string(seed));
    }
  }
  EXPECT_GE(near_complete, 15);
}

// PCM's graphs: a large clique of mutually consistent matches among sparser outliers. The
// peeling stops once what is left is a clique; the order and cores must be those of a full
// peeling. Most of these graphs end in the planted clique, so the stop is exercised.
TEST(Degeneracy, PlantedCliqueEndsTheOrder) {
  int ends_in_planted_clique = 0;
  for (std::uint64_t seed = 0; seed < 24; ++seed) {
    const std::size_t n =
        60 + 10 * (seed % 5);  // 11 is coprime with every n: 11 a % n is a bijection
    const std::size_t clique_size = 10 + (seed * 7) % (n - 20);
    ConsistencyGraph g = test::random_graph(n, 0.1 + 0.03 * (seed % 10), seed);
    for (std::size_t a = 0; a < clique_size; ++a) {
      for (std::size_t b = a + 1; b < clique_size; ++b) g.add_edge(11 * a % n, 11 * b % n);
    }
    for (const DegeneracyQueue queue : kAllQueues) {
      const Degeneracy d = compute_degeneracy(g, queue);
      expect_core_ordering(g, d, "seed " + std::to_string(seed));
      const std::vector<std::size_t> tail(d.removal_order.begin() + d.clique_tail_start,
                                          d.removal_order.end());
      EXPECT_TRUE(g.is_clique(tail)) << "seed " << seed;
      ends_in_planted_clique += tail.size() >= clique_size;
    }
  }
  EXPECT_GE(ends_in_planted_clique, 36);  // of 72
}

// The two queues break ties differently (which is why the exact solver runs both): on a
// regular graph every removal is a tie, and the orders differ.
TEST(Degeneracy, QueuesBreakTiesDifferently) {
  const std::size_t n = 40;
  ConsistencyGraph ring(n);  // each vertex adjacent to the 3 nearest on either side
  for (std::size_t v = 0; v < n; ++v) {
    for (std::size_t k = 1; k <= 3; ++k) ring.add_edge(v, (v + k) % n);
  }
  const Degeneracy by_degree = compute_degeneracy(ring, DegeneracyQueue::kByDegree);
  const Degeneracy by_complement = compute_degeneracy(ring, DegeneracyQueue::kByComplementDegree);
  EXPECT_EQ(by_degree.core_number, by_complement.core_number);
  EXPECT_NE(by_degree.removal_order, by_complement.removal_order);
}

TEST(Degeneracy, TailIsAClique) {
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const ConsistencyGraph g = test::random_graph(40, 0.7, seed);
    const Degeneracy d = compute_degeneracy(g);
    const std::vector<std::size_t> tail(d.removal_order.begin() + d.clique_tail_start,
                                        d.removal_order.end());
    EXPECT_TRUE(g.is_clique(tail));
    EXPECT_FALSE(tail.empty());
  }
}

TEST(BoostGraphView, SameEdges) {
  const ConsistencyGraph g = test::random_graph(90, 0.2, 3);
  const BoostGraph b = to_boost_graph(g);
  EXPECT_EQ(boost::num_vertices(b), 90u);
  EXPECT_EQ(boost::num_edges(b), g.num_edges());
  for (auto [it, end] = boost::edges(b); it != end; ++it) {
    EXPECT_TRUE(g.has_edge(boost::source(*it, b), boost::target(*it, b)));
  }
}

}  // namespace
}  // namespace concord::solvers
