#include "posegraph_plot.h"

#include "concord/io/svg.h"

namespace concord::cli {
namespace {

std::vector<Eigen::Vector2d> xy(const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(poses.size());
  for (const Eigen::Isometry3d& p : poses) out.push_back(p.translation().head<2>());
  return out;
}

// The trajectory as one line per odometry chain (one per robot): a line through the poses in id
// order would join one robot's last pose to the next robot's first.
void chain_polylines(io::SvgCanvas& svg, const pose_graph::PoseGraph& graph,
                     const std::vector<Eigen::Vector2d>& points, const std::string& colour,
                     double width) {
  const std::vector<std::size_t> steps = pose_graph::odometry_steps(graph);
  std::size_t begin = 0;
  for (std::size_t k = 0; k <= steps.size() && begin < points.size(); ++k) {
    if (k < steps.size() && steps[k] != pose_graph::kNoStep) continue;
    svg.polyline({points.begin() + static_cast<std::ptrdiff_t>(begin),
                  points.begin() + static_cast<std::ptrdiff_t>(k + 1)},
                 colour, width);
    begin = k + 1;
  }
}

void legend_row(io::SvgCanvas& svg, double y, const std::string& colour, double width,
                const std::string& label) {
  svg.line_px(760, y - 4, 782, y - 4, colour, width);
  svg.text_px(788, y, label, 11);
}

}  // namespace

Status write_posegraph_plot(const PoseGraphPlot& plot, const std::string& path) {
  const pose_graph::PoseGraph& graph = *plot.graph;
  if (plot.poses.size() != graph.num_poses()) {
    return invalid_argument("pose-graph plot: " + std::to_string(plot.poses.size()) +
                            " poses for " + std::to_string(graph.num_poses()));
  }
  const bool truth = !plot.injected.empty();
  const std::vector<Eigen::Vector2d> trajectory = xy(plot.poses);
  const std::vector<Eigen::Vector2d> reference = xy(plot.reference);
  io::PlotBounds box;
  for (const Eigen::Vector2d& p : trajectory) box.add(p);
  for (const Eigen::Vector2d& p : reference) box.add(p);
  if (!box.valid()) return invalid_argument("pose-graph plot: no finite pose");
  box.pad(0.05);
  std::vector<bool> kept(graph.edges.size(), false);
  for (const std::size_t c : plot.kept) kept.at(c) = true;

  io::SvgCanvas svg(box.min, box.max, 1000, 900, true, 60);
  svg.axes("x (m)", "y (m)");
  auto closures = [&](const std::string& id, const std::string& colour, double width,
                      auto&& include) {
    svg.open_group(id);
    for (const std::size_t c : graph.loop_closures) {
      if (!include(c)) continue;
      const pose_graph::PoseGraph::Edge& e = graph.edges[c];
      svg.polyline({trajectory[e.from], trajectory[e.to]}, colour, width);
    }
    svg.close_group();
  };
  const std::string rejected_colour = "#bbbbbb", kept_colour = "#7fb2e5", wrong_colour = "#d62728";
  closures("closures-rejected", rejected_colour, 0.4, [&](std::size_t c) { return !kept[c]; });
  if (!reference.empty()) {
    svg.open_group("series-reference");
    chain_polylines(svg, graph, reference, "#777", 3.5);
    svg.close_group();
  }
  svg.open_group("series-trajectory");
  chain_polylines(svg, graph, trajectory, "#1f3a93", 1.4);
  svg.close_group();
  closures("closures-kept", kept_colour, 0.6,
           [&](std::size_t c) { return kept[c] && !(truth && plot.injected[c]); });
  if (truth) {
    closures("closures-wrong-kept", wrong_colour, 1.6,
             [&](std::size_t c) { return kept[c] && plot.injected[c]; });
  }
  svg.text_px(60, 30, plot.title, 15);
  double row = 60;
  if (!reference.empty()) {
    legend_row(svg, row, "#777", 3.5, "outlier-free optimum");
    row += 16;
  }
  legend_row(svg, row, "#1f3a93", 1.4, "solution");
  row += 16;
  legend_row(svg, row, kept_colour, 1.5, truth ? "kept closures (correct)" : "kept closures");
  row += 16;
  if (truth) {
    legend_row(svg, row, wrong_colour, 1.6, "kept closures (wrong)");
    row += 16;
  }
  legend_row(svg, row, rejected_colour, 1.5, "rejected closures");
  return svg.write(path);
}

}  // namespace concord::cli
