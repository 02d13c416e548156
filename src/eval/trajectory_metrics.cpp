#include "concord/eval/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "concord/geometry/se3.h"

namespace concord::eval {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

double rmse(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

Status check_pair(const io::Trajectory& gt, const io::Trajectory& est) {
  if (gt.size() != est.size()) {
    return invalid_input("ground truth has " + std::to_string(gt.size()) + " poses, estimate " +
                         std::to_string(est.size()) + " (associate them first)");
  }
  if (gt.size() < 2) return invalid_input("trajectories need at least 2 poses");
  for (std::size_t i = 0; i < gt.size(); ++i) {
    if (!gt[i].T_world_sensor.matrix().allFinite() || !est[i].T_world_sensor.matrix().allFinite()) {
      return invalid_input("pose " + std::to_string(i) + " is not finite");
    }
  }
  return ok_status();
}

}  // namespace

std::vector<double> path_distances(const io::Trajectory& trajectory) {
  std::vector<double> distance(trajectory.size(), 0.0);
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    distance[i] = distance[i - 1] + (trajectory[i].T_world_sensor.translation() -
                                     trajectory[i - 1].T_world_sensor.translation())
                                        .norm();
  }
  return distance;
}

double path_length_m(const io::Trajectory& trajectory) {
  return trajectory.empty() ? 0.0 : path_distances(trajectory).back();
}

Result<std::vector<SegmentErrors>> relative_pose_error(const io::Trajectory& gt,
                                                       const io::Trajectory& est,
                                                       const std::vector<double>& lengths) {
  if (Status s = check_pair(gt, est); !s.ok()) return s;
  const std::vector<double> distance = path_distances(gt);
  std::vector<SegmentErrors> out;
  for (const double length : lengths) {
    if (!(length > 0.0)) return invalid_argument("segment lengths must be > 0");
    SegmentErrors e;
    e.length_m = length;
    std::vector<double> trans, rot, trans_pct, rot_per_m;
    std::size_t j = 0;
    for (std::size_t i = 0; i < gt.size(); ++i) {
      j = std::max(j, i);
      while (j < gt.size() && distance[j] - distance[i] < length) ++j;
      if (j >= gt.size()) break;  // no later start can complete a segment either
      const Eigen::Isometry3d delta_gt = gt[i].T_world_sensor.inverse() * gt[j].T_world_sensor;
      const Eigen::Isometry3d delta_est = est[i].T_world_sensor.inverse() * est[j].T_world_sensor;
      const Eigen::Isometry3d error = delta_gt.inverse() * delta_est;
      const double t = error.translation().norm();
      const double r = geometry::rotation_angle(error.linear()) * kRadToDeg;
      trans.push_back(t);
      rot.push_back(r);
      trans_pct.push_back(100.0 * t / length);
      rot_per_m.push_back(r / length);
    }
    e.segments = trans.size();
    e.trans_rmse_m = rmse(trans);
    e.trans_mean_m = mean(trans);
    e.trans_median_m = median(trans);
    e.trans_pct = mean(trans_pct);
    e.rot_rmse_deg = rmse(rot);
    e.rot_mean_deg = mean(rot);
    e.rot_median_deg = median(rot);
    e.rot_deg_per_m = mean(rot_per_m);
    out.push_back(e);
  }
  return out;
}

Result<Alignment> parse_alignment(const std::string& name) {
  if (name == "none") return Alignment::kNone;
  if (name == "se3") return Alignment::kSE3;
  if (name == "sim3") return Alignment::kSim3;
  return invalid_argument("unknown alignment '" + name + "' (valid: none, se3, sim3)");
}

