// PointCloud: concord's own point container for scans (lidar or 4D radar): positions plus
// optional per-point intensity and Doppler (radial velocity, m/s, negative approaching).
// Readers fill it from PCD, binary scans and CSV; problems consume it.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "concord/core/result.h"

namespace concord {

struct PointCloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<float> intensity;  // empty or one per point
  std::vector<float> doppler;    // empty or one per point

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  bool has_intensity() const { return !intensity.empty(); }
  bool has_doppler() const { return !doppler.empty(); }

  // Attribute sizes match and every value is finite; `name` (a file) starts the message, which
  // names the first offending point.
  Status validate(const std::string& name) const;
  // The points with keep[i] set (keep.size() == size()), with their intensity and Doppler.
  PointCloud selected(const std::vector<bool>& keep) const;
};

}  // namespace concord
