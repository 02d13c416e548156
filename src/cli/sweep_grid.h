// The grid of `concord sweep`: which settings a sweep can vary and how each reaches the run.
//
//   sim.<name>=v1,v2,...   any simulator parameter (`concord simulate --list`), e.g.
//                          sim.radar.clutter_rate=0,0.1,0.2; needs a sim: sequence
//   outliers=all,ghosts,clutter,moving,none
//                          ablation by outlier type: keep only that kind of simulated outlier
//                          (ghosts: clutter_rate = trucks = 0; clutter: ghost_rate = trucks = 0;
//                          moving: clutter_rate = ghost_rate = 0; none: all three 0)
//   pcm.tau, pcm.epsilon, pcm.association_sigma, gicp.gate, gicp.max_iterations,
//   odometry.keyframes, odometry.keyframe_distance, filter.voxel, filter.min_range
//                          odometry settings (the options of the same meaning in `--help`)
//
// A setting is one combination of the grid's values (the first key varies slowest).
#pragma once

#include <string>
#include <vector>

#include "concord/core/result.h"
#include "concord/radar_gicp/odometry.h"

namespace concord::cli {

struct GridAxis {
  std::string key;
  std::vector<std::string> values;
};

// "key=v1,v2,..." with the key and every value checked; errors list the valid keys.
Result<GridAxis> parse_grid_axis(const std::string& text);

// The valid keys with one line each, for --help and errors.
std::string describe_grid_keys();

struct Setting {
  std::vector<std::pair<std::string, std::string>> values;  // (key, value), in grid order
  std::string label() const;    // "sim.radar.clutter_rate=0.1 pcm.tau=3.84" ("default" if none)
  std::string file_id() const;  // the same, safe as a file name
};

// Text with every character outside [A-Za-z0-9._-] replaced by '_'.
std::string file_safe(const std::string& text);

// Every combination of the axes' values; one empty setting for no axes.
std::vector<Setting> expand_grid(const std::vector<GridAxis>& axes);

// The sequence text of a setting: sim: keys and outliers appended to a sim: source's query.
// Fails when the setting has sim keys and `sequence` is not a sim: source, or when the
// resulting simulator parameters are invalid.
Result<std::string> setting_sequence(const std::string& sequence, const Setting& setting);

// `base` with the setting's odometry keys applied (validated).
Result<radar_gicp::OdometryParams> setting_params(const radar_gicp::OdometryParams& base,
                                                  const Setting& setting);

}  // namespace concord::cli
