// PCL's GeneralizedIterativeClosestPoint as the in-process peer baseline (`pcl-gicp`): the same
// points concord registers, PCL's own k-NN covariances, k-d trees and optimiser. Kept in its own
// target (concord::pcl_gicp) so the library proper does not depend on PCL's registration module.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "concord/radar_gicp/gicp.h"
#include "concord/radar_gicp/odometry.h"

namespace concord::radar_gicp {

struct PclGicpParams {
  int max_iterations = 30;                     // ICP iterations (PCL: setMaximumIterations)
  double max_correspondence_distance_m = 1.0;  // same gate as concord's GICP
  int k_neighbors = 10;                        // covariance neighbourhood (PCL default 20;
                                               // 10 as concord's, for sparse radar scans)
  double transformation_epsilon = 1e-8;        // PCL's convergence test on the update
  Status validate() const;
};

// One registration of source onto target. Status: kTooFewCorrespondences for clouds under
// k_neighbors points, kNotConverged when PCL reports no convergence (estimate still given),
// kDiverged for a non-finite result.
GicpResult pcl_gicp_align(const std::vector<Eigen::Vector3d>& source,
                          const std::vector<Eigen::Vector3d>& target,
                          const Eigen::Isometry3d& initial_guess, const PclGicpParams& params);

// The baseline as an odometry back end: keeps one PCL object whose target (and its covariances)
// is rebuilt only when the submap changes, as a PCL user would.
std::unique_ptr<ScanAligner> make_pcl_gicp_aligner(const PclGicpParams& params);

}  // namespace concord::radar_gicp
