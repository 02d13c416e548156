#include "concord/geometry/point_cloud.h"

#include <cmath>

namespace concord {

Status PointCloud::validate(const std::string& name) const {
  if (!intensity.empty() && intensity.size() != points.size()) {
    return invalid_input(name + ": " + std::to_string(intensity.size()) + " intensities for " +
                         std::to_string(points.size()) + " points");
  }
  if (!doppler.empty() && doppler.size() != points.size()) {
    return invalid_input(name + ": " + std::to_string(doppler.size()) + " Doppler values for " +
                         std::to_string(points.size()) + " points");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      return invalid_input(name + ": point " + std::to_string(i) + " has a non-finite coordinate");
    }
    if (has_intensity() && !std::isfinite(intensity[i])) {
      return invalid_input(name + ": point " + std::to_string(i) + " has a non-finite intensity");
    }
    if (has_doppler() && !std::isfinite(doppler[i])) {
      return invalid_input(name + ": point " + std::to_string(i) + " has a non-finite Doppler");
    }
  }
  return ok_status();
}

PointCloud PointCloud::selected(const std::vector<bool>& keep) const {
  PointCloud out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!keep[i]) continue;
    out.points.push_back(points[i]);
    if (has_intensity()) out.intensity.push_back(intensity[i]);
    if (has_doppler()) out.doppler.push_back(doppler[i]);
  }
  return out;
}

}  // namespace concord
