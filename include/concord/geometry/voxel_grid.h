// Voxel-grid downsampling: one point per occupied cubic voxel (the centroid of its points, and
// the mean of their intensity/Doppler). Voxels are emitted in order of their integer key, so the
// result does not depend on the input order's hashing.
#pragma once

#include "concord/geometry/point_cloud.h"

namespace concord::geometry {

// leaf_m <= 0 returns the cloud unchanged.
PointCloud voxel_downsample(const PointCloud& cloud, double leaf_m);

}  // namespace concord::geometry
