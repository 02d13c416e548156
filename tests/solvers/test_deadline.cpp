// The solvers' adaptive deadline: never expires without a deadline, and a loop of expensive
// steps stops within about one step of it (a fixed clock stride overran by hundreds of steps).
#include <gtest/gtest.h>

#include "stopwatch.h"

namespace concord::solvers {
namespace {

void spin_for(double seconds) {
  const Stopwatch spin;
  while (spin.seconds() < seconds) {
  }
}

TEST(Deadline, NoDeadlineNeverExpires) {
  const Stopwatch clock;
  Deadline none(clock, 0.0);
  for (int i = 0; i < 100000; ++i) ASSERT_FALSE(none.expired());
}

TEST(Deadline, ExpensiveStepsStopWithinAboutOneStep) {
  constexpr double kStep = 2e-3;
  constexpr double kLimit = 0.05;
  const Stopwatch clock;
  Deadline deadline(clock, kLimit);
  int steps = 0;
  while (!deadline.expired()) {
    spin_for(kStep);
    ++steps;
    ASSERT_LT(steps, 1000);
  }
  EXPECT_GE(clock.seconds(), kLimit);
  // One step past the limit plus the scheduler's noise; a stride of 256 steps would be 0.5 s.
  EXPECT_LE(clock.seconds(), kLimit + 3 * kStep + 0.02);
  EXPECT_TRUE(deadline.expired());  // stays expired
}

TEST(Deadline, CheapStepsExpireToo) {
  const Stopwatch clock;
  Deadline deadline(clock, 0.02);
  std::uint64_t steps = 0;
  while (!deadline.expired()) ++steps;
  EXPECT_GE(clock.seconds(), 0.02);
  EXPECT_LE(clock.seconds(), 0.04);
  EXPECT_GT(steps, 64u);
}

}  // namespace
}  // namespace concord::solvers
