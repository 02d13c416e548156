#include <gtest/gtest.h>

#include <cmath>

#include "concord/eval/rejection_by_label.h"

namespace concord::eval {
namespace {

using L = io::DetectionLabel;

// Six detections, five matched, three kept: every count and share worked out by hand.
TEST(RejectionByLabel, CountsEachLabelsMatchedAndKeptDetections) {
  const std::vector<L> labels{L::kStatic,  L::kGhost,  L::kClutter,
                              L::kDynamic, L::kStatic, L::kStatic};
  RejectionByLabel tally;
  ASSERT_TRUE(tally.add({0, 1, 2, 3, 4}, {0, 3, 4}, labels).ok());
  EXPECT_EQ(tally.matched_of(L::kStatic), 2u);
  EXPECT_EQ(tally.matched_of(L::kGhost), 1u);
  EXPECT_EQ(tally.matched_of(L::kClutter), 1u);
  EXPECT_EQ(tally.matched_of(L::kDynamic), 1u);
  EXPECT_EQ(tally.kept_of(L::kStatic), 2u);
  EXPECT_EQ(tally.kept_of(L::kGhost), 0u);
  EXPECT_EQ(tally.kept_of(L::kClutter), 0u);
  EXPECT_EQ(tally.kept_of(L::kDynamic), 1u);
  EXPECT_EQ(tally.matched_total(), 5u);
  EXPECT_EQ(tally.kept_total(), 3u);
  EXPECT_DOUBLE_EQ(tally.outlier_share_matched(), 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(tally.outlier_share_kept(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(tally.kept_share(L::kStatic), 1.0);
  EXPECT_DOUBLE_EQ(tally.kept_share(L::kGhost), 0.0);
  EXPECT_DOUBLE_EQ(tally.kept_share(L::kDynamic), 1.0);

  // A second scan adds up; a label with no match has no share.
  RejectionByLabel other;
  ASSERT_TRUE(other.add({0, 5}, {5}, labels).ok());
  EXPECT_TRUE(std::isnan(other.kept_share(L::kGhost)));
  EXPECT_DOUBLE_EQ(other.kept_share(L::kStatic), 0.5);
  tally += other;
  EXPECT_EQ(tally.matched_of(L::kStatic), 4u);
  EXPECT_EQ(tally.kept_of(L::kStatic), 3u);
  EXPECT_DOUBLE_EQ(tally.outlier_share_matched(), 3.0 / 7.0);
  EXPECT_TRUE(std::isnan(RejectionByLabel{}.outlier_share_kept()));
}

TEST(RejectionByLabel, RefusesDetectionsWithoutALabelOrKeptOutsideMatched) {
  const std::vector<L> labels{L::kStatic, L::kGhost, L::kStatic};
  RejectionByLabel tally;
  const Status missing = tally.add({0, 1, 3}, {0}, labels);
  EXPECT_EQ(missing.code(), StatusCode::kInvalidInput);
  EXPECT_NE(missing.message().find("detection 3"), std::string::npos) << missing.message();
  EXPECT_EQ(tally.matched_total(), 0u);  // unchanged
  EXPECT_EQ(tally.add({0, 1}, {2}, labels).code(), StatusCode::kInvalidInput);
  EXPECT_EQ(tally.add({1, 0}, {0}, labels).code(), StatusCode::kInvalidInput);  // not ascending
  EXPECT_EQ(tally.kept_total(), 0u);
}

}  // namespace
}  // namespace concord::eval
