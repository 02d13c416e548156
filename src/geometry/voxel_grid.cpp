#include "concord/geometry/voxel_grid.h"

#include <cmath>
#include <map>
#include <tuple>

namespace concord::geometry {

PointCloud voxel_downsample(const PointCloud& cloud, double leaf_m) {
  if (!(leaf_m > 0.0)) return cloud;
  struct Accumulator {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double intensity = 0.0, doppler = 0.0;
    std::size_t count = 0;
  };
  std::map<std::tuple<std::int64_t, std::int64_t, std::int64_t>, Accumulator> voxels;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    const auto key = std::make_tuple(static_cast<std::int64_t>(std::floor(p.x() / leaf_m)),
                                     static_cast<std::int64_t>(std::floor(p.y() / leaf_m)),
                                     static_cast<std::int64_t>(std::floor(p.z() / leaf_m)));
    Accumulator& a = voxels[key];
    a.sum += p;
    if (cloud.has_intensity()) a.intensity += cloud.intensity[i];
    if (cloud.has_doppler()) a.doppler += cloud.doppler[i];
    ++a.count;
  }
  PointCloud out;
  out.points.reserve(voxels.size());
  for (const auto& [key, a] : voxels) {
    const double n = static_cast<double>(a.count);
    out.points.push_back(a.sum / n);
    if (cloud.has_intensity()) out.intensity.push_back(static_cast<float>(a.intensity / n));
    if (cloud.has_doppler()) out.doppler.push_back(static_cast<float>(a.doppler / n));
  }
  return out;
}

}  // namespace concord::geometry
