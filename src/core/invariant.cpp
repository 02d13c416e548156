#include "concord/core/invariant.h"

namespace concord {

void PairwiseInvariant::test_row(std::size_t i, std::size_t begin, std::size_t end,
                                 std::uint8_t* out) const {
  for (std::size_t j = begin; j < end; ++j) out[j - begin] = consistent(i, j) ? 1 : 0;
}

}  // namespace concord
