#include "concord/core/mahalanobis_invariant.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "concord/core/params.h"

namespace concord {
namespace {

// Everything one pair needs, gathered from the arrays.
struct PairTerms {
  float dp[3], dq[3];
  float sp[6], sq[6];  // Sigma_i + Sigma_j for source and target
};

// v^T S v for symmetric S given as (xx, yy, zz, xy, xz, yz).
inline float quadratic_form(const float* c, float x, float y, float z) {
  return x * x * c[0] + y * y * c[1] + z * z * c[2] + 2.0f * (x * y * c[3] + x * z * c[4] + y * z * c[5]);
}

// z^2 as numerator / denominator. Each side's direction is its own difference vector; `fast`
// assumes both sides have non-zero length (the row loop, which GCC vectorises only without
// selects), the general form lets a zero-length side take the other side's direction. For
// non-degenerate pairs both forms do the same float operations, so they agree exactly.
struct ZSquared {
  float numerator, denominator;
};

inline float squared_norm(const float* d) { return d[0] * d[0] + d[1] * d[1] + d[2] * d[2]; }

inline ZSquared z_squared_fast(const PairTerms& t) {
  const float dp2 = squared_norm(t.dp), dq2 = squared_norm(t.dq);
  const float qp = quadratic_form(t.sp, t.dp[0], t.dp[1], t.dp[2]);  // sigma_p^2 * dp2
  const float qq = quadratic_form(t.sq, t.dq[0], t.dq[1], t.dq[2]);  // sigma_q^2 * dq2
  const float diff = std::sqrt(dp2) - std::sqrt(dq2);
  return {diff * diff * dp2 * dq2, qp * dq2 + qq * dp2};
}

inline ZSquared z_squared(const PairTerms& t) {
  const float dp2 = squared_norm(t.dp), dq2 = squared_norm(t.dq);
  if (dp2 > 0.0f && dq2 > 0.0f) return z_squared_fast(t);
  const float* up = dp2 > 0.0f ? t.dp : t.dq;
  const float* uq = dq2 > 0.0f ? t.dq : t.dp;
  const float lp2 = dp2 > 0.0f ? dp2 : dq2;
  const float lq2 = dq2 > 0.0f ? dq2 : dp2;
  const float qp = quadratic_form(t.sp, up[0], up[1], up[2]);
  const float qq = quadratic_form(t.sq, uq[0], uq[1], uq[2]);
  const float diff = std::sqrt(dp2) - std::sqrt(dq2);
  return {diff * diff * lp2 * lq2, qp * lq2 + qq * lp2};
}

// Consistent iff z^2 <= tau, where a zero numerator (equal distances, or both sides of zero
// length) always is and x / 0 for x > 0 is +inf.
inline bool within(const ZSquared& z, float tau) {
  return (z.numerator / z.denominator <= tau) | (z.numerator == 0.0f);
}

void pack_covariance(const Eigen::Matrix3d& c, std::vector<float>* out, std::size_t i) {
  out[0][i] = static_cast<float>(c(0, 0));
  out[1][i] = static_cast<float>(c(1, 1));
  out[2][i] = static_cast<float>(c(2, 2));
  out[3][i] = static_cast<float>(0.5 * (c(0, 1) + c(1, 0)));
  out[4][i] = static_cast<float>(0.5 * (c(0, 2) + c(2, 0)));
  out[5][i] = static_cast<float>(0.5 * (c(1, 2) + c(2, 1)));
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
  inv.tau_ = static_cast<float>(params.tau);
  const std::size_t n = set.size();
  for (auto& v : inv.p_) v.resize(n);
  for (auto& v : inv.q_) v.resize(n);
  for (auto& v : inv.cp_) v.resize(n);
  for (auto& v : inv.cq_) v.resize(n);
  const auto [source_centroid, target_centroid] = set.centroids();
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      inv.p_[k][i] = static_cast<float>(set.source[i][k] - source_centroid[k]);
      inv.q_[k][i] = static_cast<float>(set.target[i][k] - target_centroid[k]);
    }
    pack_covariance(set.source_covariance[i], inv.cp_, i);
    pack_covariance(set.target_covariance[i], inv.cq_, i);
  }
  return inv;
}

