#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "concord/core/random.h"
#include "concord/geometry/se3.h"
#include "concord/io/trajectory.h"

namespace concord::io {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

Trajectory random_trajectory(std::size_t n) {
  Rng rng(4);
  Trajectory out;
  for (std::size_t i = 0; i < n; ++i) {
    geometry::Vector6d xi;
    for (int k = 0; k < 6; ++k) xi[k] = rng.uniform(-3, 3);
    out.push_back({0.1 * static_cast<double>(i) + 1e9, geometry::se3_from_vector(xi)});
  }
  return out;
}

void expect_same(const Trajectory& a, const Trajectory& b, double tolerance) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_DOUBLE_EQ(a[i].time, b[i].time);
    EXPECT_TRUE(a[i].T_world_sensor.isApprox(b[i].T_world_sensor, tolerance)) << i;
  }
}

TEST(Trajectory, TumRoundTripIsExact) {
  const Trajectory t = random_trajectory(50);
  const std::string path = temp_path("concord_traj.tum");
  ASSERT_TRUE(write_tum(t, path).ok());
  const Result<Trajectory> back = read_tum(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(back.ok()) << back.status().message();
  expect_same(t, *back, 1e-14);
}

TEST(Trajectory, KittiRoundTripWithTimes) {
  const Trajectory t = random_trajectory(20);
  std::vector<double> times;
  for (const StampedPose& p : t) times.push_back(p.time);
  const std::string path = temp_path("concord_traj.kitti");
  const std::string times_path = temp_path("concord_times.txt");
  ASSERT_TRUE(write_kitti(t, path).ok());
  ASSERT_TRUE(write_times(times, times_path).ok());
  const Result<std::vector<double>> times_back = read_times(times_path);
  ASSERT_TRUE(times_back.ok());
  const Result<Trajectory> back = read_kitti(path, &*times_back);
  ASSERT_TRUE(back.ok()) << back.status().message();
  expect_same(t, *back, 1e-14);
  const Result<Trajectory> indexed = read_kitti(path);
  ASSERT_TRUE(indexed.ok());
  EXPECT_EQ(indexed->back().time, 19.0);
  std::filesystem::remove(path);
  std::filesystem::remove(times_path);
}

TEST(Trajectory, CommentsAndBlankLinesAreSkipped) {
  const std::string path = temp_path("concord_comments.tum");
  std::ofstream(path) << "# header\n\n1.0 0 0 0 0 0 0 1\n  # indented comment\n2.0 1 0 0 0 0 0 1\n";
  const Result<Trajectory> t = read_tum(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->size(), 2u);
  EXPECT_EQ(t->back().T_world_sensor.translation().x(), 1.0);
}

TEST(Trajectory, BadLinesAreNamed) {
  struct Case {
    const char* text;
    const char* expected;
  };
  const std::string path = temp_path("concord_bad.tum");
  for (const Case& c : {Case{"1 0 0 0 0 0 0\n", ":1: expected 8 values"},
                        Case{"1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n", ":2: timestamp 1 is not after 1"},
                        Case{"1 0 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n", ":2: timestamp 0.5"},
                        Case{"1 0 0 x 0 0 0 1\n", ":1: not a list of numbers"},
                        Case{"1 0 0 nan 0 0 0 1\n", ":1: non-finite value"},
                        Case{"1 0 0 0 0 0 0 2\n", ":1: quaternion norm 2 is not 1"}}) {
    std::ofstream(path) << c.text;
    const Result<Trajectory> t = read_tum(path);
    ASSERT_FALSE(t.ok()) << c.text;
    EXPECT_NE(t.status().message().find(c.expected), std::string::npos) << t.status().message();
  }
  std::ofstream(path) << "1 0 0 0 0 2 0 0 0 0 1 0\n";  // y axis scaled by 2
  EXPECT_NE(read_kitti(path).status().message().find(":1: the 3x3 block is not a rotation"),
            std::string::npos);
  std::ofstream(path) << "1 0 0 0 0 1 0 0 0 0 1\n";
  EXPECT_NE(read_kitti(path).status().message().find("expected 12 values"), std::string::npos);
  std::ofstream(path) << "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1 0\n";
  const std::vector<double> one_time{0.0};
  EXPECT_NE(read_kitti(path, &one_time).status().message().find("more poses than timestamps"),
            std::string::npos);
  std::filesystem::remove(path);
  EXPECT_EQ(read_tum("/nonexistent.tum").status().code(), StatusCode::kIoError);
}

}  // namespace
}  // namespace concord::io
