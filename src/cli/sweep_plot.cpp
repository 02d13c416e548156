#include "sweep_plot.h"

#include <cmath>
#include <limits>

#include "cli_common.h"
#include "concord/io/svg.h"

namespace concord::cli {

Status write_sweep_plot(const std::string& title, const std::string& x_title,
                        const std::string& y_title, const std::vector<std::string>& x_values,
                        const std::vector<SweepSeries>& series, const std::string& path) {
  std::vector<double> x(x_values.size());
  bool numeric = true;
  for (std::size_t i = 0; i < x_values.size(); ++i) {
    numeric = parse_number(x_values[i], &x[i]) && numeric;
  }
  if (!numeric) {
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<double>(i);
  }
  double y_max = 0.0;
  for (const SweepSeries& s : series) {
    for (const double y : s.y) {
      if (std::isfinite(y)) y_max = std::max(y_max, y);
    }
  }
  if (x.empty() || !(y_max > 0.0)) return invalid_argument("no values to plot for " + x_title);
  double x_min = x.front(), x_max = x.front();
  for (const double v : x) {
    x_min = std::min(x_min, v);
    x_max = std::max(x_max, v);
  }
  const double span = std::max(x_max - x_min, 1e-9);
  io::SvgCanvas svg({x_min - 0.05 * span, 0.0}, {x_max + 0.05 * span, 1.08 * y_max}, 1000, 650,
                    false, 70);
  svg.axes(numeric ? x_title : "", y_title);
  if (!numeric) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const Eigen::Vector2d p = svg.to_px({x[i], 0.0});
      svg.text_px(p.x(), p.y() + 18, x_values[i], 12, "#222", "middle");
    }
    svg.text_px(500, 640, x_title, 13, "#222", "middle");
  }
  for (std::size_t k = 0; k < series.size(); ++k) {
    // A NaN breaks the line: each finite run is its own polyline.
    std::vector<std::vector<Eigen::Vector2d>> runs(1);
    for (std::size_t i = 0; i < x.size() && i < series[k].y.size(); ++i) {
      if (std::isfinite(series[k].y[i])) {
        runs.back().push_back({x[i], series[k].y[i]});
      } else if (!runs.back().empty()) {
        runs.emplace_back();
      }
    }
    svg.open_group("series-" + series[k].name);
    for (const auto& run : runs) {
      if (run.size() > 1) svg.polyline(run, io::palette_colour(k), 2.0);
      for (const Eigen::Vector2d& p : run) svg.circle(p, 3.5, io::palette_colour(k));
    }
    svg.close_group();
  }
  svg.text_px(70, 30, title, 15);
  double row = 60;
  for (std::size_t k = 0; k < series.size(); ++k) {
    svg.line_px(780, row - 4, 802, row - 4, io::palette_colour(k), 2.0);
    svg.text_px(808, row, series[k].name, 11);
    row += 16;
  }
  return svg.write(path);
}

}  // namespace concord::cli
