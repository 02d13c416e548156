#include "concord/core/mahalanobis_invariant.h"

#include <cmath>
#include <limits>

#include "concord/core/params.h"

namespace concord {
namespace {

// v^T (A + B) v for symmetric A, B given as (xx, yy, zz, xy, xz, yz).
inline double quadratic_form_of_sum(const double* a, const double* b, double vx, double vy,
                                    double vz) {
  const double xx = a[0] + b[0], yy = a[1] + b[1], zz = a[2] + b[2];
  const double xy = a[3] + b[3], xz = a[4] + b[4], yz = a[5] + b[5];
  return vx * vx * xx + vy * vy * yy + vz * vz * zz +
         2.0 * (vx * vy * xy + vx * vz * xz + vy * vz * yz);
}

void pack_covariance(const Eigen::Matrix3d& c, double* out) {
  out[0] = c(0, 0);
  out[1] = c(1, 1);
  out[2] = c(2, 2);
  out[3] = 0.5 * (c(0, 1) + c(1, 0));
  out[4] = 0.5 * (c(0, 2) + c(2, 0));
  out[5] = 0.5 * (c(1, 2) + c(2, 1));
}

}  // namespace

Status MahalanobisInvariantParams::validate() const {
  return validate_positive(tau, "mahalanobis invariant tau");
}

Result<MahalanobisInvariant> MahalanobisInvariant::create(
    const CorrespondenceSet& set, const MahalanobisInvariantParams& params) {
  if (Status s = params.validate(); !s.ok()) return s;
  if (!set.empty() && !set.has_covariances()) {
    return invalid_input(
        "mahalanobis invariant needs per-point covariances; the correspondence set has none");
  }
  if (Status s = set.validate(); !s.ok()) return s;
  MahalanobisInvariant inv;
  inv.tau_ = params.tau;
  inv.points_.resize(set.size());
  for (std::size_t i = 0; i < set.size(); ++i) {
    Packed& p = inv.points_[i];
    for (int k = 0; k < 3; ++k) {
      p.p[k] = set.source[i][k];
      p.q[k] = set.target[i][k];
    }
    pack_covariance(set.source_covariance[i], p.cp);
    pack_covariance(set.target_covariance[i], p.cq);
  }
  return inv;
}

double MahalanobisInvariant::score(std::size_t i, std::size_t j) const {
  const Packed& a = points_[i];
  const Packed& b = points_[j];
  const double dpx = a.p[0] - b.p[0], dpy = a.p[1] - b.p[1], dpz = a.p[2] - b.p[2];
  const double dqx = a.q[0] - b.q[0], dqy = a.q[1] - b.q[1], dqz = a.q[2] - b.q[2];
  const double dp2 = dpx * dpx + dpy * dpy + dpz * dpz;
  const double dq2 = dqx * dqx + dqy * dqy + dqz * dqz;
  if (dp2 == 0.0 && dq2 == 0.0) return 0.0;
  // sigma^2 along the unit direction u = d / |d|: d^T Sigma d / |d|^2. A zero-length side
  // borrows the other side's direction.
  const double sp2 = dp2 > 0.0 ? quadratic_form_of_sum(a.cp, b.cp, dpx, dpy, dpz) / dp2
                               : quadratic_form_of_sum(a.cp, b.cp, dqx, dqy, dqz) / dq2;
  const double sq2 = dq2 > 0.0 ? quadratic_form_of_sum(a.cq, b.cq, dqx, dqy, dqz) / dq2
                               : quadratic_form_of_sum(a.cq, b.cq, dpx, dpy, dpz) / dp2;
  const double diff = std::sqrt(dp2) - std::sqrt(dq2);
  const double variance = sp2 + sq2;
  if (!(variance > 0.0)) {
    return diff == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  }
  return diff * diff / variance;
}

void MahalanobisInvariant::test_row(std::size_t i, std::size_t begin, std::size_t end,
                                    std::uint8_t* out) const {
  for (std::size_t j = begin; j < end; ++j) out[j - begin] = score(i, j) <= tau_ ? 1 : 0;
}

}  // namespace concord
