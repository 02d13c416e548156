// A sequence in memory, from a sequence folder or a `sim:` source (simulated on the fly), so
// odometry and compare treat recorded and simulated data the same way.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "concord/core/result.h"
#include "concord/io/sequence.h"
#include "concord/radar/measurement_model.h"

namespace concord::cli {

struct LoadedSequence {
  std::string name;  // the --sequence text
  io::SequenceMeta meta;
  std::vector<double> times;
  std::vector<PointCloud> scans;
  std::optional<io::Trajectory> groundtruth;
  // Empty, or one list per scan with one label per detection.
  std::vector<std::vector<io::DetectionLabel>> labels;
  std::size_t size() const { return scans.size(); }
  radar::RadarNoise noise() const;
};

// `seed` overrides the seed of a sim: source (ignored for folders). `progress(done, total)` is
// called while scans are simulated or read.
Result<LoadedSequence> load_sequence_source(
    const std::string& text, std::optional<std::uint64_t> seed,
    const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace concord::cli
