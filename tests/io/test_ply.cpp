#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>

#include "concord/io/ply.h"

namespace concord::io {
namespace {

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "/concord_ply_" + name;
}

TEST(Ply, AsciiWithExtraPropertiesAndFaces) {
  const std::string path = temp_path("ascii.ply");
  std::ofstream(path) << "ply\nformat ascii 1.0\ncomment zipper output\nelement vertex 2\n"
                         "property float x\nproperty float y\nproperty float z\n"
                         "property float confidence\nproperty uchar red\n"
                         "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                         "1.5 -2 3e-1 0.9 255\n4 5 6 1 0\n3 0 1 0\n";
  const Result<std::vector<Eigen::Vector3d>> points = read_ply_vertices(path);
  ASSERT_TRUE(points.ok()) << points.status().to_string();
  ASSERT_EQ(points->size(), 2u);
  EXPECT_EQ((*points)[0], Eigen::Vector3d(1.5, -2, 0.3));
  EXPECT_EQ((*points)[1], Eigen::Vector3d(4, 5, 6));
}

TEST(Ply, BinaryLittleEndianMixedTypes) {
  const std::string path = temp_path("binary.ply");
  std::ofstream out(path, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\n"
         "property uchar flag\nproperty float y\nproperty int16 z\nend_header\n";
  auto put = [&out](auto v) { out.write(reinterpret_cast<const char*>(&v), sizeof(v)); };
  put(1.25);
  put(std::uint8_t{7});
  put(2.5f);
  put(std::int16_t{-3});
  put(-4.0);
  put(std::uint8_t{0});
  put(0.125f);
  put(std::int16_t{300});
  out.close();
  const Result<std::vector<Eigen::Vector3d>> points = read_ply_vertices(path);
  ASSERT_TRUE(points.ok()) << points.status().to_string();
  ASSERT_EQ(points->size(), 2u);
  EXPECT_EQ((*points)[0], Eigen::Vector3d(1.25, 2.5, -3));
  EXPECT_EQ((*points)[1], Eigen::Vector3d(-4, 0.125, 300));
}

TEST(Ply, WriterRoundTripsExactly) {
  const std::vector<Eigen::Vector3d> points = {{0.1, 0.2, 0.3}, {1e-17, -123456.789, 3.0}};
  const std::string path = temp_path("round.ply");
  ASSERT_TRUE(write_ply_vertices(points, path).ok());
  EXPECT_EQ(*read_ply_vertices(path), points);
}

TEST(Ply, ErrorsNameTheProblem) {
  struct Case {
    const char* text;
    const char* expected;
  };
  const char* header =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n";
  for (const Case& c :
       {Case{"obj\n", "not a PLY file"},
        Case{"ply\nformat binary_big_endian 1.0\nend_header\n", "binary_big_endian"},
        Case{"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float "
             "y\nend_header\n1 2\n",
             "no property z"},
        Case{"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
             "property float z\nend_header\n1 2 3\n",
             "file ends after 1 of 2"},
        Case{"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
             "property float z\nend_header\n1 nan 3\n",
             "not finite"},
        Case{"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
             "property float z\nend_header\n1 abc 3\n",
             "line 8: 'abc' is not a number"},
        Case{"ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n",
             "unknown type"},
        Case{"ply\nformat ascii 1.0\nelement vertex 1\n", "no end_header"}}) {
    (void)header;
    const std::string path = temp_path("bad.ply");
    std::ofstream(path) << c.text;
    const Result<std::vector<Eigen::Vector3d>> r = read_ply_vertices(path);
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_NE(r.status().message().find(c.expected), std::string::npos) << r.status().message();
  }
  EXPECT_EQ(read_ply_vertices("/nonexistent.ply").status().code(), StatusCode::kIoError);
}

TEST(Ply, ReadsTheSharedBunny) {
  const Result<std::vector<Eigen::Vector3d>> points = read_ply_vertices(
      "../shared/data/bunny_registration/examples/example_data/bun_zipper_res3.ply");
  ASSERT_TRUE(points.ok()) << points.status().to_string();
  EXPECT_EQ(points->size(), 1889u);
}

}  // namespace
}  // namespace concord::io
