#include "concord/radar_gicp/point_covariance.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace concord::radar_gicp {

std::string_view to_string(InPlaneVariance v) {
  switch (v) {
    case InPlaneVariance::kNeighbourhoodSpread:
      return "spread";
    case InPlaneVariance::kNearestSample:
      return "nearest-sample";
  }
  return "spread";
}

Result<InPlaneVariance> parse_in_plane_variance(std::string_view name) {
  for (InPlaneVariance v :
       {InPlaneVariance::kNeighbourhoodSpread, InPlaneVariance::kNearestSample}) {
    if (name == to_string(v)) return v;
  }
  return invalid_argument("unknown in-plane variance '" + std::string(name) +
                          "' (valid: spread, nearest-sample)");
}

Status CovarianceParams::validate() const {
  if (k_neighbors < 3) return invalid_argument("covariance k_neighbors must be >= 3");
  if (!(plane_epsilon > 0.0 && plane_epsilon <= 1.0)) {
    return invalid_argument("covariance plane_epsilon must be in (0, 1]");
  }
  if (!(surface_scale_m2 >= 0.0) || !std::isfinite(surface_scale_m2)) {
    return invalid_argument("covariance surface_scale_m2 must be >= 0");
  }
  return add_measurement ? noise.validate() : ok_status();
}

SurfaceEstimate estimate_surface(const std::vector<Eigen::Vector3d>& points,
                                 const geometry::KdTree& tree, const CovarianceParams& params) {
  SurfaceEstimate out;
  const std::size_t n = points.size();
  out.covariances.resize(n);
  out.normals.assign(n, Eigen::Vector3d::Zero());
  out.k = std::min(static_cast<std::size_t>(params.k_neighbors), n);
  out.neighbors.resize(n * out.k);
  out.neighbor_radius.resize(n);
  out.separation.resize(n);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  // The neighbourhood of a sample at density rho: itself and the k - 1 others within r, with
  // pi rho r^2 ~ Gamma(k - 1), so E[r^2] = (k - 1) / (pi rho); about their mean the k points
  // spread r^2 (k - 1) / (4 k) per axis, (k - 1)^2 / (4 k pi rho) in expectation. The offset from
  // a point of the surface to its nearest sample has E[d^2] = 1 / (pi rho), 1 / (2 pi rho) per
  // axis: 2 k / (k - 1)^2 of the spread (0.25 for k = 10; tested by Monte Carlo).
  const double kk = static_cast<double>(out.k);
  const double nearest_sample_fraction = out.k >= 2 ? 2.0 * kk / ((kk - 1.0) * (kk - 1.0)) : 1.0;
  // The share of the spread `in_plane` takes (with no fixed scale).
  const double spread_fraction =
      params.in_plane == InPlaneVariance::kNearestSample ? nearest_sample_fraction : 1.0;
  tree.for_each_member_knn(out.k, [&](std::uint32_t i, const std::vector<geometry::Neighbor>& nn) {
    for (std::size_t j = 0; j < nn.size(); ++j) out.neighbors[i * out.k + j] = nn[j].index;
    out.neighbor_radius[i] = out.k == n || nn.empty() ? std::numeric_limits<double>::infinity()
                                                      : std::sqrt(nn.back().squared_distance);
    // The row is sorted, so the first entry that is not the point itself is the nearest other
    // (a duplicate with a smaller index may come before the point).
    out.separation[i] = std::numeric_limits<double>::infinity();
    for (const geometry::Neighbor& m : nn) {
      if (m.index != i) {
        out.separation[i] = std::sqrt(m.squared_distance);
        break;
      }
    }
    // One pass over the neighbours, relative to the query point (they are near it, so the
    // moments do not cancel as they would about a far origin): scatter = E[d d^T] - E[d] E[d]^T.
    const Eigen::Vector3d& origin = points[i];
    double sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
    for (const geometry::Neighbor& m : nn) {
      const Eigen::Vector3d d = points[m.index] - origin;
      sx += d.x();
      sy += d.y();
      sz += d.z();
      sxx += d.x() * d.x();
      sxy += d.x() * d.y();
      sxz += d.x() * d.z();
      syy += d.y() * d.y();
      syz += d.y() * d.z();
      szz += d.z() * d.z();
    }
    const double count = static_cast<double>(std::max<std::size_t>(1, nn.size()));
    const Eigen::Vector3d mean = Eigen::Vector3d(sx, sy, sz) / count;
    Eigen::Matrix3d scatter;
    scatter << sxx, sxy, sxz, sxy, syy, syz, sxz, syz, szz;
    scatter = scatter / count - mean * mean.transpose();
    // The closed-form 3x3 solver: a few times faster than the iterative one, and its loss of
    // accuracy is confined to nearly equal eigenvalues, where the normal is undefined anyway
    // and the regularised covariance barely depends on it.
    eig.computeDirect(scatter);
    Eigen::Matrix3d cov;
    // In-plane variance: the user's fixed scale, or from the neighbourhood's spread (the mean of
    // the two largest eigenvalues) as `in_plane` says, with a floor of 1 mm^2 for degenerate
    // neighbourhoods.
    const double spread = 0.5 * (eig.eigenvalues()(1) + eig.eigenvalues()(2));
    const double in_plane = params.surface_scale_m2 > 0.0
                                ? params.surface_scale_m2
                                : std::max(1e-6, spread * spread_fraction);
    if (nn.size() < 3) {
      cov = Eigen::Matrix3d::Identity() * in_plane;
    } else {
      const Eigen::Vector3d values(params.plane_epsilon * in_plane, in_plane, in_plane);
      cov = eig.eigenvectors() * values.asDiagonal() * eig.eigenvectors().transpose();
      out.normals[i] = eig.eigenvectors().col(0);
    }
    if (params.add_measurement) cov += radar::measurement_covariance(points[i], params.noise);
    out.covariances[i] = cov;
  });
  return out;
}

std::vector<Eigen::Matrix3d> estimate_covariances(const std::vector<Eigen::Vector3d>& points,
                                                  const geometry::KdTree& tree,
                                                  const CovarianceParams& params) {
  return estimate_surface(points, tree, params).covariances;
}

}  // namespace concord::radar_gicp