double MahalanobisInvariant::score(std::size_t i, std::size_t j) const {
  PairTerms t;
  for (int k = 0; k < 3; ++k) {
    t.dp[k] = p_[k][i] - p_[k][j];
    t.dq[k] = q_[k][i] - q_[k][j];
  }
  for (int k = 0; k < 6; ++k) {
    t.sp[k] = cp_[k][i] + cp_[k][j];
    t.sq[k] = cq_[k][i] + cq_[k][j];
  }
  const ZSquared z = z_squared(t);
  if (z.numerator == 0.0f) return 0.0;
  // Rounding can make the denominator of a near-singular covariance slightly negative: clamp
  // to 0 (consistent), as within() treats it.
  return std::max(0.0f, z.numerator / z.denominator);
}

void MahalanobisInvariant::test_row(std::size_t i, std::size_t begin, std::size_t end,
                                    std::uint8_t* out) const {
  // Plain local pointers and scalars (no arrays of pointers): what GCC's vectoriser needs.
  const float* __restrict px = p_[0].data();
  const float* __restrict py = p_[1].data();
  const float* __restrict pz = p_[2].data();
  const float* __restrict qx = q_[0].data();
  const float* __restrict qy = q_[1].data();
  const float* __restrict qz = q_[2].data();
  const float* __restrict cp0 = cp_[0].data();
  const float* __restrict cp1 = cp_[1].data();
  const float* __restrict cp2 = cp_[2].data();
  const float* __restrict cp3 = cp_[3].data();
  const float* __restrict cp4 = cp_[4].data();
  const float* __restrict cp5 = cp_[5].data();
  const float* __restrict cq0 = cq_[0].data();
  const float* __restrict cq1 = cq_[1].data();
  const float* __restrict cq2 = cq_[2].data();
  const float* __restrict cq3 = cq_[3].data();
  const float* __restrict cq4 = cq_[4].data();
  const float* __restrict cq5 = cq_[5].data();
  const float pxi = px[i], pyi = py[i], pzi = pz[i], qxi = qx[i], qyi = qy[i], qzi = qz[i];
  const float cpi0 = cp0[i], cpi1 = cp1[i], cpi2 = cp2[i], cpi3 = cp3[i], cpi4 = cp4[i],
              cpi5 = cp5[i];
  const float cqi0 = cq0[i], cqi1 = cq1[i], cqi2 = cq2[i], cqi3 = cq3[i], cqi4 = cq4[i],
              cqi5 = cq5[i];
  const float tau = tau_;
  std::uint8_t* __restrict o = out;
  // Vectorised pass in blocks, writing 32-bit flags (the same lane width as the floats, which
  // GCC needs to vectorise); bit 1 marks pairs with a zero-length side, recomputed below.
  constexpr std::size_t kBlock = 256;
  std::int32_t flags[kBlock];
  for (std::size_t block = begin; block < end; block += kBlock) {
    const std::size_t count = std::min(kBlock, end - block);
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t j = block + k;
      const PairTerms t{{pxi - px[j], pyi - py[j], pzi - pz[j]},
                        {qxi - qx[j], qyi - qy[j], qzi - qz[j]},
                        {cpi0 + cp0[j], cpi1 + cp1[j], cpi2 + cp2[j], cpi3 + cp3[j],
                         cpi4 + cp4[j], cpi5 + cp5[j]},
                        {cqi0 + cq0[j], cqi1 + cq1[j], cqi2 + cq2[j], cqi3 + cq3[j],
                         cqi4 + cq4[j], cqi5 + cq5[j]}};
      const ZSquared z = z_squared_fast(t);
      const std::int32_t consistent =
          (z.numerator / z.denominator <= tau) | (z.numerator == 0.0f);
      const std::int32_t degenerate =
          (squared_norm(t.dp) == 0.0f) | (squared_norm(t.dq) == 0.0f);
      flags[k] = consistent | (degenerate << 1);
    }
    for (std::size_t k = 0; k < count; ++k) o[block - begin + k] = static_cast<std::uint8_t>(flags[k]);
  }
  for (std::size_t j = begin; j < end; ++j) {
    if (o[j - begin] & 2) o[j - begin] = score(i, j) <= threshold() ? 1 : 0;
  }
}

}  // namespace concord
