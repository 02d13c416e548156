// CorrespondenceSet: N putative matches (source point i <-> target point i) between two 3D point
// sets, with optional per-point covariances and weights.
//
// It is what an invariant tests pairwise and what a problem refines on. Problems that match
// other items (poses, features) have their own invariant over their own data; this set covers
// every problem whose items are 3D points (scan registration, correspondence registration).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <utility>
#include <vector>

#include "concord/core/result.h"

namespace concord {

struct CorrespondenceSet {
  std::vector<Eigen::Vector3d> source;
  std::vector<Eigen::Vector3d> target;
  // Either empty or one 3x3 covariance per correspondence (both filled or both empty).
  std::vector<Eigen::Matrix3d> source_covariance;
  std::vector<Eigen::Matrix3d> target_covariance;
  // Either empty (all weights 1) or one non-negative weight per correspondence.
  std::vector<double> weight;

  std::size_t size() const { return source.size(); }
  bool empty() const { return source.empty(); }
  bool has_covariances() const { return !source_covariance.empty(); }

  void add(const Eigen::Vector3d& source_point, const Eigen::Vector3d& target_point);
  void add(const Eigen::Vector3d& source_point, const Eigen::Vector3d& target_point,
           const Eigen::Matrix3d& source_cov, const Eigen::Matrix3d& target_cov);

  // Mean of the source points and of the target points (zero for an empty set).
  std::pair<Eigen::Vector3d, Eigen::Vector3d> centroids() const;

  // The subset at the given indices (in that order), with covariances and weights.
  CorrespondenceSet subset(const std::vector<std::size_t>& indices) const;

  // Sizes agree, every coordinate is finite, covariances are symmetric positive semi-definite
  // and weights are finite and >= 0. The message names the first offending index.
  Status validate() const;
};

}  // namespace concord
