// How odometry runs are scored and reported: RPE + SE(3)-aligned ATE against ground truth, and
// the `rpe` object shared by `concord eval`, `concord odometry` and summary.json (DESIGN.md §6):
// {"<L>": {"trans_rmse_m":…, "trans_mean_m":…, "trans_pct":…, "rot_rmse_deg":…,
//  "rot_deg_per_m":…, "segments":…}, …}; and, on labelled sequences, the rejection by label.
#pragma once

#include <vector>

#include "concord/eval/rejection_by_label.h"
#include "concord/eval/trajectory_metrics.h"
#include "concord/io/json.h"

namespace concord::cli {

io::Json rpe_to_json(const std::vector<eval::SegmentErrors>& rpe);

// {"static": {"matched": n, "kept": k}, "ghost": {...}, "clutter": {...}, "dynamic": {...}}:
// stats.json (per scan and in total) and summary.json.
io::Json by_label_to_json(const eval::RejectionByLabel& tally);

struct TrajectoryMetrics {
  std::vector<eval::SegmentErrors> rpe;  // one per requested length
  double ate_rmse_m = 0.0;               // after SE(3) Umeyama alignment
};

// `est` pose for pose against `gt` (as odometry writes them: one pose per scan).
Result<TrajectoryMetrics> evaluate_trajectory(const io::Trajectory& gt, const io::Trajectory& est,
                                              const std::vector<double>& lengths);

}  // namespace concord::cli
