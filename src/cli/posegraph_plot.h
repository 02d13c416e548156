// The plot of `concord posegraph --plot FILE.svg`: the graph top-down (x-y), one SVG group each:
//   series-reference     the outlier-free least-squares optimum (with injected closures)
//   series-trajectory    the optimised poses in file order
//   closures-kept        the kept loop closures, a line between their two poses (correct ones
//                        when the truth is known)
//   closures-wrong-kept  kept closures that were injected wrong (with injected closures)
//   closures-rejected    closures the strategy dropped
// so that where the rejection failed, and what the trajectory did there, shows at a glance.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "concord/core/result.h"
#include "concord/pose_graph/pose_graph.h"

namespace concord::cli {

struct PoseGraphPlot {
  const pose_graph::PoseGraph* graph = nullptr;
  std::vector<Eigen::Isometry3d> poses;      // the solution
  std::vector<Eigen::Isometry3d> reference;  // empty: not drawn
  std::vector<std::size_t> kept;             // loop closures kept (edge indices)
  std::vector<bool> injected;                // per edge; empty: the truth is unknown
  std::string title;
};

Status write_posegraph_plot(const PoseGraphPlot& plot, const std::string& path);

}  // namespace concord::cli
