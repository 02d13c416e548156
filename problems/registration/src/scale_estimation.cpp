#include "concord/registration/scale_estimation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

namespace concord::registration {
namespace {

constexpr std::size_t kBins = 4096;
// Candidates closer than this in log-scale (about 5%) count as the same region: the deepest
// stretch is resolved per bin, so one wide peak spans several bins.
constexpr double kSeparation = 0.05;

struct Interval {
  double lo, hi;
};

// Calls visit(interval) for every pair with d_p > 0.
template <class Visit>
void for_each_interval(const CorrespondenceSet& set, double noise_bound, Visit&& visit) {
  const std::size_t n = set.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dp = (set.source[i] - set.source[j]).norm();
      if (!(dp > 0.0)) continue;
      const double dq = (set.target[i] - set.target[j]).norm();
      visit(Interval{std::max(0.0, (dq - 2.0 * noise_bound) / dp), (dq + 2.0 * noise_bound) / dp});
    }
  }
}

// The deepest point of a set of closed intervals, restricted to [from, to]: returns
// {depth, stretch lo, stretch hi}. Endpoints sort with openings before closings at equal
// positions, so touching intervals count as overlapping (they are closed).
struct Deepest {
  std::size_t depth = 0;
  double lo = 0.0, hi = 0.0;
};
Deepest deepest_point(const std::vector<Interval>& intervals, double from, double to) {
  std::vector<std::pair<double, int>> events;
  events.reserve(2 * intervals.size());
  for (const Interval& iv : intervals) {
    const double lo = std::max(iv.lo, from), hi = std::min(iv.hi, to);
    if (lo > hi) continue;
    events.push_back({lo, 0});  // 0 sorts before 1: opening first
    events.push_back({hi, 1});
  }
  std::sort(events.begin(), events.end());
  Deepest best;
  std::size_t depth = 0;
  for (std::size_t k = 0; k < events.size(); ++k) {
    if (events[k].second == 0) {
      ++depth;
      if (depth > best.depth) {
        best.depth = depth;
        best.lo = events[k].first;
        // The stretch ends at the next event: a closing ends it, an opening deepens it (and
        // becomes the new best on the next step).
        best.hi = k + 1 < events.size() ? events[k + 1].first : events[k].first;
      }
    } else {
      --depth;
    }
  }
  return best;
}

}  // namespace

