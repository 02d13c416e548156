// A top-down picture of a simulated sequence: the mine's height map, the ground-truth drive,
// and one scan placed in the world and coloured by label (static, ghost, clutter, dynamic).
#pragma once

#include <string>

#include "concord/sim/simulator.h"

namespace concord::sim {

Status write_scene_svg(const SimulatedSequence& sequence, const SimParams& params,
                       std::size_t scan_index, const std::string& path);

}  // namespace concord::sim
