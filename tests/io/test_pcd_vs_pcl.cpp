// concord's PCD reader against PCL's (the independent reference) on every PCD in shared/data:
// ascii (v0.7 and v.5), binary and binary_compressed, organised and not.
#include <gtest/gtest.h>

#include <pcl/io/pcd_io.h>

#include <cmath>
#include <filesystem>
#include <pcl/point_types.h>

#include "concord/io/pcd.h"
#include "support/test_support.h"

namespace concord::io {
namespace {

TEST(PcdVsPcl, SameCoordinatesOnEverySharedFile) {
  for (const char* file : {"velodyne_pair/251370668.pcd", "velodyne_pair/251371071.pcd",
                           "pcl_clouds/bun0.pcd", "pcl_clouds/bun4.pcd", "pcl_clouds/milk.pcd",
                           "pcl_clouds/milk_cartoon_all_small_clorox.pcd"}) {
    const std::string path = test::shared_data(file);
    pcl::PointCloud<pcl::PointXYZ> reference;
    ASSERT_EQ(pcl::io::loadPCDFile(path, reference), 0) << file;
    const Result<PointCloud> ours = read_pcd(path, {true});  // PCL keeps NaNs; we drop them
    ASSERT_TRUE(ours.ok()) << ours.status().message();
    std::size_t j = 0;
    for (const pcl::PointXYZ& p : reference.points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      ASSERT_LT(j, ours->size()) << file;
      ASSERT_EQ(ours->points[j].x(), p.x) << file << " point " << j;
      ASSERT_EQ(ours->points[j].y(), p.y) << file;
      ASSERT_EQ(ours->points[j].z(), p.z) << file;
      ++j;
    }
    EXPECT_EQ(j, ours->size()) << file;
  }
}

TEST(PcdVsPcl, PclReadsWhatConcordWrites) {
  PointCloud cloud;
  for (int i = 0; i < 100; ++i) {
    cloud.points.emplace_back(0.1 * i, -0.2 * i, 3.0);
    cloud.intensity.push_back(static_cast<float>(i));
  }
  const std::string path = (std::filesystem::temp_directory_path() / "concord_for_pcl.pcd").string();
  ASSERT_TRUE(write_pcd(cloud, path).ok());
  pcl::PointCloud<pcl::PointXYZI> back;
  ASSERT_EQ(pcl::io::loadPCDFile(path, back), 0);
  std::filesystem::remove(path);
  ASSERT_EQ(back.size(), 100u);
  EXPECT_FLOAT_EQ(back.points[42].x, 4.2f);
  EXPECT_FLOAT_EQ(back.points[42].intensity, 42.0f);
}

}  // namespace
}  // namespace concord::io
