#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "concord/io/time_order.h"

namespace concord::io {
namespace {

TEST(TimeOrder, OrdersByTimeNotByPosition) {
  const TimeOrder result = order_by_time({10.0, 9.5, 100.0, -1.0});
  EXPECT_FALSE(result.tie.has_value());
  EXPECT_EQ(result.order, (std::vector<std::size_t>{3, 1, 0, 2}));
}

TEST(TimeOrder, EmptyAndSingleItems) {
  EXPECT_TRUE(order_by_time({}).order.empty());
  const TimeOrder one = order_by_time({4.0});
  EXPECT_EQ(one.order, (std::vector<std::size_t>{0}));
  EXPECT_FALSE(one.tie.has_value());
}

TEST(TimeOrder, NamesBothItemsOfATie) {
  const TimeOrder result = order_by_time({3.0, 1.0, 2.0, 1.0});
  ASSERT_TRUE(result.tie.has_value());
  // Stable: the earlier position of the two equal times comes first in time order.
  EXPECT_EQ(*result.tie, (std::pair<std::size_t, std::size_t>{3, 1}));
}

// Against an independent oracle: a permutation of distinct times comes back as the inverse
// permutation, whatever the shuffle.
TEST(TimeOrder, InvertsAShuffle) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::size_t> rank(50);
    for (std::size_t i = 0; i < rank.size(); ++i) rank[i] = i;
    std::shuffle(rank.begin(), rank.end(), rng);
    std::vector<double> times;
    for (const std::size_t r : rank) times.push_back(0.1 * double(r));
    const TimeOrder result = order_by_time(times);
    ASSERT_FALSE(result.tie.has_value());
    for (std::size_t k = 0; k < result.order.size(); ++k) EXPECT_EQ(rank[result.order[k]], k);
  }
}

}  // namespace
}  // namespace concord::io
