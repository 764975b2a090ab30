#include "p3dx/control/nearest_point.hpp"

#include <gtest/gtest.h>

#include "test_helpers.hpp"

namespace p3dx::control {
namespace {

// Out along +x for 10 m, back along the same line (a second pass through the same corridor).
trajectory::Trajectory outAndBack() {
  trajectory::Trajectory traj;
  double s = 0.0;
  for (int i = 0; i <= 100; ++i) {
    traj.push_back({0.1 * i, 0.1 * i, 0.0, 0.0, 0.3, 0.0, 0.0, s});
    s += 0.1;
  }
  for (int i = 1; i <= 100; ++i) {
    traj.push_back({10.0 + 0.1 * i, 10.0 - 0.1 * i, 0.05, geometry::kPi, 0.3, 0.0, 0.0, s});
    s += 0.1;
  }
  return traj;
}

TEST(NearestPoint, FindsTheNearestSampleAheadInTheWindow) {
  const auto traj = test::straightLine(0.3, 0.1, 30.0);  // samples every 0.03 m
  NearestPointParams p;
  const NearestPointResult r = nearestPoint({0}, traj, {0.31, 0.2, 0.0}, p);
  EXPECT_EQ(r.state.index, 10u);
  EXPECT_NEAR(r.distance, std::hypot(0.01, 0.2), 1e-9);
}

TEST(NearestPoint, NeverMovesBackwards) {
  const auto traj = test::straightLine(0.3, 0.1, 30.0);
  const NearestPointResult r = nearestPoint({50}, traj, {0.0, 0.0, 0.0}, NearestPointParams{});
  EXPECT_EQ(r.state.index, 50u);
}

TEST(NearestPoint, IsBoundedBySamplesAndDistance) {
  const auto traj = test::straightLine(0.3, 0.1, 30.0);
  NearestPointParams p;
  p.window_samples = 40;
  p.window_distance = 0.0;  // unbounded in distance
  EXPECT_EQ(nearestPoint({0}, traj, {5.0, 0.0, 0.0}, p).state.index, 40u);
  p.window_distance = 0.5;  // 0.5 m = 16 samples of 0.03 m
  EXPECT_EQ(nearestPoint({0}, traj, {5.0, 0.0, 0.0}, p).state.index, 16u);
  // At the end it stays on the last sample.
  EXPECT_EQ(nearestPoint({traj.size() - 1}, traj, {50.0, 0.0, 0.0}, p).state.index,
            traj.size() - 1);
  // An index past the end is clamped.
  EXPECT_EQ(nearestPoint({traj.size() + 10}, traj, {0.0, 0.0, 0.0}, p).state.index,
            traj.size() - 1);
  EXPECT_EQ(nearestPoint({3}, trajectory::Trajectory{}, {0.0, 0.0, 0.0}, p).state.index, 0u);
}

TEST(NearestPoint, DoesNotJumpToALaterPassThroughTheSameCorridor) {
  const auto traj = outAndBack();
  const NearestPointParams p;
  // Robot driving out 4 cm off the outward samples, 1 cm from the return pass's: the search
  // follows the outward pass. (Within window_distance = 2 m of arc length of the turn-around
  // the two passes are both in the window; the guarantee is for passes farther apart.)
  NearestPointState state{0};
  for (double x = 0.0; x <= 8.0; x += 0.03) {
    state = nearestPoint(state, traj, {x, 0.04, 0.0}, p).state;
    ASSERT_LE(state.index, 100u) << "jumped to the return pass at x = " << x;
  }
  EXPECT_EQ(state.index, 80u);
  // Even a pose right on the return pass does not pull the index there from far behind.
  state = nearestPoint({20}, traj, {2.0, 0.05, geometry::kPi}, p).state;
  EXPECT_EQ(state.index, 20u);
  // On the way back, it follows the return pass.
  state = NearestPointState{100};
  for (double x = 10.0; x >= 1.0; x -= 0.03) {
    state = nearestPoint(state, traj, {x, 0.05, geometry::kPi}, p).state;
  }
  EXPECT_GE(state.index, 185u);
}

TEST(TimeIndex, LastSampleNotAfterT) {
  const auto traj = test::straightLine(0.3, 0.1, 10.0);
  EXPECT_EQ(timeIndex(traj, -1.0), 0u);
  EXPECT_EQ(timeIndex(traj, 0.0), 0u);
  EXPECT_EQ(timeIndex(traj, 0.25), 2u);
  EXPECT_EQ(timeIndex(traj, 0.25, 1), 2u);
  EXPECT_EQ(timeIndex(traj, 0.25, 50), 2u);  // hint past t: binary search back
  EXPECT_EQ(timeIndex(traj, 100.0, 7), traj.size() - 1);
  EXPECT_EQ(timeIndex(trajectory::Trajectory{}, 1.0), 0u);
}

}  // namespace
}  // namespace p3dx::control
