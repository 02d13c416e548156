// PLY point sets (Stanford polygon format): the vertex positions of an `ascii 1.0` or
// `binary_little_endian 1.0` file. Properties x, y, z are required; any other scalar vertex
// property (normals, colour, confidence) is skipped, as are the other elements (faces). Errors
// name the file and the header or data line.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "concord/core/result.h"

namespace concord::io {

Result<std::vector<Eigen::Vector3d>> read_ply_vertices(const std::string& path);

// ASCII PLY with float64 x y z (lossless round trip through read_ply_vertices).
Status write_ply_vertices(const std::vector<Eigen::Vector3d>& points, const std::string& path);

}  // namespace concord::io
