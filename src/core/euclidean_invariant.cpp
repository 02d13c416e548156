#include "concord/core/euclidean_invariant.h"

#include <algorithm>
#include <cmath>

#include "concord/core/params.h"

namespace concord {

Status EuclideanInvariantParams::validate() const {
  if (Status s = validate_positive(epsilon_m, "euclidean invariant epsilon_m"); !s.ok()) return s;
  if (!(std::isfinite(relative_tolerance) && relative_tolerance >= 0.0)) {
    return invalid_argument("euclidean invariant relative_tolerance must be finite and >= 0");
  }
  return ok_status();
}

namespace {

// The one pair computation behind score() and test_row(): max(0, |d_p - d_q| - kappa d_p) in
// float (exactly |d_p - d_q| for kappa = 0).
inline float distance_difference(float dpx, float dpy, float dpz, float dqx, float dqy, float dqz,
                                 float kappa) {
  const float dp = std::sqrt(dpx * dpx + dpy * dpy + dpz * dpz);
  const float dq = std::sqrt(dqx * dqx + dqy * dqy + dqz * dqz);
  return std::max(0.0f, std::abs(dp - dq) - kappa * dp);
}

}  // namespace

Result<EuclideanInvariant> EuclideanInvariant::create(const CorrespondenceSet& set,
                                                      const EuclideanInvariantParams& params) {
  if (Status s = params.validate(); !s.ok()) return s;
  if (Status s = set.validate(); !s.ok()) return s;
  EuclideanInvariant inv;
  inv.epsilon_f_ = static_cast<float>(params.epsilon_m);
  inv.kappa_f_ = static_cast<float>(params.relative_tolerance);
  const std::size_t n = set.size();
  const auto [source_centroid, target_centroid] = set.centroids();
  for (auto* v : {&inv.px_, &inv.py_, &inv.pz_, &inv.qx_, &inv.qy_, &inv.qz_}) v->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f p = (set.source[i] - source_centroid).cast<float>();
    const Eigen::Vector3f q = (set.target[i] - target_centroid).cast<float>();
    inv.px_[i] = p.x();
    inv.py_[i] = p.y();
    inv.pz_[i] = p.z();
    inv.qx_[i] = q.x();
    inv.qy_[i] = q.y();
    inv.qz_[i] = q.z();
  }
  return inv;
}

double EuclideanInvariant::score(std::size_t i, std::size_t j) const {
  return distance_difference(px_[i] - px_[j], py_[i] - py_[j], pz_[i] - pz_[j], qx_[i] - qx_[j],
                             qy_[i] - qy_[j], qz_[i] - qz_[j], kappa_f_);
}

// The loop the compiler vectorises (restrict: the output bytes alias nothing).
void EuclideanInvariant::test_row(std::size_t i, std::size_t begin, std::size_t end,
                                  std::uint8_t* out) const {
  const float pxi = px_[i], pyi = py_[i], pzi = pz_[i];
  const float qxi = qx_[i], qyi = qy_[i], qzi = qz_[i];
  const float eps = epsilon_f_, kappa = kappa_f_;
  const float* __restrict px = px_.data();
  const float* __restrict py = py_.data();
  const float* __restrict pz = pz_.data();
  const float* __restrict qx = qx_.data();
  const float* __restrict qy = qy_.data();
  const float* __restrict qz = qz_.data();
  std::uint8_t* __restrict o = out;
  for (std::size_t j = begin; j < end; ++j) {
    o[j - begin] = distance_difference(pxi - px[j], pyi - py[j], pzi - pz[j], qxi - qx[j],
                                       qyi - qy[j], qzi - qz[j], kappa) <= eps
                       ? 1
                       : 0;
  }
}

}  // namespace concord
