#include "concord/radar_gicp/pcl_gicp.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>

#include <chrono>
#include <cmath>

namespace concord::radar_gicp {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// PCL's GICP with read access to what its public interface does not report: the iterations it
// ran and its target k-d tree (to count the matches inside the gate at the solution, which PCL
// computes every iteration but does not return).
class Gicp final : public pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> {
 public:
  int iterations_run() const { return nr_iterations_; }

  // Source indices whose nearest target point, with the source at the final pose (`aligned`,
  // as align() returns it), is within the correspondence gate: the matches PCL's last iteration
  // optimised over (its loop re-associates before each solve with this same test).
  std::vector<std::size_t> gated_sources(const Cloud& aligned) const {
    std::vector<std::size_t> gated;
    pcl::Indices index(1);
    std::vector<float> squared_distance(1);
    const double gate2 = corr_dist_threshold_ * corr_dist_threshold_;
    for (std::size_t i = 0; i < aligned.size(); ++i) {
      if (tree_->nearestKSearch(aligned[i], 1, index, squared_distance) == 1 &&
          squared_distance[0] < gate2) {
        gated.push_back(i);
      }
    }
    return gated;
  }
};

Cloud::Ptr to_pcl(const std::vector<Eigen::Vector3d>& points) {
  Cloud::Ptr cloud(new Cloud);
  cloud->reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                   static_cast<float>(p.z())));
  }
  return cloud;
}

void configure(Gicp& gicp, const PclGicpParams& params) {
  gicp.setMaximumIterations(params.max_iterations);
  gicp.setMaxCorrespondenceDistance(params.max_correspondence_distance_m);
  gicp.setCorrespondenceRandomness(params.k_neighbors);
  gicp.setTransformationEpsilon(params.transformation_epsilon);
}

GicpResult run(Gicp& gicp, std::size_t source_size, std::size_t target_size,
               const Eigen::Isometry3d& guess, const PclGicpParams& params) {
  const auto start = std::chrono::steady_clock::now();
  GicpResult result;
  result.T_target_source = guess;
  const std::size_t needed = static_cast<std::size_t>(params.k_neighbors);
  if (source_size < needed || target_size < needed) {
    result.status =
        Status(StatusCode::kTooFewCorrespondences,
               "PCL GICP needs at least k_neighbors = " + std::to_string(params.k_neighbors) +
                   " points per cloud");
    return result;
  }
  Cloud aligned;
  gicp.align(aligned, guess.matrix().cast<float>());
  const Eigen::Matrix4d t = gicp.getFinalTransformation().cast<double>();
  if (!t.allFinite()) {
    result.status = Status(StatusCode::kDiverged, "PCL GICP returned a non-finite transform");
  } else {
    result.T_target_source.matrix() = t;
    // PCL works in float; re-orthonormalise so the pose is a proper rotation.
    result.T_target_source.linear() =
        Eigen::Quaterniond(result.T_target_source.linear()).normalized().toRotationMatrix();
    // PCL also marks the run converged when it stops at the iteration limit.
    result.iterations = gicp.iterations_run();
    if (!gicp.hasConverged() || result.iterations >= params.max_iterations) {
      result.status = Status(
          StatusCode::kNotConverged,
          "PCL GICP did not converge in " + std::to_string(params.max_iterations) + " iterations");
    }
  }
  result.timings.total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.timings.solve_s = result.timings.total_s;
  // Counted after the clock stops: reporting is not part of PCL's registration time.
  if (result.status.code() != StatusCode::kDiverged) {
    // PCL's GICP uses every match within its distance gate: all matched, all kept.
    result.inliers = gicp.gated_sources(aligned);
    result.matched = result.inliers;
    result.correspondences = result.inliers.size();
  }
  return result;
}

class PclGicpAligner final : public ScanAligner {
 public:
  explicit PclGicpAligner(const PclGicpParams& params) : params_(params) {
    configure(gicp_, params);
  }
  void set_target(const PreparedCloud& target) override {
    target_size_ = target.size();
    gicp_.setInputTarget(to_pcl(target.points));
  }
  GicpResult align(const PreparedCloud& source, const Eigen::Isometry3d& guess,
                   const AlignmentPriors&) override {
    gicp_.setInputSource(to_pcl(source.points));
    return run(gicp_, source.size(), target_size_, guess, params_);
  }

 private:
  PclGicpParams params_;
  Gicp gicp_;
  std::size_t target_size_ = 0;
};

}  // namespace

GicpResult pcl_gicp_align(const std::vector<Eigen::Vector3d>& source,
                          const std::vector<Eigen::Vector3d>& target,
                          const Eigen::Isometry3d& initial_guess, const PclGicpParams& params) {
  if (Status s = params.validate(); !s.ok()) {
    GicpResult result;
    result.status = s;
    return result;
  }
  Gicp gicp;
  configure(gicp, params);
  const auto start = std::chrono::steady_clock::now();
  gicp.setInputSource(to_pcl(source));
  gicp.setInputTarget(to_pcl(target));
  GicpResult result = run(gicp, source.size(), target.size(), initial_guess, params);
  result.timings.total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::unique_ptr<ScanAligner> make_pcl_gicp_aligner(const PclGicpParams& params) {
  return std::make_unique<PclGicpAligner>(params);
}

}  // namespace concord::radar_gicp