Result<std::vector<ScaleEstimate>> scale_candidates(const CorrespondenceSet& set,
                                                    double noise_bound,
                                                    std::size_t max_candidates) {
  if (!(std::isfinite(noise_bound) && noise_bound > 0.0)) {
    return invalid_argument("scale estimation: noise_bound must be finite and > 0");
  }
  if (max_candidates < 1) return invalid_argument("scale estimation: max_candidates must be >= 1");
  if (set.size() < 2) {
    return Status(StatusCode::kTooFewCorrespondences,
                  "scale estimation needs >= 2 correspondences, got " + std::to_string(set.size()));
  }
  // Bin range: the ratio centres d_q / d_p of all voting pairs (log-spaced bins over them).
  double min_centre = std::numeric_limits<double>::infinity(), max_centre = 0.0;
  std::size_t pairs = 0;
  for_each_interval(set, noise_bound, [&](const Interval& iv) {
    const double centre = 0.5 * (iv.lo + iv.hi);
    min_centre = std::min(min_centre, centre);
    max_centre = std::max(max_centre, centre);
    ++pairs;
  });
  if (pairs == 0) {
    return Status(StatusCode::kDegenerate, "scale estimation: all source points coincide");
  }
  const double log_lo = std::log(min_centre) - 1e-9, log_hi = std::log(max_centre) + 1e-9;
  const double bin_width = (log_hi - log_lo) / kBins;
  auto bin_of = [&](double s) {
    if (!(s > 0.0)) return std::size_t{0};
    const double b = (std::log(s) - log_lo) / bin_width;
    return static_cast<std::size_t>(std::clamp(b, 0.0, static_cast<double>(kBins - 1)));
  };
  auto bin_lo = [&](std::size_t b) {
    return b == 0 ? 0.0 : std::exp(log_lo + static_cast<double>(b) * bin_width);
  };
  auto bin_hi = [&](std::size_t b) {
    return b + 1 == kBins ? std::numeric_limits<double>::infinity()
                          : std::exp(log_lo + static_cast<double>(b + 1) * bin_width);
  };

  // Pass 1: coverage of every bin by a difference array (intervals touching a bin count in it).
  std::vector<long long> diff(kBins + 1, 0);
  for_each_interval(set, noise_bound, [&](const Interval& iv) {
    ++diff[bin_of(iv.lo)];
    --diff[bin_of(iv.hi) + 1];
  });
  std::vector<std::size_t> coverage(kBins);
  long long running = 0;
  for (std::size_t b = 0; b < kBins; ++b) {
    running += diff[b];
    coverage[b] = static_cast<std::size_t>(running);
  }
  std::vector<std::size_t> order(kBins);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return coverage[a] > coverage[b]; });

  // Pass 2+: resolve the deepest bins exactly, a batch at a time. A bin's coverage bounds every
  // depth inside it, so once max_candidates separate candidates are at least as deep as the
  // next bin's coverage, no unresolved bin can change the answer.
  std::vector<ScaleEstimate> resolved;
  auto separate_top = [&]() {
    std::vector<ScaleEstimate> sorted = resolved;
    std::stable_sort(
        sorted.begin(), sorted.end(),
        [](const ScaleEstimate& a, const ScaleEstimate& b) { return a.support > b.support; });
    std::vector<ScaleEstimate> top;
    for (const ScaleEstimate& c : sorted) {
      if (c.support == 0 || !(c.scale > 0.0)) continue;
      bool separate = true;
      for (const ScaleEstimate& t : top) {
        separate &= std::abs(std::log(c.scale / t.scale)) > kSeparation;
      }
      if (separate) top.push_back(c);
      if (top.size() == max_candidates) break;
    }
    return top;
  };
  constexpr std::size_t kBatch = 16;
  std::size_t next = 0;
  while (next < order.size() && coverage[order[next]] > 0) {
    const std::vector<ScaleEstimate> top = separate_top();
    if (top.size() == max_candidates && top.back().support >= coverage[order[next]]) break;
    std::vector<std::size_t> batch;
    for (; next < order.size() && batch.size() < kBatch && coverage[order[next]] > 0; ++next) {
      batch.push_back(order[next]);
    }
    std::vector<std::vector<Interval>> members(batch.size());
    for_each_interval(set, noise_bound, [&](const Interval& iv) {
      for (std::size_t k = 0; k < batch.size(); ++k) {
        if (iv.hi >= bin_lo(batch[k]) && iv.lo <= bin_hi(batch[k])) members[k].push_back(iv);
      }
    });
    for (std::size_t k = 0; k < batch.size(); ++k) {
      const Deepest d = deepest_point(members[k], bin_lo(batch[k]), bin_hi(batch[k]));
      ScaleEstimate c;
      c.support = d.depth;
      c.pairs = pairs;
      c.lower = d.lo;
      c.upper = d.hi;
      c.scale = std::isfinite(d.hi) ? 0.5 * (d.lo + d.hi) : d.lo;
      resolved.push_back(c);
    }
  }
  std::vector<ScaleEstimate> top = separate_top();
  if (top.empty()) return Status(StatusCode::kDegenerate, "scale estimation: no interval voted");
  return top;
}

Result<ScaleEstimate> estimate_scale(const CorrespondenceSet& set, double noise_bound) {
  Result<std::vector<ScaleEstimate>> candidates = scale_candidates(set, noise_bound, 1);
  if (!candidates.ok()) return candidates.status();
  return candidates->front();
}

}  // namespace concord::registration
