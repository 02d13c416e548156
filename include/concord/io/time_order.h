// Putting timed items (scans, poses) in time order. A sequence's times increase strictly
// (formats.md), so two items of one time are refused rather than ordered by the input's accident:
// the caller names both in its error.
#pragma once

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

namespace concord::io {

struct TimeOrder {
  std::vector<std::size_t> order;  // indices into the times, by increasing time
  // Set when two items share a time: (an item, the item before it in time order).
  std::optional<std::pair<std::size_t, std::size_t>> tie;
};

// `times` must be finite (NaN has no place in an order).
TimeOrder order_by_time(const std::vector<double>& times);

}  // namespace concord::io
