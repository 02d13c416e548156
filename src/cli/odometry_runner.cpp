#include "odometry_runner.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "cli_common.h"
#include "concord/radar_gicp/doppler_sign.h"
#include "metrics_json.h"
#include "pcl_gicp_baseline.h"
#include "table.h"

namespace concord::cli {
namespace {

bool is_special(const std::string& name) { return name == "pcl-gicp" || name == "oracle"; }

// The static-labelled detections of one scan (one label per detection: load_sequence_source
// checks), and their indices in it.
struct StaticDetections {
  PointCloud cloud;
  std::vector<std::size_t> scan_index;
};
StaticDetections static_only(const PointCloud& scan,
                             const std::vector<io::DetectionLabel>& labels) {
  StaticDetections out;
  std::vector<bool> keep(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    keep[i] = labels[i] == io::DetectionLabel::kStatic;
    if (keep[i]) out.scan_index.push_back(i);
  }
  out.cloud = scan.selected(keep);
  return out;
}

// Re-indexes a trace of a subset of the scan (`scan_index`: each subset point's index in it).
void to_scan_indices(std::vector<std::size_t>& detections,
                     const std::vector<std::size_t>& scan_index) {
  for (std::size_t& d : detections) d = scan_index[d];
}

}  // namespace

double OdometryRun::mean_inlier_ratio() const {
  double sum = 0.0;
  std::size_t n = 0;
  for (const radar_gicp::OdometryFrame& f : frames) {
    if (f.correspondences == 0 || !f.status.ok()) continue;
    sum += static_cast<double>(f.inliers) / static_cast<double>(f.correspondences);
    ++n;
  }
  return n == 0 ? 0.0 : sum / static_cast<double>(n);
}

double OdometryRun::ms_per_scan() const {
  double sum = 0.0;
  for (const radar_gicp::OdometryFrame& f : frames) sum += f.seconds;
  return frames.empty() ? 0.0 : 1000.0 * sum / static_cast<double>(frames.size());
}

Status validate_strategy_name(const std::string& name, const LoadedSequence* sequence) {
  if (name == "oracle") {
    return sequence && sequence->labels.empty()
               ? invalid_argument("strategy 'oracle' needs detection labels, which sequence '" +
                                  sequence->name + "' does not have")
               : ok_status();
  }
  if (name == "pcl-gicp") return ok_status();
  Result<RejectionStrategy> parsed = RejectionStrategy::parse(name);
  if (!parsed.ok()) {
    return invalid_argument(parsed.status().message() +
                            "; besides rejection strategies: pcl-gicp, oracle");
  }
  radar_gicp::GicpParams params;
  params.strategy = *parsed;
  return params.validate();
}

Result<OdometryRun> run_odometry(const LoadedSequence& sequence, const std::string& strategy,
                                 const radar_gicp::OdometryParams& base,
                                 const std::atomic<bool>* cancel,
                                 const std::function<void(std::size_t)>& progress) {
  if (Status s = validate_strategy_name(strategy, &sequence); !s.ok()) return s;
  const auto start = std::chrono::steady_clock::now();
  radar_gicp::OdometryParams params = base;
  params.covariance.noise = sequence.noise();
  std::unique_ptr<radar_gicp::ScanAligner> aligner;
  if (strategy == "pcl-gicp") {
    radar_gicp::PclGicpParams pcl;
    pcl.max_iterations = params.gicp.max_iterations;
    pcl.max_correspondence_distance_m = params.gicp.max_correspondence_distance_m;
    pcl.k_neighbors = params.covariance.k_neighbors;
    Result<const radar_gicp::PclGicpPlugin*> baseline = pcl_gicp_baseline();
    if (!baseline.ok()) return baseline.status();
    aligner = (*baseline)->make_aligner(pcl);
  } else if (!is_special(strategy)) {
    params.gicp.strategy = *RejectionStrategy::parse(strategy);
  }
  const Eigen::Isometry3d initial = sequence.groundtruth && !sequence.groundtruth->empty()
                                        ? sequence.groundtruth->front().T_world_sensor
                                        : Eigen::Isometry3d::Identity();
  Result<radar_gicp::RadarOdometry> odometry =
      radar_gicp::RadarOdometry::create(params, initial, std::move(aligner));
  if (!odometry.ok()) return odometry.status();

  OdometryRun run;
  run.strategy = strategy;
  const bool labelled = !sequence.labels.empty();
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    if (cancel && cancel->load()) return Status(StatusCode::kCancelled, "interrupted");
    StaticDetections oracle_scan;
    if (strategy == "oracle") oracle_scan = static_only(sequence.scans[i], sequence.labels[i]);
    const PointCloud& scan = strategy == "oracle" ? oracle_scan.cloud : sequence.scans[i];
    Result<radar_gicp::OdometryFrame> frame = odometry->process(scan, sequence.times[i]);
    if (!frame.ok()) {
      return Status(frame.status().code(),
                    sequence.name + " scan " + std::to_string(i) + ": " + frame.status().message());
    }
    std::optional<eval::RejectionByLabel> by_label;
    if (labelled && frame->trace) {
      radar_gicp::OdometryFrame::DetectionTrace& trace = *frame->trace;
      if (strategy == "oracle") {
        to_scan_indices(trace.matched, oracle_scan.scan_index);
        to_scan_indices(trace.kept, oracle_scan.scan_index);
      }
      by_label.emplace();
      if (Status s = by_label->add(trace.matched, trace.kept, sequence.labels[i]); !s.ok()) {
        return Status(s.code(), sequence.name + " scan " + std::to_string(i) + ": " + s.message());
      }
      if (!run.by_label_total) run.by_label_total.emplace();
      *run.by_label_total += *by_label;
    }
    frame->trace.reset();  // counted; a run keeps every frame, so not the indices too
    run.by_label.push_back(by_label);
    if (!frame->status.ok() && frame->status.code() != StatusCode::kNotConverged) {
      ++run.failed_frames;
    }
    if (frame->degenerate) ++run.degenerate_frames;
    if (frame->clique_time_limits_hit > 0) ++run.clique_time_limit_frames;
    run.trajectory.push_back({frame->time, frame->T_world_sensor});
    run.frames.push_back(std::move(*frame));
    if (progress) progress(i + 1);
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

std::optional<radar_gicp::DopplerDistance> doppler_reference(
    const LoadedSequence& sequence, const radar_gicp::OdometryParams& params) {
  if (sequence.scans.empty() || !sequence.scans.front().has_doppler()) return std::nullopt;
  if (sequence.groundtruth && !params.doppler_prior) return std::nullopt;  // nothing to tell
  Result<radar_gicp::DopplerDistance> d =
      radar_gicp::doppler_distance(sequence.scans, sequence.times, params.filter.ego_velocity);
  if (!d.ok()) return std::nullopt;
  return *d;
}

std::string doppler_reference_line(const radar_gicp::DopplerDistance& distance, std::size_t scans) {
  return "Doppler alone (no scan matching): " + fixed(distance.distance_m, 2) + " m travelled (" +
         std::to_string(distance.scans_estimated) + " of " + std::to_string(scans) +
         " scans with an ego-velocity)";
}

std::optional<std::string> doppler_sign_warning(const std::vector<Eigen::Vector3d>& velocities,
                                                const std::string& remedy) {
  const radar_gicp::DopplerSignCheck check = radar_gicp::check_doppler_sign(velocities);
  if (!check.looks_reversed()) return std::nullopt;
  return "the Doppler looks reversed: in " + std::to_string(check.backward) + " of the " +
         std::to_string(check.forward + check.backward) +
         " scans whose ego-velocity lies along the sensor's boresight, the sensor backs away from "
         "it (-x). concord reads Doppler as negative for approaching targets; if the sensor looks "
         "along the direction of travel, the recording has the opposite sign: " +
         remedy;
}

void warn_if_doppler_looks_reversed(const std::optional<radar_gicp::DopplerDistance>& doppler,
                                    const radar_gicp::OdometryParams& params) {
  if (!doppler || !params.doppler_prior) return;
  if (std::optional<std::string> w = doppler_sign_warning(
          doppler->velocities,
          "import it again with the opposite --doppler-scale (-1 if it had none)")) {
    report_warning(*w);
  }
}

io::Json odometry_stats_json(const OdometryRun& run, const LoadedSequence& sequence) {
  io::Json out = io::Json::object();
  out["sequence"] = sequence.name;
  out["strategy"] = run.strategy;
  out["scans"] = run.frames.size();
  out["seconds"] = run.seconds;
  out["ms_per_scan"] = run.ms_per_scan();
  out["failed_scans"] = run.failed_frames;
  out["degenerate_scans"] = run.degenerate_frames;
  out["clique_time_limit_scans"] = run.clique_time_limit_frames;
  out["inlier_ratio"] = run.mean_inlier_ratio();
  if (run.by_label_total) out["labels"] = by_label_to_json(*run.by_label_total);
  io::Json frames = io::Json::array();
  for (std::size_t i = 0; i < run.frames.size(); ++i) {
    const radar_gicp::OdometryFrame& f = run.frames[i];
    io::Json j = io::Json::object();
    j["index"] = i;
    j["time"] = f.time;
    j["status"] = std::string(to_string(f.status.code()));
    if (!f.status.ok()) j["message"] = f.status.message();
    j["detections"] = f.detections;
    j["points"] = f.points;
    j["correspondences"] = f.correspondences;
    j["inliers"] = f.inliers;
    if (f.prediction_gated > 0) j["prediction_gated"] = f.prediction_gated;
    if (f.body_gated > 0) j["body_gated"] = f.body_gated;
    if (i < run.by_label.size() && run.by_label[i]) {
      j["labels"] = by_label_to_json(*run.by_label[i]);
    }
    j["iterations"] = f.iterations;
    if (f.clique_time_limits_hit > 0) j["clique_time_limits_hit"] = f.clique_time_limits_hit;
    j["degenerate"] = f.degenerate;
    if (f.sigma) {
      const Eigen::Matrix<double, 6, 1>& sd = *f.sigma;
      j["sigma_m"] = io::Json::array_of(std::vector<double>{sd(0), sd(1), sd(2)});
      const double deg = 180.0 / std::numbers::pi;
      j["sigma_deg"] =
          io::Json::array_of(std::vector<double>{sd(3) * deg, sd(4) * deg, sd(5) * deg});
    }
    j["keyframe"] = f.keyframe;
    if (f.keyframe) j["map_points"] = f.map_points;
    if (f.ego_velocity) {
      j["ego_velocity"] = io::Json::array_of(
          std::vector<double>{f.ego_velocity->x(), f.ego_velocity->y(), f.ego_velocity->z()});
    }
    io::Json t = io::Json::object();
    t["association"] = f.timings.association_s;
    t["graph"] = f.timings.graph_s;
    t["clique"] = f.timings.clique_s;
    t["solve"] = f.timings.solve_s;
    t["total"] = f.seconds;
    j["seconds"] = t;
    frames.push_back(std::move(j));
  }
  out["frames"] = std::move(frames);
  return out;
}

Status write_atomically(const std::string& path,
                        const std::function<Status(const std::string&)>& write) {
  const std::string temporary = path + ".tmp";
  if (Status s = write(temporary); !s.ok()) return s;
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) return io_error(path + ": cannot rename into place: " + error.message());
  return ok_status();
}

Status write_file_atomically(const std::string& path, const std::string& text) {
  return write_atomically(path, [&](const std::string& temporary) {
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    if (!file) return io_error(temporary + ": cannot open for writing");
    file << text;
    file.flush();
    return file ? ok_status() : io_error(temporary + ": write failed");
  });
}

Status write_odometry_outputs(const OdometryRun& run, const LoadedSequence& sequence,
                              const std::string& directory) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) return io_error(directory + ": cannot create folder: " + error.message());
  const std::filesystem::path dir(directory);
  if (Status s = write_atomically(
          (dir / "trajectory.tum").string(),
          [&](const std::string& temporary) { return io::write_tum(run.trajectory, temporary); });
      !s.ok()) {
    return s;
  }
  if (Status s = write_atomically(
          (dir / "trajectory.kitti").string(),
          [&](const std::string& temporary) { return io::write_kitti(run.trajectory, temporary); });
      !s.ok()) {
    return s;
  }
  return write_file_atomically((dir / "stats.json").string(),
                               odometry_stats_json(run, sequence).dump(1) + "\n");
}

}  // namespace concord::cli
