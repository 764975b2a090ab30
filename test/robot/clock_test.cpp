#include "p3dx/robot/clock.hpp"

#include <gtest/gtest.h>

namespace p3dx::robot {
namespace {

TEST(SteadyClock, SleepUntilReachesTheDeadline) {
  SteadyClock clock;
  const double deadline = clock.now() + 0.005;
  clock.sleepUntil(deadline);
  EXPECT_GE(clock.now(), deadline);
}

// The spin's last stretch reads the clock: it must not end the sleep early, neither when the
// deadline is farther than the spin nor when it is nearer.
TEST(SteadyClock, SpinningTheLastStretchNeverWakesBeforeTheDeadline) {
  SteadyClock clock(0.002);
  for (const double ahead_s : {0.005, 0.001, 0.0}) {
    const double deadline = clock.now() + ahead_s;
    clock.sleepUntil(deadline);
    EXPECT_GE(clock.now(), deadline) << ahead_s;
  }
}

TEST(ManualClock, JumpsForwardOnlyAndNeverBack) {
  ManualClock clock;
  clock.sleepUntil(1.5);
  EXPECT_DOUBLE_EQ(clock.now(), 1.5);
  clock.sleepUntil(1.0);
  EXPECT_DOUBLE_EQ(clock.now(), 1.5);
}

}  // namespace
}  // namespace p3dx::robot
