#include "concord/sim/scene_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "concord/io/svg.h"
#include "concord/sim/open_pit_mine.h"

namespace concord::sim {
namespace {

// Height -> grey-brown shade (rim light, floor dark).
std::string terrain_colour(double z, double lowest) {
  const double u = std::clamp(1.0 - z / std::min(-1.0, lowest), 0.0, 1.0);
  const int r = static_cast<int>(90 + 130 * u), g = static_cast<int>(80 + 115 * u),
            b = static_cast<int>(70 + 95 * u);
  char buffer[8];
  std::snprintf(buffer, sizeof(buffer), "#%02x%02x%02x", r, g, b);
  return buffer;
}

}  // namespace

Status write_scene_svg(const SimulatedSequence& sequence, const SimParams& params,
                       std::size_t scan_index, const std::string& path) {
  if (sequence.scans.empty()) return invalid_argument("the sequence has no scans to plot");
  scan_index = std::min(scan_index, sequence.scans.size() - 1);
  const OpenPitMine mine(params.mine, params.trajectory, params.seed);
  const double extent = params.mine.top_radius_m + params.mine.berm_width_m + 10.0;
  io::SvgCanvas svg({-extent, -extent}, {extent, extent}, 900, 900, true);
  const double cell = 6.0;
  const double lowest = mine.level_height(mine.levels());
  for (double x = -extent; x < extent; x += cell) {
    for (double y = -extent; y < extent; y += cell) {
      svg.rect({x, y}, {x + cell + 0.6, y + cell + 0.6},  // overlap: no anti-aliased seams
               terrain_colour(mine.height(x + 0.5 * cell, y + 0.5 * cell), lowest));
    }
  }
  for (const Sphere& b : mine.boulders()) svg.circle(b.center.head<2>(), 2.0, "#5a4a3a");
  for (const Box& m : mine.machines()) svg.circle(m.center.head<2>(), 4.0, "#e8b400");
  std::vector<Eigen::Vector2d> drive;
  for (const io::StampedPose& p : sequence.groundtruth) {
    drive.push_back(p.T_world_sensor.translation().head<2>());
  }
  svg.open_group("trajectory");
  svg.polyline(drive, "#0072B2", 2.5);
  svg.close_group();
  const Eigen::Isometry3d pose = sequence.groundtruth[scan_index].T_world_sensor;
  const char* colours[] = {"#111111", "#D55E00", "#CC79A7", "#009E73"};
  const char* names[] = {"static", "ghost", "clutter", "dynamic"};
  for (int label = 0; label < 4; ++label) {
    svg.open_group(std::string("scan-") + names[label]);
    for (std::size_t i = 0; i < sequence.scans[scan_index].size(); ++i) {
      if (static_cast<int>(sequence.labels[scan_index][i]) != label) continue;
      svg.circle((pose * sequence.scans[scan_index].points[i]).head<2>(), 2.2, colours[label]);
    }
    svg.close_group();
  }
  svg.circle(pose.translation().head<2>(), 5.0, "#0072B2");
  svg.text_px(40, 24,
              "open-pit mine (seed " + std::to_string(params.seed) + "): drive of " +
                  std::to_string(sequence.scans.size()) + " scans, scan " +
                  std::to_string(scan_index) + " shown",
              15);
  for (int label = 0; label < 4; ++label) {
    svg.text_px(40 + 110 * label, 880, std::string("\xE2\x97\x8F ") + names[label], 13,
                colours[label]);
  }
  svg.text_px(500, 880, "\xE2\x80\x94 ground-truth drive", 13, "#0072B2");
  return svg.write(path);
}

}  // namespace concord::sim
