// Wall-clock timing and deadlines for solvers (internal).
#pragma once

#include <chrono>
#include <cstdint>

namespace concord::solvers {

class Stopwatch {
 public:
  Stopwatch() : start_(Clock::now()) {}
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

// Tells a loop whose steps cost anything from tens of nanoseconds to milliseconds (a search node
// on 64 or on 5000 vertices; the same node under a sanitizer) when its deadline has passed. The
// clock (about 25 ns) is read every `stride` steps; the stride doubles while readings fall less
// than kMinGapS apart, up to kMaxStride, and drops to 1 when they fall more than kMaxGapS apart.
// Cheap steps then pay under 2% for the clock, and expensive ones overrun the deadline by about
// one step, not by a fixed 256 of them: a colouring node on a 5000-vertex registration graph
// costs ~0.1 ms (N = 5000 at 50% outliers: ~5000 nodes in 0.2-0.6 s), so a 256-node stride could
// overrun a limit by 25 ms.
class Deadline {
 public:
  // deadline_s <= 0: no deadline, expired() is always false.
  Deadline(const Stopwatch& clock, double deadline_s) : clock_(&clock), deadline_s_(deadline_s) {
    if (deadline_s_ > 0.0) last_reading_s_ = clock.seconds();
  }

  // Counts one step; true from the first reading at or after the deadline on.
  bool expired() {
    if (deadline_s_ <= 0.0 || expired_) return expired_;
    if (++steps_ < stride_) return false;
    steps_ = 0;
    const double now = clock_->seconds();
    if (now >= deadline_s_) return expired_ = true;
    const double gap = now - last_reading_s_;
    last_reading_s_ = now;
    if (gap < kMinGapS && stride_ < kMaxStride) {
      stride_ *= 2;
    } else if (gap > kMaxGapS) {
      stride_ = 1;
    }
    return false;
  }

 private:
  static constexpr double kMinGapS = 20e-6;
  static constexpr double kMaxGapS = 200e-6;
  static constexpr std::uint32_t kMaxStride = 64;

  const Stopwatch* clock_;
  double deadline_s_;
  double last_reading_s_ = 0.0;
  std::uint32_t stride_ = 1;
  std::uint32_t steps_ = 0;
  bool expired_ = false;
};

}  // namespace concord::solvers
