// simulate_open_pit(): the whole simulated sequence — mine, drive, trucks, one radar scan per
// frame — plus the label statistics. Every frame draws from its own seeded stream, so the
// output depends only on the parameters (byte-identical for the same seed).
#pragma once

#include <functional>
#include <string>

#include "concord/core/result.h"
#include "concord/io/json.h"
#include "concord/io/sequence.h"
#include "concord/sim/sim_params.h"

namespace concord::sim {

struct SimStats {
  std::size_t frames = 0;
  std::size_t detections = 0;
  std::size_t static_count = 0, ghost_count = 0, clutter_count = 0, dynamic_count = 0;
  std::size_t min_per_scan = 0, max_per_scan = 0;
  double path_length_m = 0.0;
  io::Json to_json(const SimParams& params) const;
};

struct SimulatedSequence {
  io::SequenceMeta meta;
  std::vector<double> times;
  std::vector<PointCloud> scans;
  io::Trajectory groundtruth;  // T_world_sensor
  std::vector<std::vector<io::DetectionLabel>> labels;
  SimStats stats;
};

// `progress(frame)` (optional) is called after each frame.
Result<SimulatedSequence> simulate_open_pit(const SimParams& params,
                                            const std::function<void(int)>& progress = {});

// Writes the sequence folder and `stats.json` beside meta.yaml.
Status write_simulated_sequence(const SimulatedSequence& sequence, const SimParams& params,
                                const std::string& directory);

}  // namespace concord::sim
