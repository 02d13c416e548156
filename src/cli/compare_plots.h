// The plots of `concord compare`, one SVG series (a <g id="series-NAME">) per strategy:
//   trajectories.svg  top-down x-y of ground truth and every estimate
//   rpe.svg           translational RPE (RMSE, m) against segment length
//   error_time.svg    position error against time (no alignment: the drift as it accumulates)
#pragma once

#include <string>
#include <vector>

#include "concord/core/result.h"
#include "concord/eval/trajectory_metrics.h"
#include "concord/io/trajectory.h"

namespace concord::cli {

struct PlotSeries {
  std::string name;
  io::Trajectory trajectory;
  std::vector<eval::SegmentErrors> rpe;  // mean over seeds when repeated
};

Status write_trajectory_plot(const io::Trajectory* groundtruth,
                             const std::vector<PlotSeries>& series, const std::string& path);
Status write_rpe_plot(const std::vector<PlotSeries>& series, const std::string& path);
Status write_error_time_plot(const io::Trajectory& groundtruth,
                             const std::vector<PlotSeries>& series, const std::string& path);

}  // namespace concord::cli
