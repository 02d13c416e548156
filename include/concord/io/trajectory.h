// Trajectories on disk: TUM (`t tx ty tz qx qy qz qw` per line) and KITTI (12 numbers per line,
// the row-major top 3x4 of T_world_sensor; no timestamps: frame index, or a times.txt).
//
// Readers check every line: field count, numbers, finiteness, a unit quaternion (|q| within 1%
// of 1, then normalised) or an orthonormal rotation (within 1e-3, then projected), strictly
// increasing timestamps; errors name the file and line.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "concord/core/result.h"

namespace concord::io {

struct StampedPose {
  double time = 0.0;
  Eigen::Isometry3d T_world_sensor = Eigen::Isometry3d::Identity();
};
using Trajectory = std::vector<StampedPose>;

Result<Trajectory> read_tum(const std::string& path);
Status write_tum(const Trajectory& trajectory, const std::string& path);

// Times are the frame index (0, 1, 2, ...) unless `times` is given (one per line).
Result<Trajectory> read_kitti(const std::string& path, const std::vector<double>* times = nullptr);
Status write_kitti(const Trajectory& trajectory, const std::string& path);

// One timestamp per line, strictly increasing (a sequence's times.txt).
Result<std::vector<double>> read_times(const std::string& path);
Status write_times(const std::vector<double>& times, const std::string& path);

}  // namespace concord::io
