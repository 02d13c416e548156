// Wall-clock timing and deadlines for solvers (internal).
#pragma once

#include <chrono>

namespace concord::solvers {

class Stopwatch {
 public:
  Stopwatch() : start_(Clock::now()) {}
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

}  // namespace concord::solvers
