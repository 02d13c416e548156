#include "concord/core/correspondence.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace concord {
namespace {

bool is_finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// Symmetric (relative tolerance) and no eigenvalue below -tolerance * scale.
bool is_psd_covariance(const Eigen::Matrix3d& c) {
  if (!c.allFinite()) return false;
  const double scale = std::max(1e-300, c.cwiseAbs().maxCoeff());
  if ((c - c.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return false;
  // No eigenvalue below -tolerance  <=>  C + tolerance I positive definite: positive pivots of
  // its LDL^T factorisation (Cholesky without the square roots; backward stable) instead of an
  // eigensolver, on every correspondence of every PCM stage, written out for 3x3 (Eigen's
  // general LLT took most of these checks' time). (The closed-form eigenvalues are no
  // substitute: near repeated eigenvalues, as in a rank-one needle, their error is ~1e-8 of the
  // scale.)
  const double shift = 1e-9 * scale;
  const double d0 = c(0, 0) + shift;
  if (!(d0 > 0.0)) return false;
  const double l10 = c(1, 0) / d0, l20 = c(2, 0) / d0;
  const double d1 = c(1, 1) + shift - l10 * c(1, 0);
  if (!(d1 > 0.0)) return false;
  const double e21 = c(2, 1) - l20 * c(1, 0);  // d1 * l21
  const double d2 = c(2, 2) + shift - l20 * c(2, 0) - e21 * e21 / d1;
  return d2 > 0.0;
}

}  // namespace

void CorrespondenceSet::add(const Eigen::Vector3d& source_point,
                            const Eigen::Vector3d& target_point) {
  source.push_back(source_point);
  target.push_back(target_point);
}

void CorrespondenceSet::add(const Eigen::Vector3d& source_point,
                            const Eigen::Vector3d& target_point, const Eigen::Matrix3d& source_cov,
                            const Eigen::Matrix3d& target_cov) {
  add(source_point, target_point);
  source_covariance.push_back(source_cov);
  target_covariance.push_back(target_cov);
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> CorrespondenceSet::centroids() const {
  Eigen::Vector3d source_sum = Eigen::Vector3d::Zero(), target_sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < size(); ++i) {
    source_sum += source[i];
    target_sum += target[i];
  }
  if (empty()) return {source_sum, target_sum};
  return {source_sum / static_cast<double>(size()), target_sum / static_cast<double>(size())};
}

CorrespondenceSet CorrespondenceSet::subset(const std::vector<std::size_t>& indices) const {
  CorrespondenceSet out;
  out.source.reserve(indices.size());
  out.target.reserve(indices.size());
  for (const std::size_t i : indices) {
    out.source.push_back(source[i]);
    out.target.push_back(target[i]);
    if (has_covariances()) {
      out.source_covariance.push_back(source_covariance[i]);
      out.target_covariance.push_back(target_covariance[i]);
    }
    if (!weight.empty()) out.weight.push_back(weight[i]);
  }
  return out;
}

Status CorrespondenceSet::validate() const {
  const std::size_t n = source.size();
  if (target.size() != n) {
    return invalid_input("correspondence set: " + std::to_string(n) + " source points but " +
                         std::to_string(target.size()) + " target points");
  }
  if (source_covariance.size() != target_covariance.size() ||
      (!source_covariance.empty() && source_covariance.size() != n)) {
    return invalid_input("correspondence set: covariances must be empty or one per point (" +
                         std::to_string(n) + " points, " +
                         std::to_string(source_covariance.size()) + " source and " +
                         std::to_string(target_covariance.size()) + " target covariances)");
  }
  if (!weight.empty() && weight.size() != n) {
    return invalid_input("correspondence set: " + std::to_string(weight.size()) + " weights for " +
                         std::to_string(n) + " correspondences");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_finite(source[i]) || !is_finite(target[i])) {
      return invalid_input("correspondence " + std::to_string(i) + ": non-finite coordinate");
    }
    if (has_covariances() &&
        (!is_psd_covariance(source_covariance[i]) || !is_psd_covariance(target_covariance[i]))) {
      return invalid_input("correspondence " + std::to_string(i) +
                           ": covariance is not symmetric positive semi-definite");
    }
    if (!weight.empty() && !(std::isfinite(weight[i]) && weight[i] >= 0.0)) {
      return invalid_input("correspondence " + std::to_string(i) +
                           ": weight must be finite and >= 0");
    }
  }
  return ok_status();
}

}  // namespace concord
