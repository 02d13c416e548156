// MahalanobisInvariant: the uncertainty-aware distance invariant (DESIGN.md §3).
//
// Each point carries a 3x3 covariance (from the radar measurement model, and optionally its
// local-surface/association covariance). The distance difference is normalised by its standard
// deviation along the line joining the points:
//   u_p = (p_i - p_j) / d_p,   sigma_p^2 = u_p^T (Sigma_pi + Sigma_pj) u_p   (same for q)
//   score = z^2 = (d_p - d_q)^2 / (sigma_p^2 + sigma_q^2),   consistent iff z^2 <= tau.
// tau comes from chi^2 with 1 degree of freedom: 6.63 is its 0.99 quantile (the default: a
// correct pair is rejected 1% of the time under the noise model), 3.84 the 0.95 quantile.
// When d_p is zero its direction is undefined and u_q is used for both (and vice versa); when
// both are zero the pair is consistent. A zero total variance gives score 0 for identical
// distances and +inf otherwise.
//
// Like EuclideanInvariant, the test runs in single precision on centroid-relative coordinates
// (vectorised); with sigma_p^2 + sigma_q^2 on one denominator it needs one division per pair:
//   z^2 = (d_p - d_q)^2 |d_p|^2 |d_q|^2 / (Q_p |d_q|^2 + Q_q |d_p|^2),  Q = d^T (Sigma_i + Sigma_j) d.
#pragma once

#include <cstdint>
#include <vector>

#include "concord/core/correspondence.h"
#include "concord/core/invariant.h"
#include "concord/core/result.h"

namespace concord {

struct MahalanobisInvariantParams {
  double tau = 6.63;  // chi^2(1) threshold on z^2
  Status validate() const;
};

class MahalanobisInvariant final : public PairwiseInvariant {
 public:
  // Fails when the set has no covariances, does not validate, or params are bad.
  static Result<MahalanobisInvariant> create(const CorrespondenceSet& set,
                                             const MahalanobisInvariantParams& params);

  std::size_t size() const override { return p_[0].size(); }
  std::string name() const override { return "mahalanobis"; }
  double score(std::size_t i, std::size_t j) const override;
  // tau as the float the test compares against, so consistent() matches test_row().
  double threshold() const override { return static_cast<double>(tau_); }
  void test_row(std::size_t i, std::size_t begin, std::size_t end,
                std::uint8_t* out) const override;

 private:
  MahalanobisInvariant() = default;
  // Structure of arrays: coordinates, then covariance entries xx, yy, zz, xy, xz, yz.
  std::vector<float> p_[3], q_[3], cp_[6], cq_[6];
  float tau_ = 0.0f;
};

}  // namespace concord
