#include <gtest/gtest.h>

#include "concord/geometry/point_cloud.h"

namespace concord {
namespace {

TEST(PointCloud, SelectedKeepsPointsWithTheirAttributesInOrder) {
  PointCloud c;
  c.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  c.intensity = {10, 11, 12, 13};
  c.doppler = {-1, -2, -3, -4};
  const PointCloud s = c.selected({false, true, false, true});
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.points[0].x(), 1.0);
  EXPECT_EQ(s.points[1].x(), 3.0);
  EXPECT_EQ(s.intensity, (std::vector<float>{11, 13}));
  EXPECT_EQ(s.doppler, (std::vector<float>{-2, -4}));
  PointCloud bare;
  bare.points = {{0, 0, 0}, {1, 1, 1}};
  const PointCloud t = bare.selected({true, false});
  EXPECT_EQ(t.size(), 1u);
  EXPECT_FALSE(t.has_intensity());
  EXPECT_FALSE(t.has_doppler());
}

}  // namespace
}  // namespace concord
