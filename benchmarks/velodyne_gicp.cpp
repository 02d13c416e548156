// concord's GICP against PCL's GeneralizedIterativeClosestPoint on the real Velodyne pair, in one
// process, rounds interleaved so both see the same machine load (issue #5: ">= 4x faster than
// PCL's GICP single-threaded, including k-d tree and covariance building").
//
//   taskset -c 0 build/bin/velodyne_gicp [--rounds N] [--data DIR]
//
// Both start from the same voxel-downsampled clouds (leaf 0.25 m, as in the pair's PEERS.md),
// identity initial guess, gate 1.0 m, k = 20 neighbours. Timed per round: concord's
// prepare_cloud(source) + prepare_cloud(target) + align, PCL's setInputSource/Target + align
// (its trees and covariances are built inside). Prints min / median ms, the ratio of the
// medians and each method's error against relative.txt.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "concord/geometry/se3.h"
#include "concord/geometry/voxel_grid.h"
#include "concord/io/pcd.h"
#include "concord/radar_gicp/gicp.h"
#include "concord/radar_gicp/pcl_gicp.h"

using namespace concord;

namespace {

struct Method {
  Method(std::string n, std::function<radar_gicp::GicpResult()> r)
      : name(std::move(n)), run(std::move(r)) {}
  std::string name;
  std::function<radar_gicp::GicpResult()> run;
  std::vector<double> ms;
  radar_gicp::GicpResult last;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int rounds = 7;
  std::string dir = "../shared/data/velodyne_pair";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--rounds") rounds = std::max(1, std::atoi(argv[i + 1]));
    if (a == "--data") dir = argv[i + 1];
  }
  const Result<PointCloud> target = io::read_pcd(dir + "/251370668.pcd");
  const Result<PointCloud> source = io::read_pcd(dir + "/251371071.pcd");
  if (!target.ok() || !source.ok()) {
    std::fprintf(stderr, "cannot read the pair in %s: %s\n", dir.c_str(),
                 (!target.ok() ? target.status() : source.status()).to_string().c_str());
    return 1;
  }
  Eigen::Matrix4d truth_m;
  std::ifstream f(dir + "/relative.txt");
  for (int i = 0; i < 16; ++i) f >> truth_m(i / 4, i % 4);
  if (!f) {
    std::fprintf(stderr, "%s/relative.txt: expected 16 numbers\n", dir.c_str());
    return 1;
  }
  Eigen::Isometry3d truth;
  truth.matrix() = truth_m;
  const PointCloud s = geometry::voxel_downsample(*source, 0.25);
  const PointCloud t = geometry::voxel_downsample(*target, 0.25);
  constexpr int kNeighbors = 20;
  constexpr double kGate = 1.0;

  auto concord_run = [&](radar_gicp::RegistrationCost cost, const char* strategy) {
    return [&s, &t, cost, strategy] {
      radar_gicp::CovarianceParams cp;
      cp.k_neighbors = kNeighbors;
      const Result<radar_gicp::PreparedCloud> ps = radar_gicp::prepare_cloud(s, cp);
      const Result<radar_gicp::PreparedCloud> pt = radar_gicp::prepare_cloud(t, cp);
      radar_gicp::GicpParams params;
      params.max_correspondence_distance_m = kGate;
      params.cost = cost;
      params.strategy = *RejectionStrategy::parse(strategy);
      if (!ps.ok() || !pt.ok()) {
        radar_gicp::GicpResult failed;
        failed.status = !ps.ok() ? ps.status() : pt.status();
        return failed;
      }
      return radar_gicp::align(*ps, *pt, Eigen::Isometry3d::Identity(), params);
    };
  };
  std::vector<Method> methods;
  methods.emplace_back("pcl-gicp", [&] {
    radar_gicp::PclGicpParams p;
    p.k_neighbors = kNeighbors;
    p.max_correspondence_distance_m = kGate;
    return radar_gicp::pcl_gicp_align(s.points, t.points, Eigen::Isometry3d::Identity(), p);
  });
  methods.emplace_back("concord gicp", concord_run(radar_gicp::RegistrationCost::kGicp, "none"));
  methods.emplace_back("concord gicp pcm:euclidean:greedy",
                       concord_run(radar_gicp::RegistrationCost::kGicp, "pcm:euclidean:greedy"));
  methods.emplace_back("concord point-to-plane",
                       concord_run(radar_gicp::RegistrationCost::kPointToPlane, "none"));
  methods.emplace_back("concord point-to-point",
                       concord_run(radar_gicp::RegistrationCost::kPointToPoint, "none"));

  for (int round = 0; round < rounds; ++round) {
    for (Method& m : methods) {
      const auto start = std::chrono::steady_clock::now();
      m.last = m.run();
      m.ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count());
    }
  }
  std::printf(
      "Velodyne pair: %zu source / %zu target points after the 0.25 m voxel grid, %d rounds\n",
      s.size(), t.size(), rounds);
  std::printf("| method | ms min | ms median | PCL / this (median) | iterations | error |\n");
  std::printf("|---|---|---|---|---|---|\n");
  const double pcl_median = median(methods.front().ms);
  for (const Method& m : methods) {
    const Eigen::Isometry3d error = truth.inverse() * m.last.T_target_source;
    // PCL does not report its iteration count.
    const std::string iterations =
        m.name == "pcl-gicp" ? std::string("-") : std::to_string(m.last.iterations);
    std::printf("| %s | %.1f | %.1f | %.2fx | %s | %.2f cm / %.3f deg%s |\n", m.name.c_str(),
                *std::min_element(m.ms.begin(), m.ms.end()), median(m.ms),
                pcl_median / median(m.ms), iterations.c_str(), 100.0 * error.translation().norm(),
                geometry::rotation_angle(error.linear()) * 180.0 / std::numbers::pi,
                m.last.status.ok() ? "" : (" (" + m.last.status.to_string() + ")").c_str());
  }
  return 0;
}
