#include "compare_plots.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "concord/io/svg.h"
#include "table.h"

namespace concord::cli {
namespace {

std::vector<Eigen::Vector2d> xy(const io::Trajectory& trajectory) {
  std::vector<Eigen::Vector2d> out;
  for (const io::StampedPose& p : trajectory)
    out.push_back(p.T_world_sensor.translation().head<2>());
  return out;
}

void legend(io::SvgCanvas& svg, const std::vector<PlotSeries>& series, double x, double y,
            bool with_groundtruth) {
  double row = y;
  if (with_groundtruth) {
    svg.line_px(x, row - 4, x + 22, row - 4, "#777", 3.0);
    svg.text_px(x + 28, row, "ground truth", 11);
    row += 16;
  }
  for (std::size_t i = 0; i < series.size(); ++i) {
    svg.line_px(x, row - 4, x + 22, row - 4, io::palette_colour(i), 2.0);
    svg.text_px(x + 28, row, series[i].name, 11);
    row += 16;
  }
}

}  // namespace

Status write_trajectory_plot(const io::Trajectory* groundtruth,
                             const std::vector<PlotSeries>& series, const std::string& path) {
  io::PlotBounds box;
  if (groundtruth) {
    for (const Eigen::Vector2d& p : xy(*groundtruth)) box.add(p);
  }
  for (const PlotSeries& s : series) {
    for (const Eigen::Vector2d& p : xy(s.trajectory)) box.add(p);
  }
  if (!box.valid()) return invalid_argument("nothing to plot: every trajectory is empty");
  box.pad(0.05);
  io::SvgCanvas svg(box.min, box.max, 1000, 900, true, 60);
  svg.axes("x (m)", "y (m)");
  if (groundtruth) {
    svg.open_group("series-groundtruth");
    svg.polyline(xy(*groundtruth), "#777", 3.5);
    svg.close_group();
  }
  for (std::size_t i = 0; i < series.size(); ++i) {
    svg.open_group("series-" + series[i].name);
    svg.polyline(xy(series[i].trajectory), io::palette_colour(i), 1.6);
    svg.close_group();
  }
  svg.text_px(60, 30, "Trajectories, top-down", 15);
  legend(svg, series, 760, 60, groundtruth != nullptr);
  return svg.write(path);
}

Status write_rpe_plot(const std::vector<PlotSeries>& series, const std::string& path) {
  io::PlotBounds box;
  for (const PlotSeries& s : series) {
    for (const eval::SegmentErrors& e : s.rpe) {
      if (e.segments > 0) box.add({e.length_m, e.trans_rmse_m});
    }
  }
  if (!box.valid()) return invalid_argument("no segment errors to plot");
  box.min.y() = 0.0;
  box.min.x() = 0.0;
  box.pad(0.04);
  io::SvgCanvas svg(box.min, box.max, 1000, 650, false, 70);
  svg.axes("segment length (m)", "translational RPE, RMSE (m)");
  for (std::size_t i = 0; i < series.size(); ++i) {
    std::vector<Eigen::Vector2d> points;
    for (const eval::SegmentErrors& e : series[i].rpe) {
      if (e.segments > 0) points.push_back({e.length_m, e.trans_rmse_m});
    }
    svg.open_group("series-" + series[i].name);
    svg.polyline(points, io::palette_colour(i), 2.0);
    for (const Eigen::Vector2d& p : points) svg.circle(p, 3.0, io::palette_colour(i));
    svg.close_group();
  }
  svg.text_px(70, 30, "Segment relative pose error (KITTI definition)", 15);
  legend(svg, series, 90, 60, false);
  return svg.write(path);
}

Status write_error_time_plot(const io::Trajectory& groundtruth,
                             const std::vector<PlotSeries>& series, const std::string& path) {
  if (groundtruth.empty()) return invalid_argument("no ground truth to plot errors against");
  std::vector<std::vector<Eigen::Vector2d>> curves;
  io::PlotBounds box;
  for (const PlotSeries& s : series) {
    std::vector<Eigen::Vector2d> curve;
    const std::size_t n = std::min(s.trajectory.size(), groundtruth.size());
    for (std::size_t i = 0; i < n; ++i) {
      const double error = (s.trajectory[i].T_world_sensor.translation() -
                            groundtruth[i].T_world_sensor.translation())
                               .norm();
      curve.push_back({groundtruth[i].time - groundtruth.front().time, error});
      box.add(curve.back());
    }
    curves.push_back(std::move(curve));
  }
  if (!box.valid()) return invalid_argument("no poses to plot");
  box.min.y() = 0.0;
  box.pad(0.03);
  io::SvgCanvas svg(box.min, box.max, 1000, 650, false, 70);
  svg.axes("time (s)", "position error (m), no alignment");
  for (std::size_t i = 0; i < series.size(); ++i) {
    svg.open_group("series-" + series[i].name);
    svg.polyline(curves[i], io::palette_colour(i), 1.6);
    svg.close_group();
  }
  svg.text_px(70, 30, "Position error over time", 15);
  legend(svg, series, 90, 60, false);
  return svg.write(path);
}

}  // namespace concord::cli
