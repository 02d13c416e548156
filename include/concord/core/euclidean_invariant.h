// EuclideanInvariant: rigid motions preserve distances.
//
// For correspondences i, j between source points p and target points q:
//   d_p = |p_i - p_j|, d_q = |q_i - q_j|, score = |d_p - d_q|, consistent iff score <= epsilon.
// epsilon is in metres and should cover twice the per-point error bound (noise plus association
// error), since both endpoints of each distance carry error. An optional relative tolerance
// kappa widens the test for long distances: consistent iff |d_p - d_q| <= epsilon + kappa d_p
// (score = max(0, |d_p - d_q| - kappa d_p)); it covers errors proportional to distance, such
// as an uncertain scale (registration tries scale hypotheses on a grid and needs each to cover
// its cell) or range-proportional sensor noise.
//
// The pair test runs in single precision on coordinates relative to each cloud's centroid, so
// it vectorises 4-wide on any x86-64; the rounding error (~1e-7 of the cloud's extent, i.e.
// ~10 um at 150 m) is far below any meaningful epsilon. score() uses the same arithmetic, so
// consistent() and test_row() agree bit for bit.
#pragma once

#include <vector>

#include "concord/core/correspondence.h"
#include "concord/core/invariant.h"
#include "concord/core/result.h"

namespace concord {

struct EuclideanInvariantParams {
  double epsilon_m = 0.1;           // distance tolerance in metres
  double relative_tolerance = 0.0;  // kappa, dimensionless (0 = the plain invariant)
  Status validate() const;
};

class EuclideanInvariant final : public PairwiseInvariant {
 public:
  // Fails (kInvalidArgument / kInvalidInput) for bad params or a set that does not validate.
  static Result<EuclideanInvariant> create(const CorrespondenceSet& set,
                                           const EuclideanInvariantParams& params);

  std::size_t size() const override { return px_.size(); }
  std::string name() const override { return "euclidean"; }
  double score(std::size_t i, std::size_t j) const override;
  // epsilon as the float the test compares against, so consistent() matches test_row().
  double threshold() const override { return static_cast<double>(epsilon_f_); }
  void test_row(std::size_t i, std::size_t begin, std::size_t end,
                std::uint8_t* out) const override;

 private:
  EuclideanInvariant() = default;
  // Structure of arrays so test_row vectorises.
  std::vector<float> px_, py_, pz_, qx_, qy_, qz_;
  float epsilon_f_ = 0.0f;
  float kappa_f_ = 0.0f;
};

}  // namespace concord
