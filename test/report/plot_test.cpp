// The plot helper of the run figures: tick choice.

#include "p3dx/report/plot.hpp"

#include <gtest/gtest.h>

namespace p3dx {
namespace {

TEST(NiceTicks, UsesOneTwoFiveSteps) {
  double step = 0;
  auto ticks = report::niceTicks(0.0, 80.0, 8, step);
  EXPECT_DOUBLE_EQ(step, 10.0);
  ASSERT_EQ(ticks.size(), 9u);
  EXPECT_DOUBLE_EQ(ticks.front(), 0.0);
  EXPECT_DOUBLE_EQ(ticks.back(), 80.0);
  ticks = report::niceTicks(-0.043, 0.052, 5, step);
  EXPECT_DOUBLE_EQ(step, 0.02);
  EXPECT_NEAR(ticks.front(), -0.04, 1e-12);
  EXPECT_NEAR(ticks.back(), 0.04, 1e-12);
  ticks = report::niceTicks(1.0, 1.0, 5, step);  // degenerate: no ticks, no crash
  EXPECT_TRUE(ticks.empty());
}

TEST(NiceTicks, FormatsWithTheDecimalsTheStepNeeds) {
  EXPECT_EQ(report::formatTick(20.0, 10.0), "20");
  EXPECT_EQ(report::formatTick(0.5, 0.5), "0.5");
  EXPECT_EQ(report::formatTick(-0.04, 0.02), "-0.04");
}

}  // namespace
}  // namespace p3dx
