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
#pragma once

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

  std::size_t size() const override { return points_.size(); }
  std::string name() const override { return "mahalanobis"; }
  double score(std::size_t i, std::size_t j) const override;
  double threshold() const override { return tau_; }
  void test_row(std::size_t i, std::size_t begin, std::size_t end,
                std::uint8_t* out) const override;

 private:
  MahalanobisInvariant() = default;
  // Per correspondence: source point, target point and the 6 unique covariance entries of each
  // (xx, yy, zz, xy, xz, yz), packed contiguously so one row scans memory linearly.
  struct Packed {
    double p[3], q[3];
    double cp[6], cq[6];
  };
  std::vector<Packed> points_;
  double tau_ = 0.0;
};

}  // namespace concord
