// Per-point covariances for GICP (DESIGN.md §3): the local surface covariance from the k nearest
// neighbours, plane-regularised (its eigenvalues replaced by (1, 1, epsilon) so every point is a
// small disc tangent to the surface, as in Segal et al.'s GICP), optionally plus the radar
// measurement covariance of the detection.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string_view>
#include <vector>

#include "concord/core/result.h"
#include "concord/geometry/kdtree.h"
#include "concord/radar/measurement_model.h"

namespace concord::radar_gicp {

// What the in-plane variance of a point's surface covariance stands for.
enum class InPlaneVariance {
  // The neighbourhood's own spread (the mean of its two largest eigenvalues): how far the k
  // neighbours reach, wide discs where detections are sparse and narrow ones where they are dense.
  kNeighbourhoodSpread,
  // How far the nearest sample of the surface is from a point on it, at the neighbourhood's
  // density: the per-axis variance of that offset, 2k/(k-1)^2 of the spread (0.25 for k = 10;
  // method.md "In-plane variance"). What a match's residual along the surface is, so that it adds
  // up with the radar noise, the priors and the prediction gate's chi2 bound.
  kNearestSample,
};

std::string_view to_string(InPlaneVariance v);
Result<InPlaneVariance> parse_in_plane_variance(std::string_view name);

struct CovarianceParams {
  int k_neighbors = 10;         // neighbours for the surface covariance (incl. the point)
  double plane_epsilon = 1e-3;  // the flat axis' variance relative to the in-plane ones
  InPlaneVariance in_plane = InPlaneVariance::kNeighbourhoodSpread;
  double surface_scale_m2 = 0.0;  // >0: every point's in-plane variance is this (m^2), whatever
                                  // `in_plane` says
  bool add_measurement = false;   // add the radar measurement covariance of each point
  radar::RadarNoise noise;        // used when add_measurement
  Status validate() const;
};

// What the k-NN neighbourhoods of a cloud give registration.
struct SurfaceEstimate {
  // One 3x3 covariance per point (sensor frame of the points). Points with fewer than 3
  // neighbours get an isotropic covariance of the neighbourhood scale.
  std::vector<Eigen::Matrix3d> covariances;
  // Surface normals (the neighbourhood's axis of least spread, unit length, sign arbitrary;
  // zero where there is no plane: fewer than 3 neighbours), for the point-to-plane cost.
  std::vector<Eigen::Vector3d> normals;
  // Each point's k nearest neighbours (itself among them), row i at neighbors[i * k], and the
  // distance to the farthest of them (infinity when the row holds the whole cloud): every
  // other point is at least that far, which lets association certify a nearest neighbour
  // near the previous one without a tree search (PreparedCloud::nearest).
  std::size_t k = 0;
  std::vector<std::uint32_t> neighbors;
  std::vector<double> neighbor_radius;
  // Each point's distance to the nearest other point (0 when it has a duplicate, infinity in a
  // one-point cloud): a query closer to a point than half of it has that point as its nearest.
  std::vector<double> separation;
};

// `tree` is the k-d tree of `points` (the k-NN rows are its members' neighbours).
SurfaceEstimate estimate_surface(const std::vector<Eigen::Vector3d>& points,
                                 const geometry::KdTree& tree, const CovarianceParams& params);

// The covariances alone.
std::vector<Eigen::Matrix3d> estimate_covariances(const std::vector<Eigen::Vector3d>& points,
                                                  const geometry::KdTree& tree,
                                                  const CovarianceParams& params);

}  // namespace concord::radar_gicp
