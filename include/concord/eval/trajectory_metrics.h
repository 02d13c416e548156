// Trajectory metrics (DESIGN.md §4), as the KITTI devkit and evo define them.
//
// Relative pose error over segment length L: for every start frame i, j is the first frame whose
// ground-truth path length from i is >= L; E = (T_gt_i^-1 T_gt_j)^-1 (T_est_i^-1 T_est_j);
// translational error |trans(E)| (m; and |trans(E)| / L * 100, the devkit's percentage), rotational
// error angle(E) (deg; and angle / L, deg/m); RMSE, mean and median over the segments.
// Absolute trajectory error: RMSE of the position differences after aligning the estimate to the
// ground truth by Umeyama's method (SE(3) by default, Sim(3) or none), as `evo_ape -a` does.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "concord/core/result.h"
#include "concord/geometry/umeyama.h"
#include "concord/io/trajectory.h"

namespace concord::eval {

struct SegmentErrors {
  double length_m = 0.0;
  std::size_t segments = 0;
  double trans_rmse_m = 0.0, trans_mean_m = 0.0, trans_median_m = 0.0;
  double trans_pct = 0.0;  // mean of |trans(E)| / L * 100 (KITTI devkit)
  double rot_rmse_deg = 0.0, rot_mean_deg = 0.0, rot_median_deg = 0.0;
  double rot_deg_per_m = 0.0;  // mean of angle(E) / L
};

// Distance travelled from the first pose to each pose (sum of the position steps); its last
// value is the path length. RPE measures segments along the ground truth's.
std::vector<double> path_distances(const io::Trajectory& trajectory);
double path_length_m(const io::Trajectory& trajectory);

// gt and est must be associated pose for pose (same size). Lengths with no complete segment get
// segments = 0 (and zero errors).
Result<std::vector<SegmentErrors>> relative_pose_error(const io::Trajectory& gt,
                                                       const io::Trajectory& est,
                                                       const std::vector<double>& lengths);

enum class Alignment { kNone, kSE3, kSim3 };
Result<Alignment> parse_alignment(const std::string& name);  // none | se3 | sim3

struct AteResult {
  double rmse_m = 0.0, mean_m = 0.0, median_m = 0.0, max_m = 0.0;
  Eigen::Isometry3d alignment = Eigen::Isometry3d::Identity();  // applied to est positions
  double scale = 1.0;
};

Result<AteResult> absolute_trajectory_error(const io::Trajectory& gt, const io::Trajectory& est,
                                            Alignment alignment);

// Pairs every estimate pose with the ground-truth pose nearest in time within max_dt (seconds),
// as evo does for TUM files with different timestamps; unmatched estimates are dropped. Fails
// when nothing matches.
Result<std::pair<io::Trajectory, io::Trajectory>> associate(const io::Trajectory& gt,
                                                            const io::Trajectory& est,
                                                            double max_dt = 0.01);

// The ground-truth pose at each of `times` (ascending), interpolated between the two poses that
// bracket it: position linearly, rotation by slerp. Fails (naming the time) when a time lies
// outside the ground truth's span or between poses more than max_gap_s apart, and when the
// ground truth's times do not increase strictly.
Result<io::Trajectory> interpolate_poses(const io::Trajectory& gt, const std::vector<double>& times,
                                         double max_gap_s);

}  // namespace concord::eval
