#include "p3dx/control/sonar_reaction.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace p3dx::control {
namespace {

constexpr double kFar = 5.0;  // m, no echo

SonarRanges allFar() {
  SonarRanges r;
  r.fill(kFar);
  return r;
}

SonarRanges with(std::initializer_list<std::pair<int, double>> readings) {
  SonarRanges r = allFar();
  for (const auto& [i, range] : readings) r[static_cast<std::size_t>(i)] = range;
  return r;
}

TEST(SonarReaction, NothingNear) {
  const SonarReaction s = sonarReaction(allFar(), SonarParams{});
  EXPECT_EQ(s.overall, 0);
  EXPECT_DOUBLE_EQ(s.v_scale, 1.0);
  EXPECT_DOUBLE_EQ(s.omega_correction, 0.0);
  EXPECT_FALSE(s.hold_heading);
}

TEST(SonarReaction, Level2DistancesPerSonar) {
  const SonarParams p;
  EXPECT_DOUBLE_EQ(level2DistanceMm(0, p), 250.0);  // +90
  EXPECT_DOUBLE_EQ(level2DistanceMm(7, p), 250.0);  // -90
  for (int i = 1; i <= 6; ++i) EXPECT_DOUBLE_EQ(level2DistanceMm(i, p), 350.0);
}

// Table 1, row "level 1": any front sonar under 450 mm halves v_ref, no turn.
TEST(SonarReaction, Table1Level1HalvesSpeed) {
  const SonarParams p;
  for (int i = 1; i <= 6; ++i) {
    const SonarReaction s = sonarReaction(with({{i, 0.40}}), p);
    EXPECT_EQ(s.overall, 1) << "sonar " << i;
    EXPECT_EQ(s.level[static_cast<std::size_t>(i)], 1);
    EXPECT_DOUBLE_EQ(s.v_scale, 0.5);
    EXPECT_DOUBLE_EQ(s.omega_correction, 0.0);
    EXPECT_FALSE(s.hold_heading);
  }
  // 450 mm itself is not in level 1; 449 mm is.
  EXPECT_EQ(sonarReaction(with({{3, 0.451}}), p).overall, 0);
  EXPECT_EQ(sonarReaction(with({{3, 0.449}}), p).overall, 1);
}

// Table 1, row "level 2": 350 mm for the front sonars, 250 mm for the +-90 ones.
TEST(SonarReaction, Table1Level2QuartersSpeedAndTurnsAway) {
  const SonarParams p;
  const SonarReaction front = sonarReaction(with({{2, 0.34}}), p);  // +30 deg
  EXPECT_EQ(front.overall, 2);
  EXPECT_DOUBLE_EQ(front.v_scale, 0.25);
  EXPECT_LT(front.omega_correction, 0.0);  // obstacle on the left turns right
  // 300 mm: level 2 for a front sonar, only level 1 for a side one.
  EXPECT_EQ(sonarReaction(with({{1, 0.30}}), p).overall, 2);
  EXPECT_EQ(sonarReaction(with({{0, 0.30}}), p).overall, 1);
  EXPECT_EQ(sonarReaction(with({{0, 0.24}}), p).overall, 2);
  EXPECT_EQ(sonarReaction(with({{7, 0.24}}), p).overall, 2);
  // Right side: turns left.
  EXPECT_GT(sonarReaction(with({{5, 0.30}}), p).omega_correction, 0.0);
  EXPECT_GT(sonarReaction(with({{7, 0.20}}), p).omega_correction, 0.0);
}

TEST(SonarReaction, TurnAwayFormulaByHand) {
  SonarParams p;
  p.gain = 2.0e-5;
  // +50 deg at 300 mm: (135 - 50) * (350 - 300) = 85 * 50 = 4250 deg*mm.
  const SonarReaction one = sonarReaction(with({{1, 0.30}}), p);
  EXPECT_EQ(one.contributing, 1);
  EXPECT_NEAR(one.sonar_adjust, 4250.0, 1e-9);
  EXPECT_NEAR(one.omega_correction, -0.085, 1e-12);
  // + -50 deg at 200 mm: -(85 * 150) = -12750; average (4250 - 12750) / 2 = -4250: the right
  // side is closer, the robot turns left at 0.085 rad/s.
  const SonarReaction two = sonarReaction(with({{1, 0.30}, {6, 0.20}}), p);
  EXPECT_EQ(two.contributing, 2);
  EXPECT_NEAR(two.sonar_adjust, -4250.0, 1e-9);
  EXPECT_NEAR(two.omega_correction, 0.085, 1e-12);
  // +90 deg at 200 mm: 45 * 50 = 2250; +10 deg at 100 mm: 125 * 250 = 31250; a level-1-only
  // sonar (-30 deg at 400 mm) does not contribute. Average (2250 + 31250) / 2 = 16750.
  const SonarReaction three = sonarReaction(with({{0, 0.20}, {3, 0.10}, {5, 0.40}}), p);
  EXPECT_EQ(three.contributing, 2);
  EXPECT_EQ(three.level[5], 1);
  EXPECT_NEAR(three.sonar_adjust, 16750.0, 1e-9);
  EXPECT_NEAR(three.omega_correction, -0.335, 1e-12);
  EXPECT_DOUBLE_EQ(three.v_scale, 0.25);
}

// Table 1, the +-90 deg rule: a side sonar between 250 and 450 mm with no other warning holds
// the heading (no correction towards that wall).
TEST(SonarReaction, Table1SideSonarHoldsHeading) {
  const SonarParams p;
  const SonarReaction left = sonarReaction(with({{0, 0.35}}), p);
  EXPECT_TRUE(left.hold_heading);
  EXPECT_TRUE(left.inhibit.no_left);
  EXPECT_FALSE(left.inhibit.no_right);
  EXPECT_DOUBLE_EQ(left.v_scale, 0.5);  // still level 1
  EXPECT_DOUBLE_EQ(left.omega_correction, 0.0);
  const SonarReaction right = sonarReaction(with({{7, 0.35}}), p);
  EXPECT_TRUE(right.hold_heading);
  EXPECT_TRUE(right.inhibit.no_right);
  EXPECT_FALSE(right.inhibit.no_left);
  // Both walls near (a narrow passage): both corrections held.
  const SonarReaction both = sonarReaction(with({{0, 0.35}, {7, 0.40}}), p);
  EXPECT_TRUE(both.inhibit.no_left && both.inhibit.no_right);
  // Another warning cancels the rule: a front sonar in level 1, or a side one in level 2.
  EXPECT_FALSE(sonarReaction(with({{0, 0.35}, {3, 0.40}}), p).hold_heading);
  EXPECT_FALSE(sonarReaction(with({{0, 0.35}, {7, 0.20}}), p).hold_heading);
  EXPECT_FALSE(sonarReaction(with({{0, 0.20}}), p).hold_heading);
}

TEST(SonarReaction, InvalidReadingsAreNoEcho) {
  const SonarReaction s = sonarReaction(with({{1, 0.0},
                                              {2, -1.0},
                                              {3, std::numeric_limits<double>::quiet_NaN()},
                                              {4, std::numeric_limits<double>::infinity()}}),
                                        SonarParams{});
  EXPECT_EQ(s.overall, 0);
}

TEST(SonarReaction, ConfiguredDistancesAndFactors) {
  SonarParams p;
  p.level1_mm = 600.0;
  p.level2_front_mm = 500.0;
  p.level1_v_factor = 0.7;
  p.level2_v_factor = 0.1;
  EXPECT_DOUBLE_EQ(sonarReaction(with({{3, 0.55}}), p).v_scale, 0.7);
  EXPECT_DOUBLE_EQ(sonarReaction(with({{3, 0.45}}), p).v_scale, 0.1);
}

}  // namespace
}  // namespace p3dx::control
