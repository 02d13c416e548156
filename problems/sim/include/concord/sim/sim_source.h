// "sim:open_pit?seed=3&frames=200&radar.clutter_rate=0.2": a simulated sequence named where a
// sequence folder is expected (odometry, compare). Any simulator parameter may follow '?'.
#pragma once

#include <string>

#include "concord/core/result.h"
#include "concord/sim/sim_params.h"

namespace concord::sim {

bool is_sim_source(const std::string& text);
// Scenario names: open_pit. Errors name the bad part.
Result<SimParams> parse_sim_source(const std::string& text);

}  // namespace concord::sim
