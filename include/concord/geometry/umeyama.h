// Umeyama (1991) closed-form alignment: the similarity (s, R, t) minimising
//   sum_i w_i |dst_i - (s R src_i + t)|^2
// with R a proper rotation (det +1) and s = 1 unless the scale is estimated. One implementation
// serves trajectory alignment (ATE), correspondence registration (closed form on a clique, the
// minimal solver inside RANSAC, the weighted solver inside GNC) and tests.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "concord/core/result.h"

namespace concord::geometry {

struct Similarity {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const {
    return scale * rotation * p + translation;
  }
};

// weights: empty (all 1) or one finite weight >= 0 per pair. Fails with kTooFewCorrespondences
// for fewer than 3 pairs of positive weight and with kDegenerate when the weighted source points
// are all equal (nothing fixes the rotation). Collinear points give one of the minimisers.
Result<Similarity> umeyama(const std::vector<Eigen::Vector3d>& src,
                           const std::vector<Eigen::Vector3d>& dst, bool with_scale,
                           const std::vector<double>& weights = {});

}  // namespace concord::geometry
