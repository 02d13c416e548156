#include "metrics_json.h"

#include "cli_common.h"

namespace concord::cli {

io::Json rpe_to_json(const std::vector<eval::SegmentErrors>& rpe) {
  io::Json out = io::Json::object();
  for (const eval::SegmentErrors& s : rpe) {
    io::Json j = io::Json::object();
    // A length no segment reaches (a trajectory shorter than it) has no error: null, not 0.
    const auto value = [&s](double v) { return s.segments > 0 ? io::Json(v) : io::Json(); };
    j["trans_rmse_m"] = value(s.trans_rmse_m);
    j["trans_mean_m"] = value(s.trans_mean_m);
    j["trans_median_m"] = value(s.trans_median_m);
    j["trans_pct"] = value(s.trans_pct);
    j["rot_rmse_deg"] = value(s.rot_rmse_deg);
    j["rot_mean_deg"] = value(s.rot_mean_deg);
    j["rot_deg_per_m"] = value(s.rot_deg_per_m);
    j["segments"] = s.segments;
    out[format_length(s.length_m)] = j;
  }
  return out;
}

Result<TrajectoryMetrics> evaluate_trajectory(const io::Trajectory& gt, const io::Trajectory& est,
                                              const std::vector<double>& lengths) {
  Result<std::vector<eval::SegmentErrors>> rpe = eval::relative_pose_error(gt, est, lengths);
  if (!rpe.ok()) return rpe.status();
  Result<eval::AteResult> ate = eval::absolute_trajectory_error(gt, est, eval::Alignment::kSE3);
  if (!ate.ok()) return ate.status();
  return TrajectoryMetrics{std::move(*rpe), ate->rmse_m};
}

io::Json by_label_to_json(const eval::RejectionByLabel& tally) {
  io::Json out = io::Json::object();
  for (const io::DetectionLabel label : eval::RejectionByLabel::kAllLabels) {
    io::Json j = io::Json::object();
    j["matched"] = tally.matched_of(label);
    j["kept"] = tally.kept_of(label);
    out[std::string(io::to_string(label))] = std::move(j);
  }
  return out;
}

}  // namespace concord::cli
