// One odometry run of one strategy over a loaded sequence: what `concord odometry` does once and
// `concord compare` does per strategy (and seed). Strategy names are RejectionStrategy strings
// plus two rows that are not rejection strategies:
//   pcl-gicp  PCL's GICP on the same filtered scans and submaps (the outside peer)
//   oracle    plain GICP on the detections labelled static only (needs labels: simulated data);
//             the accuracy any rejection strategy could at best reach
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "concord/eval/rejection_by_label.h"
#include "concord/io/json.h"
#include "concord/radar_gicp/ego_velocity.h"
#include "concord/radar_gicp/odometry.h"
#include "sequence_source.h"

namespace concord::cli {

struct OdometryRun {
  std::string strategy;
  io::Trajectory trajectory;  // T_world_sensor at the scan times
  std::vector<radar_gicp::OdometryFrame> frames;
  double seconds = 0.0;           // wall time of the whole run
  std::size_t failed_frames = 0;  // registration failed, prediction kept
  std::size_t degenerate_frames = 0;
  std::size_t clique_time_limit_frames = 0;  // frames where a clique search hit its time limit
  // Labelled sequences: per frame, how the strategy treated each kind of detection (unset where
  // the frame's matches could not be traced to detections: OdometryFrame::trace), and the sum.
  std::vector<std::optional<eval::RejectionByLabel>> by_label;
  std::optional<eval::RejectionByLabel> by_label_total;
  double mean_inlier_ratio() const;  // inliers / correspondences, registered frames
  double ms_per_scan() const;
};

// Checks a strategy name without running it (the message lists the valid forms); with a
// sequence, also that it has what the strategy needs (labels for the oracle).
Status validate_strategy_name(const std::string& name, const LoadedSequence* sequence = nullptr);

// `base` supplies everything but the strategy (and the sensor noise, taken from the sequence).
// Fails with kInvalidArgument for a bad name, kCancelled when `cancel` was set mid-run.
Result<OdometryRun> run_odometry(const LoadedSequence& sequence, const std::string& strategy,
                                 const radar_gicp::OdometryParams& base,
                                 const std::atomic<bool>* cancel = nullptr,
                                 const std::function<void(std::size_t)>& progress = {});

// What the Doppler alone says about the drive (radar_gicp::doppler_distance), for a sequence whose
// scans carry Doppler and that has no ground truth or is run with the Doppler prior; nothing
// otherwise. Without ground truth its distance is the reference odometry's path lengths are read
// against (the line below reports it); with the prior, its velocities check the Doppler's sign.
std::optional<radar_gicp::DopplerDistance> doppler_reference(
    const LoadedSequence& sequence, const radar_gicp::OdometryParams& params);
std::string doppler_reference_line(const radar_gicp::DopplerDistance& distance, std::size_t scans);
// The warning for ego-velocities that back away from the sensor's boresight
// (radar_gicp::check_doppler_sign): the Doppler most likely has the opposite sign to concord's.
// `remedy` ends the message (what to run instead).
std::optional<std::string> doppler_sign_warning(const std::vector<Eigen::Vector3d>& velocities,
                                                const std::string& remedy);
// Before a run with the Doppler prior (which would follow a reversed Doppler backwards): the
// warning on stderr, with the remedy for a sequence folder already imported.
void warn_if_doppler_looks_reversed(const std::optional<radar_gicp::DopplerDistance>& doppler,
                                    const radar_gicp::OdometryParams& params);

// stats.json of a run: totals, then one object per scan.
io::Json odometry_stats_json(const OdometryRun& run, const LoadedSequence& sequence);

// Writes trajectory.tum, trajectory.kitti and stats.json into `directory` (created), each
// through a temporary file renamed into place, so an interrupted write leaves no partial file.
Status write_odometry_outputs(const OdometryRun& run, const LoadedSequence& sequence,
                              const std::string& directory);

// Runs `write` on `path.tmp`, then renames it to `path`: readers see the whole file or none.
Status write_atomically(const std::string& path,
                        const std::function<Status(const std::string&)>& write);
Status write_file_atomically(const std::string& path, const std::string& text);

}  // namespace concord::cli
