// The avoidance step's pure pieces: the part of a detour that leaves the plan it replaced; its
// stepping aside for someone coming head-on.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/daemon/avoidance_step.hpp"
#include "p3dx/robot/p3dx_params.hpp"

namespace p3dx::daemon {
namespace {

// A straight path along y = 0 from x0 to x1, a sample every 0.05 m, with `bump(x)` added to y.
template <class Bump>
trajectory::Trajectory path(double x0, double x1, Bump bump) {
  trajectory::Trajectory t;
  double s = 0.0;
  for (double x = x0; x <= x1 + 1e-9; x += 0.05) {
    trajectory::Sample p;
    p.x = x;
    p.y = bump(x);
    if (!t.empty()) s += std::hypot(p.x - t.back().x, p.y - t.back().y);
    p.s = s;
    t.push_back(p);
  }
  return t;
}

TEST(DetourPart, FromWhereItLeavesTheOldPlanToWhereItRejoinsIt) {
  const trajectory::Trajectory old = path(0.0, 20.0, [](double) { return 0.0; });
  // From x = 2 round something at x = 5 (0.5 m aside) and back on the old plan by x = 8.
  const trajectory::Trajectory detour = path(2.0, 20.0, [](double x) {
    return x > 3.0 && x < 7.0 ? 0.5 * std::sin(3.14159265 * (x - 3.0) / 4.0) : 0.0;
  });
  double rejoin_s = -1.0;
  const std::vector<Eigen::Vector2d> part = detourPart(detour, old, 40, 0.1, 0.05, 30.0, rejoin_s);
  ASSERT_GT(part.size(), 30u);
  EXPECT_NEAR(part.front().x(), 3.0, 0.2);  // the last point on the old plan before it leaves
  EXPECT_NEAR(part.back().x(), 7.0, 0.2);   // the first one back on it
  double max_y = 0.0;
  for (std::size_t i = 1; i < part.size(); ++i) {
    max_y = std::max(max_y, part[i].y());
    EXPECT_LT((part[i] - part[i - 1]).norm(), 0.2) << i;
  }
  EXPECT_NEAR(max_y, 0.5, 0.02);
  // The rejoin's arc length on the detour: the robot is past it from x = 7 on.
  EXPECT_GT(rejoin_s, 5.0);
  EXPECT_LT(rejoin_s, 5.6);
}

TEST(DetourPart, APathThatNeverLeavesHasNoDetourAndOneThatNeverRejoinsIsCut) {
  const trajectory::Trajectory old = path(0.0, 20.0, [](double) { return 0.0; });
  double rejoin_s = -1.0;
  EXPECT_TRUE(detourPart(old, old, 0, 0.1, 0.05, 30.0, rejoin_s).empty());
  // Leaves at x = 1 and stays 1 m aside: cut at max_length (5 m).
  const trajectory::Trajectory away =
      path(0.0, 20.0, [](double x) { return x > 1.0 ? std::min(1.0, x - 1.0) : 0.0; });
  const std::vector<Eigen::Vector2d> part = detourPart(away, old, 0, 0.1, 0.05, 5.0, rejoin_s);
  ASSERT_FALSE(part.empty());
  EXPECT_NEAR(part.front().x(), 1.0, 0.1);
  EXPECT_LE(rejoin_s, 5.0 + 1e-9);
  EXPECT_GT(rejoin_s, 4.8);
}

// The robot driving +x at 0.3 m/s along y = 5 of an open 20 x 10 m map for 2 s, its two front
// sonars (each firing every 0.32 s) seeing something ahead, 4.5 m off at first, that walks
// towards it at `speed`: whether the step plans a step aside.
bool stepsAside(double speed) {
  const map::OccupancyGrid grid(400, 200, 0.05, {0.0, 0.0, 0.0}, map::CellState::kFree);
  trajectory::Trajectory reference = path(2.0, 18.0, [](double) { return 5.0; });
  AvoidancePlanning planning;
  planning.waypoints = {{2.0, 5.0}, {18.0, 5.0}};
  planning.goal = {18.0, 5.0};
  planning.threaded = false;
  AvoidanceStep step({}, grid, planning, reference);
  double x = 4.0, other = 4.0 + robot::kFrontOfAxle + 4.5;
  for (double t = 0.0; t < 2.0; t += 0.1) {
    robot::RobotState state;
    state.stamp_s = t;
    state.odom = {x - 4.0, 0.0, 0.0};
    state.v = 0.3;
    for (int i = 0; i < robot::kNumFrontSonars; ++i) {
      const bool front = i == 3 || i == 4;
      state.sonar[i] = {front ? other - x - robot::kFrontSonarMounts[i].x : robot::kSonarMaxRange,
                        std::floor(t / 0.32) * 0.32};
    }
    control::TrackOutput track;
    track.command = {0.3, 0.0};
    track.ref_index = static_cast<std::size_t>((x - 2.0) / 0.05);
    track.ref = reference[track.ref_index];
    const AvoidanceOutput& out = step.step({x, 5.0, 0.0}, state, t, track);
    if (out.mode == AvoidanceMode::kNewPlan) return step.newPlan().aside;
    x += 0.03;
    other -= 0.1 * speed;
  }
  return false;
}

TEST(AvoidanceStep, SomeoneComingHeadOnIsSteppedAsideForAndSomethingStandingIsNot) {
  EXPECT_TRUE(stepsAside(0.6));
  EXPECT_FALSE(stepsAside(0.0));
  EXPECT_FALSE(stepsAside(-0.3));  // walking away, slower than the robot
}

}  // namespace
}  // namespace p3dx::daemon
