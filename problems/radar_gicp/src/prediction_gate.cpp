#include "prediction_gate.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "concord/geometry/se3.h"

namespace concord::radar_gicp {

PredictionGate::PredictionGate(const PreparedCloud& source, const MotionPrior& translation,
                               const Eigen::Matrix3d& translation_cov,
                               const RotationPrior& rotation, const Eigen::Matrix3d& rotation_cov,
                               double chi2)
    : chi2_(chi2),
      rotation_(rotation.rotation.normalized().toRotationMatrix()),
      translation_cov_(translation_cov),
      rotation_cov_(rotation_cov),
      body_offset_(translation.body_offset) {
  position_.reserve(source.size());
  covariance_.reserve(source.size());
  for (std::size_t i = 0; i < source.size(); ++i) {
    position_.push_back(rotation_ * (source.points[i] + body_offset_) + translation.origin);
    covariance_.push_back(rotation_ * source.covariances[i] * rotation_.transpose() +
                          prediction_covariance(source.points[i]));
  }
}

Eigen::Matrix3d PredictionGate::prediction_covariance(const Eigen::Vector3d& point) const {
  const Eigen::Matrix3d j = rotation_ * geometry::skew(point + body_offset_);
  return translation_cov_ + j * rotation_cov_ * j.transpose();
}

std::optional<Eigen::Matrix3d> PredictionGate::covariance_of(
    const Eigen::Matrix3d& sqrt_information) {
  if (!(std::abs(sqrt_information.determinant()) > 0.0)) return std::nullopt;
  const Eigen::Matrix3d inverse = sqrt_information.inverse();
  if (!inverse.allFinite()) return std::nullopt;
  return Eigen::Matrix3d(inverse * inverse.transpose());
}

bool PredictionGate::admits(const Match& m, const PreparedCloud& target) const {
  const Eigen::Vector3d e = target.points[m.target] - position_[m.source];
  const Eigen::LLT<Eigen::Matrix3d> s(covariance_[m.source] + target.covariances[m.target]);
  return s.info() == Eigen::Success && e.dot(s.solve(e)) <= chi2_;
}

const PredictionGate::MatchTerms& PredictionGate::terms_of(const Match& m,
                                                           const PreparedCloud& source,
                                                           const PreparedCloud& target) {
  if (terms_.empty()) terms_.resize(position_.size());
  MatchTerms& t = terms_[m.source];
  if (t.target == m.target) return t;
  t.target = m.target;
  const Eigen::LLT<Eigen::Matrix3d> noise(rotation_ * source.covariances[m.source] *
                                              rotation_.transpose() +
                                          target.covariances[m.target]);
  t.usable = noise.info() == Eigen::Success;
  if (t.usable) {
    t.information = noise.solve(Eigen::Matrix3d::Identity());
    t.weighted_residual = t.information * (target.points[m.target] - position_[m.source]);
  }
  return t;
}

std::vector<std::size_t> PredictionGate::bodies_off_prediction(const std::vector<Match>& matches,
                                                               const PreparedCloud& source,
                                                               const PreparedCloud& target,
                                                               double radius_m) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(matches.size());
  for (const Match& m : matches) points.push_back(source.points[m.source]);
  const std::vector<std::size_t> body = link_within(points, radius_m);
  struct Sums {
    Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
    Eigen::Vector3d weighted_residual = Eigen::Vector3d::Zero();
    Eigen::Vector3d point_sum = Eigen::Vector3d::Zero();
    std::size_t count = 0;
    bool usable = true;  // every match's noise covariance invertible
  };
  std::vector<Sums> sums(matches.size());  // indexed by the body's smallest member
  for (std::size_t k = 0; k < matches.size(); ++k) {
    Sums& s = sums[body[k]];
    const MatchTerms& t = terms_of(matches[k], source, target);
    if (!t.usable) {
      s.usable = false;
      continue;
    }
    s.information += t.information;
    s.weighted_residual += t.weighted_residual;
    s.point_sum += points[k];
    ++s.count;
  }
  std::vector<unsigned char> off(matches.size(), 0);
  bool any_agrees = false;  // some tested body is consistent with the prediction
  for (std::size_t b = 0; b < sums.size(); ++b) {
    const Sums& s = sums[b];
    if (!s.usable || s.count < kMinBodyMatches) continue;
    const Eigen::LLT<Eigen::Matrix3d> information(s.information);
    if (information.info() != Eigen::Success) continue;
    const Eigen::Matrix3d mean_cov = information.solve(Eigen::Matrix3d::Identity());
    const Eigen::Vector3d mean = mean_cov * s.weighted_residual;
    const Eigen::LLT<Eigen::Matrix3d> cov(
        mean_cov + prediction_covariance(s.point_sum / static_cast<double>(s.count)));
    off[b] = cov.info() == Eigen::Success && mean.dot(cov.solve(mean)) > chi2_;
    any_agrees = any_agrees || !off[b];
  }
  std::vector<std::size_t> held_back;
  if (!any_agrees) return held_back;  // every body off: the prediction is
  for (std::size_t k = 0; k < matches.size(); ++k) {
    if (off[body[k]]) held_back.push_back(matches[k].source);
  }
  return held_back;
}

std::vector<std::size_t> link_within(const std::vector<Eigen::Vector3d>& points, double radius_m) {
  const std::size_t n = points.size();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  const auto root = [&parent](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  // Pairs closer than the radius are found in a sweep along x: only points within radius_m in x
  // of each other can be.
  std::vector<std::size_t> by_x(n);
  std::iota(by_x.begin(), by_x.end(), std::size_t{0});
  std::sort(by_x.begin(), by_x.end(), [&points](std::size_t a, std::size_t b) {
    return points[a].x() < points[b].x() || (points[a].x() == points[b].x() && a < b);
  });
  const double r2 = radius_m * radius_m;
  for (std::size_t a = 0; a < n; ++a) {
    const Eigen::Vector3d& p = points[by_x[a]];
    for (std::size_t b = a + 1; b < n && points[by_x[b]].x() - p.x() <= radius_m; ++b) {
      if ((points[by_x[b]] - p).squaredNorm() > r2) continue;
      const std::size_t u = root(by_x[a]), v = root(by_x[b]);
      if (u != v) parent[std::max(u, v)] = std::min(u, v);  // the smaller index is the root
    }
  }
  std::vector<std::size_t> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = root(i);
  return out;
}

}  // namespace concord::radar_gicp
