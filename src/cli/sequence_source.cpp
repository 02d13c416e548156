#include "sequence_source.h"

#include "concord/sim/sim_source.h"
#include "concord/sim/simulator.h"

namespace concord::cli {

radar::RadarNoise LoadedSequence::noise() const {
  return radar::RadarNoise::from_degrees(meta.sigma_range_m, meta.sigma_azimuth_deg,
                                         meta.sigma_elevation_deg);
}

Result<LoadedSequence> load_sequence_source(
    const std::string& text, std::optional<std::uint64_t> seed,
    const std::function<void(std::size_t, std::size_t)>& progress) {
  LoadedSequence out;
  out.name = text;
  if (sim::is_sim_source(text)) {
    Result<sim::SimParams> params = sim::parse_sim_source(text);
    if (!params.ok()) return params.status();
    if (seed) params->seed = *seed;
    const auto frames = static_cast<std::size_t>(params->frames);
    Result<sim::SimulatedSequence> simulated = sim::simulate_open_pit(*params, [&](int frame) {
      if (progress) progress(static_cast<std::size_t>(frame) + 1, frames);
    });
    if (!simulated.ok()) return simulated.status();
    out.meta = simulated->meta;
    out.times = std::move(simulated->times);
    out.scans = std::move(simulated->scans);
    out.groundtruth = std::move(simulated->groundtruth);
    out.labels = std::move(simulated->labels);
    return out;
  }
  Result<io::Sequence> sequence = io::Sequence::open(text);
  if (!sequence.ok()) return sequence.status();
  out.meta = sequence->meta();
  out.times = sequence->times();
  out.groundtruth = sequence->groundtruth();
  for (std::size_t i = 0; i < sequence->size(); ++i) {
    Result<PointCloud> scan = sequence->load_scan(i);
    if (!scan.ok()) return scan.status();
    out.scans.push_back(std::move(*scan));
    if (sequence->has_labels()) {
      Result<std::vector<io::DetectionLabel>> labels = sequence->load_labels(i);
      if (!labels.ok()) return labels.status();
      if (labels->size() != out.scans.back().size()) {
        return invalid_input(text + "/labels/" + io::scan_file_name(i, "txt") + ": " +
                             std::to_string(labels->size()) + " labels for the " +
                             std::to_string(out.scans.back().size()) + " detections of its scan");
      }
      out.labels.push_back(std::move(*labels));
    }
    if (progress) progress(i + 1, sequence->size());
  }
  if (out.scans.empty()) return invalid_input(text + ": the sequence has no scans");
  return out;
}

}  // namespace concord::cli
