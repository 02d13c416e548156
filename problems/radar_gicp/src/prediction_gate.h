// The validation gates around the odometry's motion prediction (GicpParams::prediction_gate,
// GicpParams::body_gate): which matches are consistent with where the priors put the source
// points. Internal to align().
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "concord/radar_gicp/gicp.h"

namespace concord::radar_gicp {

// A source point and its nearest target point under the current estimate.
struct Match {
  std::size_t source, target;
};

// Where the priors put each source point in the target frame and how uncertain that is. With
// R = R_p exp(theta) (theta ~ N(0, S_theta), the rotation prior) and t = origin + R b + n
// (n ~ N(0, S_n), the motion prior), a source point p lands at
// R (p + b) + origin + n ~ R_p (p + b) + origin + n - R_p [p + b]x theta, so its predicted
// position is R_p (p + b) + origin with covariance S_n + R_p [p + b]x S_theta [p + b]x^T R_p^T,
// plus R_p C_p R_p^T for the point's own GICP covariance C_p.
class PredictionGate {
 public:
  // The covariances are the priors' own: S_n of the translation, S_theta of the rotation.
  PredictionGate(const PreparedCloud& source, const MotionPrior& translation,
                 const Eigen::Matrix3d& translation_cov, const RotationPrior& rotation,
                 const Eigen::Matrix3d& rotation_cov, double chi2);

  // The covariance L^-1 L^-T a prior's square-root information L stands for; unset when L is
  // singular (an infinite variance has no gate).
  static std::optional<Eigen::Matrix3d> covariance_of(const Eigen::Matrix3d& sqrt_information);

  // The per-match gate: the match's residual at the prediction within chi2 of the points' and
  // the prediction's covariances.
  bool admits(const Match& m, const PreparedCloud& target) const;

  // The body gate: the matches are grouped into bodies (source points linked by chains of
  // neighbours at most `radius_m` apart), and every body of at least kMinBodyMatches whose mean
  // residual at the prediction is off by more than chi2 allows is held back whole.
  // The mean is information-weighted (each match's by its points' GICP covariances), and its
  // covariance is the inverse of the summed information (the matches' own noise, which
  // averages out) plus the prediction's uncertainty at the body's centroid (common to all its
  // matches, which does not). A moving object's matches are each off the prediction by less
  // than their own noise when it moves mostly within its surfaces, but all by the same motion;
  // a static body's mean is off only by the prediction's error. When every body tested is off,
  // nothing is removed: then the prediction itself is wrong (a manoeuvre the motion model did
  // not foresee), not the scene moving. A mover may outnumber the static scene; it cannot be all
  // of it. Returns the source indices of the matches held back, in the order of `matches`.
  // Not const: each match's information and weighted residual at the prediction depend only on
  // its two points, so they are kept for the next call (ICP iterations keep most matches);
  // `source` and `target` must therefore be the same clouds in every call.
  std::vector<std::size_t> bodies_off_prediction(const std::vector<Match>& matches,
                                                 const PreparedCloud& source,
                                                 const PreparedCloud& target, double radius_m);

  // Fewer matches are left to the per-match test: one is that test again, and two neighbouring
  // detections are as often two samples of one static surface as a body.
  static constexpr std::size_t kMinBodyMatches = 3;

 private:
  double chi2_;
  Eigen::Matrix3d rotation_, translation_cov_, rotation_cov_;
  Eigen::Vector3d body_offset_;
  std::vector<Eigen::Vector3d> position_;    // predicted, per source point
  std::vector<Eigen::Matrix3d> covariance_;  // of the per-match test, per source point
  // Per source point, the body test's terms of its last match: W = (R C_p R^T + C_q)^-1 and W e
  // (usable false when that covariance is not positive definite).
  struct MatchTerms {
    std::size_t target = SIZE_MAX;
    bool usable = false;
    Eigen::Matrix3d information;
    Eigen::Vector3d weighted_residual;
  };
  std::vector<MatchTerms> terms_;
  // The prediction's own uncertainty carried to a source-frame point: S_n + J S_theta J^T.
  Eigen::Matrix3d prediction_covariance(const Eigen::Vector3d& point) const;
  const MatchTerms& terms_of(const Match& m, const PreparedCloud& source,
                             const PreparedCloud& target);
};

// Single-linkage groups: for each point, the smallest index of the points it is linked to by a
// chain of neighbours at most radius_m apart (so equal values mean one group).
std::vector<std::size_t> link_within(const std::vector<Eigen::Vector3d>& points, double radius_m);

}  // namespace concord::radar_gicp
