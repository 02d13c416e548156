#include "concord/geometry/umeyama.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <string>

namespace concord::geometry {

Result<Similarity> umeyama(const std::vector<Eigen::Vector3d>& src,
                           const std::vector<Eigen::Vector3d>& dst, bool with_scale,
                           const std::vector<double>& weights) {
  if (src.size() != dst.size()) {
    return invalid_input("umeyama: " + std::to_string(src.size()) + " source and " +
                         std::to_string(dst.size()) + " target points");
  }
  if (!weights.empty() && weights.size() != src.size()) {
    return invalid_input("umeyama: " + std::to_string(weights.size()) + " weights for " +
                         std::to_string(src.size()) + " pairs");
  }
  auto weight = [&](std::size_t i) { return weights.empty() ? 1.0 : weights[i]; };
  double total = 0.0;
  std::size_t positive = 0;
  Eigen::Vector3d mu_s = Eigen::Vector3d::Zero(), mu_d = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < src.size(); ++i) {
    const double w = weight(i);
    if (!(std::isfinite(w) && w >= 0.0)) {
      return invalid_input("umeyama: weight " + std::to_string(i) + " is not finite and >= 0");
    }
    if (w > 0.0) ++positive;
    total += w;
    mu_s += w * src[i];
    mu_d += w * dst[i];
  }
  if (positive < 3) {
    return Status(
        StatusCode::kTooFewCorrespondences,
        "umeyama: needs >= 3 pairs with positive weight, got " + std::to_string(positive));
  }
  mu_s /= total;
  mu_d /= total;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double var_s = 0.0;
  for (std::size_t i = 0; i < src.size(); ++i) {
    const double w = weight(i);
    if (w == 0.0) continue;
    const Eigen::Vector3d ds = src[i] - mu_s;
    cov += w * (dst[i] - mu_d) * ds.transpose();
    var_s += w * ds.squaredNorm();
  }
  cov /= total;
  var_s /= total;
  // Relative test: coordinates far from the origin leave rounding-level variance.
  if (!(var_s > 1e-24 * (1.0 + mu_s.squaredNorm()))) {
    return Status(StatusCode::kDegenerate, "umeyama: all source points are equal");
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d reflect = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) reflect(2, 2) = -1.0;
  Similarity out;
  out.rotation = svd.matrixU() * reflect * svd.matrixV().transpose();
  out.scale = with_scale ? (svd.singularValues().asDiagonal() * reflect).trace() / var_s : 1.0;
  out.translation = mu_d - out.scale * out.rotation * mu_s;
  return out;
}

}  // namespace concord::geometry
