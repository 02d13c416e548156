#include "concord/eval/rejection_by_label.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace concord::eval {
namespace {

std::size_t slot(io::DetectionLabel label) {
  for (std::size_t l = 0; l < RejectionByLabel::kLabels; ++l) {
    if (RejectionByLabel::kAllLabels[l] == label) return l;
  }
  return 0;  // unreachable: kAllLabels lists every label
}

double ratio(std::size_t numerator, std::size_t denominator) {
  return denominator == 0 ? NAN : static_cast<double>(numerator) / static_cast<double>(denominator);
}

}  // namespace

Status RejectionByLabel::add(const std::vector<std::size_t>& matched_detections,
                             const std::vector<std::size_t>& kept_detections,
                             const std::vector<io::DetectionLabel>& labels) {
  for (const auto* list : {&matched_detections, &kept_detections}) {
    for (const std::size_t i : *list) {
      if (i >= labels.size()) {
        return invalid_input("detection " + std::to_string(i) + " has no label (the scan has " +
                             std::to_string(labels.size()) + ")");
      }
    }
  }
  if (!std::is_sorted(matched_detections.begin(), matched_detections.end()) ||
      !std::is_sorted(kept_detections.begin(), kept_detections.end()) ||
      !std::includes(matched_detections.begin(), matched_detections.end(), kept_detections.begin(),
                     kept_detections.end())) {
    return invalid_input("the kept detections are not an ascending subset of the matched ones");
  }
  for (const std::size_t i : matched_detections) ++matched[slot(labels[i])];
  for (const std::size_t i : kept_detections) ++kept[slot(labels[i])];
  return ok_status();
}

RejectionByLabel& RejectionByLabel::operator+=(const RejectionByLabel& other) {
  for (std::size_t l = 0; l < kLabels; ++l) {
    matched[l] += other.matched[l];
    kept[l] += other.kept[l];
  }
  return *this;
}

std::size_t RejectionByLabel::matched_of(io::DetectionLabel label) const {
  return matched[slot(label)];
}
std::size_t RejectionByLabel::kept_of(io::DetectionLabel label) const { return kept[slot(label)]; }

std::size_t RejectionByLabel::matched_total() const {
  std::size_t n = 0;
  for (const std::size_t m : matched) n += m;
  return n;
}
std::size_t RejectionByLabel::kept_total() const {
  std::size_t n = 0;
  for (const std::size_t k : kept) n += k;
  return n;
}
std::size_t RejectionByLabel::matched_outliers() const {
  return matched_total() - matched_of(io::DetectionLabel::kStatic);
}
std::size_t RejectionByLabel::kept_outliers() const {
  return kept_total() - kept_of(io::DetectionLabel::kStatic);
}

double RejectionByLabel::kept_share(io::DetectionLabel label) const {
  return ratio(kept_of(label), matched_of(label));
}
double RejectionByLabel::outlier_share_matched() const {
  return ratio(matched_outliers(), matched_total());
}
double RejectionByLabel::outlier_share_kept() const { return ratio(kept_outliers(), kept_total()); }

}  // namespace concord::eval