Result<AteResult> absolute_trajectory_error(const io::Trajectory& gt, const io::Trajectory& est,
                                            Alignment alignment) {
  if (Status s = check_pair(gt, est); !s.ok()) return s;
  std::vector<Eigen::Vector3d> p_gt, p_est;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    p_gt.push_back(gt[i].T_world_sensor.translation());
    p_est.push_back(est[i].T_world_sensor.translation());
  }
  AteResult out;
  if (alignment != Alignment::kNone) {
    Result<geometry::Similarity> sim =
        geometry::umeyama(p_est, p_gt, alignment == Alignment::kSim3);
    if (sim.ok()) {
      out.scale = sim->scale;
      out.alignment.linear() = sim->rotation;
      out.alignment.translation() = sim->translation;
    } else if (sim.status().code() == StatusCode::kDegenerate) {
      // An estimate that never moved (every scan failed): any rotation fits it equally, so the
      // best alignment is the translation onto the ground truth's centroid.
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& p : p_gt) centroid += p;
      out.alignment.translation() = centroid / static_cast<double>(p_gt.size()) - p_est.front();
    } else {
      return sim.status();
    }
  }
  std::vector<double> errors;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    const Eigen::Vector3d aligned =
        out.scale * (out.alignment.linear() * p_est[i]) + out.alignment.translation();
    errors.push_back((aligned - p_gt[i]).norm());
  }
  out.rmse_m = rmse(errors);
  out.mean_m = mean(errors);
  out.median_m = median(errors);
  out.max_m = *std::max_element(errors.begin(), errors.end());
  return out;
}

Result<std::pair<io::Trajectory, io::Trajectory>> associate(const io::Trajectory& gt,
                                                            const io::Trajectory& est,
                                                            double max_dt) {
  io::Trajectory matched_gt, matched_est;
  std::size_t g = 0;
  for (const io::StampedPose& e : est) {
    while (g + 1 < gt.size() &&
           std::abs(gt[g + 1].time - e.time) <= std::abs(gt[g].time - e.time)) {
      ++g;
    }
    if (!gt.empty() && std::abs(gt[g].time - e.time) <= max_dt) {
      matched_gt.push_back(gt[g]);
      matched_est.push_back(e);
    }
  }
  if (matched_est.size() < 2) {
    return invalid_input("fewer than 2 estimate poses have a ground-truth pose within " +
                         std::to_string(max_dt) + " s (are both files on the same clock?)");
  }
  return std::pair{matched_gt, matched_est};
}

Result<io::Trajectory> interpolate_poses(const io::Trajectory& gt, const std::vector<double>& times,
                                         double max_gap_s) {
  if (gt.empty()) return invalid_input("the ground truth has no pose");
  for (std::size_t k = 1; k < gt.size(); ++k) {
    if (!(gt[k].time > gt[k - 1].time)) {
      return invalid_input("ground-truth times must increase strictly (pose " + std::to_string(k) +
                           " at " + std::to_string(gt[k].time) + " s)");
    }
  }
  io::Trajectory out;
  std::size_t k = 0;  // gt[k].time <= t < gt[k + 1].time, advanced as the times ascend
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    if (i > 0 && t < times[i - 1]) return invalid_argument("interpolate_poses: times must ascend");
    if (t < gt.front().time || t > gt.back().time) {
      return invalid_input("no ground truth at " + std::to_string(t) + " s: it spans " +
                           std::to_string(gt.front().time) + " .. " +
                           std::to_string(gt.back().time) + " s");
    }
    while (k + 1 < gt.size() && gt[k + 1].time <= t) ++k;
    io::StampedPose pose;
    pose.time = t;
    if (gt[k].time == t || k + 1 == gt.size()) {
      pose.T_world_sensor = gt[k].T_world_sensor;
    } else {
      const io::StampedPose& a = gt[k];
      const io::StampedPose& b = gt[k + 1];
      if (b.time - a.time > max_gap_s) {
        return invalid_input("no ground truth at " + std::to_string(t) +
                             " s: the poses around it, " + std::to_string(a.time) + " and " +
                             std::to_string(b.time) + " s, are more than " +
                             std::to_string(max_gap_s) + " s apart");
      }
      const double f = (t - a.time) / (b.time - a.time);
      const Eigen::Quaterniond qa(a.T_world_sensor.linear());
      const Eigen::Quaterniond qb(b.T_world_sensor.linear());
      pose.T_world_sensor.linear() = qa.slerp(f, qb).normalized().toRotationMatrix();
      pose.T_world_sensor.translation() =
          (1.0 - f) * a.T_world_sensor.translation() + f * b.T_world_sensor.translation();
    }
    out.push_back(pose);
  }
  return out;
}

}  // namespace concord::eval
