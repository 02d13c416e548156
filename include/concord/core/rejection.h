// RejectionStrategy: what a problem does with its correspondences before and during refinement,
// parsed from (and printed back to) one string so experiments can sweep strategies by name.
//
// Grammar (stages joined by '+', at most one consensus stage (pcm or ransac) first, at most one
// loss stage):
//   none
//   mest:<kernel>[:<scale>]                  M-estimator in the refinement (robust_loss.h)
//   gnc:<kernel>[:<scale>]                   graduated non-convexity, kernel gm or tls
//   pcm:<invariant>:<solver>[:<threshold>]   max-clique rejection before refinement
//   pcm:<invariant>:<solver>[:<threshold>]+mest:<kernel>[:<scale>]   (or +gnc:...)
//   ransac[:<max_iterations>]                hypothesise-and-verify consensus (problems with a
//                                            minimal solver; may also be followed by +mest/+gnc)
// Kernels: huber cauchy gm tukey welsch tls. Invariant and solver are names checked later
// against the registries (e.g. euclidean / mahalanobis, exact / greedy / kcore). The threshold
// overrides the invariant's default (epsilon in metres for euclidean, tau for mahalanobis).
//
// to_string() gives the canonical text; parse(to_string(s)) == s, and canonical input strings
// round-trip exactly. Numbers print in shortest form with at least one decimal ("1.0", "0.25").
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "concord/core/result.h"
#include "concord/core/robust_loss.h"

namespace concord {

struct PcmStage {
  std::string invariant;             // "euclidean", "mahalanobis", ...
  std::string solver;                // "exact", "greedy", ...
  std::optional<double> threshold;   // invariant threshold override
  bool operator==(const PcmStage&) const = default;
};

struct RansacStage {
  std::optional<long long> max_iterations;  // unset: the problem's default
  bool operator==(const RansacStage&) const = default;
};

enum class LossStageKind { kMEstimator, kGnc };

struct LossStage {
  LossStageKind kind = LossStageKind::kMEstimator;
  RobustKernel kernel = RobustKernel::kHuber;
  std::optional<double> scale;  // unset: default_robust_scale(kernel)
  RobustLoss loss() const;      // the kernel with its effective scale
  bool operator==(const LossStage&) const = default;
};

struct RejectionStrategy {
  std::optional<PcmStage> pcm;
  std::optional<RansacStage> ransac;  // never together with pcm
  std::optional<LossStage> loss;

  bool is_none() const { return !pcm && !ransac && !loss; }
  std::string to_string() const;
  // Fails with kInvalidArgument naming the bad token and the valid alternatives.
  static Result<RejectionStrategy> parse(std::string_view text);
  bool operator==(const RejectionStrategy&) const = default;
};

// Shortest round-trip decimal text with at least one fractional digit ("1.0", "6.63", "1e-05").
std::string format_number(double value);

}  // namespace concord
