#include "concord/core/euclidean_invariant.h"

#include <cmath>

#include "concord/core/params.h"

namespace concord {

Status EuclideanInvariantParams::validate() const {
  return validate_positive(epsilon_m, "euclidean invariant epsilon_m");
}

Result<EuclideanInvariant> EuclideanInvariant::create(const CorrespondenceSet& set,
                                                      const EuclideanInvariantParams& params) {
  if (Status s = params.validate(); !s.ok()) return s;
  if (Status s = set.validate(); !s.ok()) return s;
  EuclideanInvariant inv;
  inv.epsilon_ = params.epsilon_m;
  const std::size_t n = set.size();
  for (auto* v : {&inv.px_, &inv.py_, &inv.pz_, &inv.qx_, &inv.qy_, &inv.qz_}) v->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    inv.px_[i] = set.source[i].x();
    inv.py_[i] = set.source[i].y();
    inv.pz_[i] = set.source[i].z();
    inv.qx_[i] = set.target[i].x();
    inv.qy_[i] = set.target[i].y();
    inv.qz_[i] = set.target[i].z();
  }
  return inv;
}

double EuclideanInvariant::score(std::size_t i, std::size_t j) const {
  const double dpx = px_[i] - px_[j], dpy = py_[i] - py_[j], dpz = pz_[i] - pz_[j];
  const double dqx = qx_[i] - qx_[j], dqy = qy_[i] - qy_[j], dqz = qz_[i] - qz_[j];
  const double dp = std::sqrt(dpx * dpx + dpy * dpy + dpz * dpz);
  const double dq = std::sqrt(dqx * dqx + dqy * dqy + dqz * dqz);
  return std::abs(dp - dq);
}

// Same arithmetic as score(), written over the arrays so the compiler vectorises the loop
// (IEEE sqrt is exact in SIMD too, so both agree bit for bit).
void EuclideanInvariant::test_row(std::size_t i, std::size_t begin, std::size_t end,
                                  std::uint8_t* out) const {
  const double pxi = px_[i], pyi = py_[i], pzi = pz_[i];
  const double qxi = qx_[i], qyi = qy_[i], qzi = qz_[i];
  const double eps = epsilon_;
  const double* px = px_.data();
  const double* py = py_.data();
  const double* pz = pz_.data();
  const double* qx = qx_.data();
  const double* qy = qy_.data();
  const double* qz = qz_.data();
  for (std::size_t j = begin; j < end; ++j) {
    const double dpx = pxi - px[j], dpy = pyi - py[j], dpz = pzi - pz[j];
    const double dqx = qxi - qx[j], dqy = qyi - qy[j], dqz = qzi - qz[j];
    const double dp = std::sqrt(dpx * dpx + dpy * dpy + dpz * dpz);
    const double dq = std::sqrt(dqx * dqx + dqy * dqy + dqz * dqz);
    out[j - begin] = std::abs(dp - dq) <= eps ? 1 : 0;
  }
}

}  // namespace concord
