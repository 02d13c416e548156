// The plot of `concord sweep`: a metric against one swept setting, one line (an SVG
// <g id="series-NAME">) per strategy. Numeric settings get a numeric x axis; categorical ones
// (outliers=ghosts,...) evenly spaced, labelled positions.
#pragma once

#include <string>
#include <vector>

#include "concord/core/result.h"

namespace concord::cli {

struct SweepSeries {
  std::string name;
  std::vector<double> y;  // one per x value; NaN = no data
};

Status write_sweep_plot(const std::string& title, const std::string& x_title,
                        const std::string& y_title, const std::vector<std::string>& x_values,
                        const std::vector<SweepSeries>& series, const std::string& path);

}  // namespace concord::cli
