// PCD point clouds (PCL's format: ascii, binary and binary_compressed with LZF), read by
// concord's own reader, which tests check against PCL's on every shared PCD file. Fields x, y, z
// are required (float32 or float64); intensity and Doppler (the names of scan_io.h's
// is_intensity_field and is_doppler_field) are read when present; other fields (normals, rgba,
// padding) are skipped.
#pragma once

#include <string>

#include "concord/core/result.h"
#include "concord/geometry/point_cloud.h"

namespace concord::io {

struct PcdReadOptions {
  // Drop points with NaN/Inf coordinates (organised clouds mark missing returns so) instead of
  // failing on the first one.
  bool drop_non_finite = false;
};

Result<PointCloud> read_pcd(const std::string& path, const PcdReadOptions& options = {});
// Binary PCD with x y z [intensity] [doppler] as float32.
Status write_pcd(const PointCloud& cloud, const std::string& path);

}  // namespace concord::io
