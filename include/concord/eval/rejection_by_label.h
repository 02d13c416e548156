// How a rejection strategy treated each kind of detection, where a sequence has labels
// (simulated data): of the matches handed to the strategy, how many were on static detections,
// ghosts, clutter and moving objects, and how many of each it kept. Counts, so that scans and
// seeds add up; the shares a table shows are ratios of these sums.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "concord/core/result.h"
#include "concord/io/sequence.h"

namespace concord::eval {

struct RejectionByLabel {
  static constexpr std::size_t kLabels = 4;
  static constexpr std::array<io::DetectionLabel, kLabels> kAllLabels{
      io::DetectionLabel::kStatic, io::DetectionLabel::kGhost, io::DetectionLabel::kClutter,
      io::DetectionLabel::kDynamic};  // in the order of the counts
  std::array<std::size_t, kLabels> matched{}, kept{};

  // One scan: `matched` and `kept` are ascending detection indices into `labels`, kept a
  // subset of matched. An index without a label, or kept not such a subset, is an error (naming
  // the index); the tally is then unchanged.
  Status add(const std::vector<std::size_t>& matched, const std::vector<std::size_t>& kept,
             const std::vector<io::DetectionLabel>& labels);
  RejectionByLabel& operator+=(const RejectionByLabel& other);

  std::size_t matched_of(io::DetectionLabel label) const;
  std::size_t kept_of(io::DetectionLabel label) const;
  std::size_t matched_outliers() const;  // ghost, clutter and dynamic
  std::size_t kept_outliers() const;
  std::size_t matched_total() const;
  std::size_t kept_total() const;
  // Share of `label`'s matches the strategy kept; NaN when it had none of them.
  double kept_share(io::DetectionLabel label) const;
  // Share of the outliers among the matches / among the kept ones; NaN when there are none.
  double outlier_share_matched() const;
  double outlier_share_kept() const;
};

}  // namespace concord::eval
