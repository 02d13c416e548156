#include "concord/io/time_order.h"

#include <algorithm>
#include <numeric>

namespace concord::io {

TimeOrder order_by_time(const std::vector<double>& times) {
  TimeOrder out;
  out.order.resize(times.size());
  std::iota(out.order.begin(), out.order.end(), std::size_t{0});
  std::stable_sort(out.order.begin(), out.order.end(),
                   [&times](std::size_t a, std::size_t b) { return times[a] < times[b]; });
  for (std::size_t k = 1; k < out.order.size(); ++k) {
    if (!(times[out.order[k]] > times[out.order[k - 1]])) {
      out.tie = std::make_pair(out.order[k], out.order[k - 1]);
      break;
    }
  }
  return out;
}

}  // namespace concord::io
