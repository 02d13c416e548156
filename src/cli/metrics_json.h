// The `rpe` object shared by `concord eval`, `concord odometry` and summary.json (DESIGN.md §6):
// {"<L>": {"trans_rmse_m":…, "trans_mean_m":…, "trans_pct":…, "rot_rmse_deg":…,
//  "rot_deg_per_m":…, "segments":…}, …}.
#pragma once

#include <vector>

#include "concord/eval/trajectory_metrics.h"
#include "concord/io/json.h"

namespace concord::cli {

io::Json rpe_to_json(const std::vector<eval::SegmentErrors>& rpe);

}  // namespace concord::cli
