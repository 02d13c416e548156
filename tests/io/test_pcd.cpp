#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>

#include "concord/io/pcd.h"
#include "support/test_support.h"

namespace concord::io {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

TEST(Pcd, ReadsTheVelodynePair) {
  const Result<PointCloud> target = read_pcd(test::shared_data("velodyne_pair/251370668.pcd"));
  ASSERT_TRUE(target.ok()) << target.status().message();
  EXPECT_EQ(target->size(), 69088u);  // README: WIDTH 69088, binary x y z intensity
  EXPECT_TRUE(target->has_intensity());
  EXPECT_FALSE(target->has_doppler());
  std::size_t zeros = 0;
  double max_range = 0.0;
  for (const Eigen::Vector3d& p : target->points) {
    zeros += p.isZero(0.0);
    max_range = std::max(max_range, p.norm());
  }
  EXPECT_EQ(zeros, 5032u);            // README: 5032 points exactly (0,0,0)
  EXPECT_NEAR(max_range, 77.6, 0.1);  // README: max range ~77.6 m
  const Result<PointCloud> source = read_pcd(test::shared_data("velodyne_pair/251371071.pcd"));
  ASSERT_TRUE(source.ok());
  EXPECT_EQ(source->size(), 69792u);
}

TEST(Pcd, ReadsAsciiWithoutIntensity) {
  const Result<PointCloud> bunny = read_pcd(test::shared_data("pcl_clouds/bun0.pcd"));
  ASSERT_TRUE(bunny.ok()) << bunny.status().message();
  EXPECT_EQ(bunny->size(), 397u);
  EXPECT_FALSE(bunny->has_intensity());
  EXPECT_NEAR(bunny->points[0].x(), 0.0054215998, 1e-9);
}

TEST(Pcd, WriteReadRoundTrip) {
  PointCloud cloud;
  for (int i = 0; i < 10; ++i) {
    cloud.points.emplace_back(i, -i * 0.5, 2.0);
    cloud.intensity.push_back(static_cast<float>(i));
    cloud.doppler.push_back(-0.25f * static_cast<float>(i));
  }
  const std::string path = temp_path("concord_roundtrip.pcd");
  ASSERT_TRUE(write_pcd(cloud, path).ok());
  const Result<PointCloud> back = read_pcd(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->size(), 10u);
  EXPECT_EQ(back->points[7], cloud.points[7]);
  EXPECT_EQ(back->intensity[3], 3.0f);
  EXPECT_EQ(back->doppler[4], -1.0f);
}

TEST(Pcd, NonFinitePointsAreErrorsOrDropped) {
  const std::string path = temp_path("concord_nan.pcd");
  std::ofstream(path) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                         "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"
                         "1 2 3\nnan nan nan\n4 5 6\n";
  const Result<PointCloud> strict = read_pcd(path);
  EXPECT_EQ(strict.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(strict.status().message().find("point 1 has a non-finite coordinate"),
            std::string::npos);
  const Result<PointCloud> lenient = read_pcd(path, {true});
  ASSERT_TRUE(lenient.ok());
  EXPECT_EQ(lenient->size(), 2u);
  std::filesystem::remove(path);
}

TEST(Pcd, BadFilesAreNamed) {
  const Result<PointCloud> missing = read_pcd("/nonexistent/cloud.pcd");
  EXPECT_EQ(missing.status().code(), StatusCode::kIoError);
  EXPECT_NE(missing.status().message().find("/nonexistent/cloud.pcd"), std::string::npos);

  const std::string path = temp_path("concord_noxyz.pcd");
  std::ofstream(path) << "VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\n"
                         "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2\n";
  const Result<PointCloud> noxyz = read_pcd(path);
  EXPECT_NE(noxyz.status().message().find("no x, y, z fields"), std::string::npos);
  // Files that crash PCL's own reader are caught by concord's header check first.
  std::ofstream(path) << "this is not a point cloud\n";
  EXPECT_NE(read_pcd(path).status().message().find(":1: not a PCD header line"), std::string::npos);
  std::ofstream(path) << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nDATA ascii\n1 2 3\n";
  EXPECT_NE(read_pcd(path).status().message().find("needs WIDTH and HEIGHT"), std::string::npos);
  std::ofstream(path) << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 1\n"
                         "DATA ascii\n1 2 3\n4 5 6\n";
  EXPECT_NE(read_pcd(path).status().message().find("has 2 points, header declares 3"),
            std::string::npos);
  std::ofstream(path) << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\n"
                         "DATA ascii\n1 2 3\n4 5\n";
  EXPECT_NE(read_pcd(path).status().message().find(":8: expected 3 values per point"),
            std::string::npos);
  std::ofstream(path) << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 100\nHEIGHT 1\n"
                         "DATA binary\n0123456789";
  EXPECT_NE(read_pcd(path).status().message().find("binary PCD data truncated"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(Pcd, HostileSizesAreErrorsNotAllocations) {
  // Found by tests/io/test_reader_fuzz.cpp: counts beyond 64 bits threw out of the reader, and
  // products of in-range counts could wrap around the size check.
  const std::string path = temp_path("concord_hostile.pcd");
  const auto message = [&](const std::string& text) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
    const Result<PointCloud> r = read_pcd(path);
    EXPECT_FALSE(r.ok()) << text;
    return r.ok() ? std::string() : r.status().message();
  };
  const std::string xyz = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n";
  EXPECT_NE(message(xyz + "WIDTH 99999999999999999999\nHEIGHT 1\nDATA ascii\n1 2 3\n")
                .find(":4: WIDTH must be a non-negative integer"),
            std::string::npos);
  EXPECT_NE(message(xyz + "WIDTH 4294967296\nHEIGHT 4294967296\nDATA binary\n0123")
                .find("WIDTH x HEIGHT does not fit in 64 bits"),
            std::string::npos);
  // 2^62 points of 12 bytes wrap to a small number of bytes.
  EXPECT_NE(message(xyz + "WIDTH 4611686018427387904\nHEIGHT 1\nDATA binary\n0123")
                .find("do not fit in 64 bits"),
            std::string::npos);
  EXPECT_NE(message("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 4611686018427387904\n"
                    "WIDTH 1\nHEIGHT 1\nDATA binary\n0123")
                .find("COUNT of field 'z' is too large"),
            std::string::npos);
  // A hundred billion ASCII points: the reader reserves what the file can hold, then counts.
  EXPECT_NE(message(xyz + "WIDTH 100000000000\nHEIGHT 1\nDATA ascii\n1 2 3\n")
                .find("has 1 points, header declares 100000000000"),
            std::string::npos);
  // binary_compressed claiming 4 GB from 16 compressed bytes is refused before allocating.
  std::string compressed = xyz + "WIDTH 357913941\nHEIGHT 1\nDATA binary_compressed\n";
  const std::uint32_t sizes[2] = {16, 357913941u * 12u};
  compressed.append(reinterpret_cast<const char*>(sizes), sizeof sizes);
  compressed.append(16, '\0');
  EXPECT_NE(message(compressed).find("sizes do not match the header"), std::string::npos);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace concord::io
