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

TEST(ManualClock, JumpsForwardOnlyAndNeverBack) {
  ManualClock clock;
  clock.sleepUntil(1.5);
  EXPECT_DOUBLE_EQ(clock.now(), 1.5);
  clock.sleepUntil(1.0);
  EXPECT_DOUBLE_EQ(clock.now(), 1.5);
}

}  // namespace
}  // namespace p3dx::robot
