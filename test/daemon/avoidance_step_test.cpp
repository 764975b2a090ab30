// The avoidance step's pure pieces: the part of a detour that leaves the plan it replaced; its
// stepping aside for someone coming head-on, or giving way to them in a corridor.
#include <algorithm>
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

// What the step plans for someone coming head-on (AvoidanceStep::closingIn).
enum class Reaction { kNone, kAside, kGiveWay };

// The robot driving +x at 0.3 m/s along y = 5 of `grid` for 2 s, the front sonars `seeing`
// (each firing every 0.32 s; the others see nothing) seeing something ahead, 4.5 m off at
// first, that walks towards it at `speed`: what the step plans.
Reaction reaction(const map::OccupancyGrid& grid, double speed, const std::vector<int>& seeing) {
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
      const bool sees = std::find(seeing.begin(), seeing.end(), i) != seeing.end();
      state.sonar[i] = {sees ? other - x - robot::kFrontSonarMounts[i].x : robot::kSonarMaxRange,
                        std::floor(t / 0.32) * 0.32};
    }
    control::TrackOutput track;
    track.command = {0.3, 0.0};
    track.ref_index = static_cast<std::size_t>((x - 2.0) / 0.05);
    track.ref = reference[track.ref_index];
    const AvoidanceOutput& out = step.step({x, 5.0, 0.0}, state, t, track);
    if (out.mode == AvoidanceMode::kNewPlan) {
      return step.newPlan().give_way ? Reaction::kGiveWay
             : step.newPlan().aside  ? Reaction::kAside
                                     : Reaction::kNone;
    }
    x += 0.03;
    other -= 0.1 * speed;
  }
  return Reaction::kNone;
}

// An open 20 x 10 m map.
map::OccupancyGrid open() {
  return map::OccupancyGrid(400, 200, 0.05, {0.0, 0.0, 0.0}, map::CellState::kFree);
}

// A 1.8 m corridor along y = 5 (walls at y = 4.1 and 5.9) with an office door's recess on its
// left, 1.5 m wide and 1.7 m deep, just ahead of the robot; with `lobby`, a 2 m wide opening on
// its right, 2.5 m deep, about where someone seen 3.3 m ahead walks.
map::OccupancyGrid corridor(bool lobby = false) {
  map::OccupancyGrid grid(400, 200, 0.05, {0.0, 0.0, 0.0}, map::CellState::kOccupied);
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) {
      const Eigen::Vector2d p = grid.cellCenter(c, r);
      const bool way = p.x() > 0.5 && p.x() < 19.5 && p.y() > 4.1 && p.y() < 5.9;
      const bool recess = p.x() > 4.0 && p.x() < 5.5 && p.y() >= 5.9 && p.y() < 7.6;
      const bool opening = lobby && p.x() > 7.0 && p.x() < 9.0 && p.y() > 1.6 && p.y() <= 4.1;
      if (way || recess || opening) grid.set(c, r, map::CellState::kFree);
    }
  }
  return grid;
}

TEST(AvoidanceStep, SomeoneComingHeadOnIsSteppedAsideForAndSomethingStandingIsNot) {
  EXPECT_EQ(reaction(open(), 0.6, {3, 4}), Reaction::kAside);
  EXPECT_EQ(reaction(open(), 0.0, {3, 4}), Reaction::kNone);
  EXPECT_EQ(reaction(open(), -0.3, {3, 4}), Reaction::kNone);  // walking away, slower
}

TEST(AvoidanceStep, InACorridorSomeoneOnItsMiddleIsGivenWayToAndSomeoneOffItSteppedAsideFor) {
  // Both sonars either side of the heading (+-10 deg) see them: they walk the middle, the 1.8 m
  // corridor leaves no room beside them; give way in the recess.
  EXPECT_EQ(reaction(corridor(), 0.6, {3, 4}), Reaction::kGiveWay);
  // Only the right one sees them, the left one sees nobody as far: they walk right of the
  // middle, and there is room on the left (a turn to the recess would put the robot in their
  // way: the blind walker walked into it). Before, one sonar's reading put them 0.25 m off
  // the robot's line wherever they walked and the robot gave way to both.
  EXPECT_EQ(reaction(corridor(), 0.6, {4}), Reaction::kAside);
  EXPECT_EQ(reaction(corridor(), 0.6, {3}), Reaction::kAside);
  // Someone on the middle beside an opening: they are met short of it, where there is no room.
  EXPECT_EQ(reaction(corridor(true), 0.6, {3, 4}), Reaction::kGiveWay);
}

// The open map split by a wall at x = 10: nothing on its east side leads west.
map::OccupancyGrid split() {
  map::OccupancyGrid grid = open();
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) {
      if (std::abs(grid.cellCenter(c, r).x() - 10.0) < 0.15)
        grid.set(c, r, map::CellState::kOccupied);
    }
  }
  return grid;
}

// The step driven standing (the sonars see nothing) at `at(t)` every 0.1 s from t0 to t1;
// returns the first mode other than kGuard and kPlanning (kGuard if none), and whether the
// command was ever not zero while planning or waiting to plan.
AvoidanceMode drive(AvoidanceStep& step, const trajectory::Trajectory& reference, double t0,
                    double t1, const geometry::Pose2& at, bool& moved) {
  for (double t = t0; t < t1; t += 0.1) {
    robot::RobotState state;
    state.stamp_s = t;
    for (int i = 0; i < robot::kNumFrontSonars; ++i) state.sonar[i] = {robot::kSonarMaxRange, t};
    control::TrackOutput track;
    track.command = {0.3, 0.0};
    track.ref = reference.front();
    const AvoidanceOutput& out = step.step(at, state, t, track);
    if (out.mode == AvoidanceMode::kPlanning) {
      moved = moved || out.command.v != 0.0 || out.command.omega != 0.0;
    } else if (out.mode != AvoidanceMode::kGuard) {
      return out.mode;
    }
  }
  return AvoidanceMode::kGuard;
}

// A replan that finds no way just after the estimate jumped (docs/localization.md, "Known
// gaps": the belief may be corrected by the filter's next check) holds the robot and is tried
// again every kJumpRetryWait s, kJumpRetries times, before the run is blocked; once the
// estimate is where a way is, the retry plans. Without a jump, no way is blocked at once.
TEST(AvoidanceStep, AReplanThatFailsAfterAJumpIsRetriedBeforeTheRunIsBlocked) {
  const trajectory::Trajectory reference = path(2.0, 8.0, [](double) { return 5.0; });
  AvoidancePlanning planning;
  planning.waypoints = {{2.0, 5.0}, {8.0, 5.0}};
  planning.goal = {8.0, 5.0};
  planning.threaded = false;
  const geometry::Pose2 east{15.0, 5.0, 0.0}, west{3.0, 5.0, 0.0};
  const double wait = AvoidanceStep::kJumpRetryWait;
  const int retries = AvoidanceStep::kJumpRetries;
  {
    AvoidanceStep step({}, split(), planning, reference);
    step.requestReplan();
    bool moved = false;
    EXPECT_EQ(drive(step, reference, 0.0, 1.0, east, moved), AvoidanceMode::kBlocked);
  }
  {
    AvoidanceStep step({}, split(), planning, reference);
    step.estimateJumped(0.0);
    bool moved = false;
    EXPECT_EQ(drive(step, reference, 0.0, retries * wait - 0.5, east, moved),
              AvoidanceMode::kGuard);
    EXPECT_EQ(drive(step, reference, retries * wait - 0.5, retries * wait + 1.0, east, moved),
              AvoidanceMode::kBlocked);
    EXPECT_FALSE(moved) << "the robot was sent moving without a plan";
  }
  {
    AvoidanceStep step({}, split(), planning, reference);
    step.estimateJumped(0.0);
    bool moved = false;
    EXPECT_EQ(drive(step, reference, 0.0, 2.0, east, moved), AvoidanceMode::kGuard);
    EXPECT_EQ(drive(step, reference, 2.0, 2.0 + wait, west, moved), AvoidanceMode::kNewPlan);
    EXPECT_FALSE(moved);
  }
}

// The tracker turning on the spot beside a wall where the guard stops the turn (its tail check:
// the tail's corner would pass within 8 cm of the wall), something standing just ahead (no
// creep on either): not a hold (the tracker does not ask to drive on), but after a few seconds
// stopped a replan from where the robot stands, whose turn goes the way the guard does not stop.
// Before, nothing followed: the robot stood until the run's time limit.
TEST(AvoidanceStep, ATurnOnTheSpotTheGuardStopsLeadsToAReplanTurningTheOtherWay) {
  map::OccupancyGrid grid = open();
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) {
      const Eigen::Vector2d q = grid.cellCenter(c, r);
      if (q.x() > 4.5 && q.x() < 5.5 && q.y() < 4.56) grid.set(c, r, map::CellState::kOccupied);
    }
  }
  trajectory::Trajectory reference;  // west along y = 5 from x = 8 to 2
  for (int i = 0; i <= 120; ++i) {
    trajectory::Sample q;
    q.x = 8.0 - 0.05 * i;
    q.y = 5.0;
    q.theta = geometry::kPi;
    q.s = 0.05 * i;
    q.t = 0.1 * i;
    reference.push_back(q);
  }
  AvoidancePlanning planning;
  planning.waypoints = {{8.0, 5.0}, {2.0, 5.0}};
  planning.goal = {2.0, 5.0};
  planning.threaded = false;
  AvoidanceStep step({}, grid, planning, reference);
  geometry::Pose2 at{5.0, 4.985, 0.0};  // the tail 6.7 cm off the wall at its nearest
  double planned_at = -1.0, stood_since = -1.0;
  for (double t = 0.0; t < 8.0 && planned_at < 0.0; t += 0.1) {
    robot::RobotState state;
    state.stamp_s = t;
    state.odom = at;
    for (int i = 0; i < robot::kNumFrontSonars; ++i) {
      const bool front = i == 3 || i == 4;
      state.sonar[i] = {front ? 0.3 : robot::kSonarMaxRange, t};
    }
    control::TrackOutput track;
    track.command = {0.0, 1.2};  // counter-clockwise: the tail swings south, towards the wall
    track.ref_index = 60;
    track.ref = reference[60];
    const AvoidanceOutput& out = step.step(at, state, t, track);
    if (out.mode == AvoidanceMode::kNewPlan) {
      planned_at = t;
      break;
    }
    ASSERT_LE(out.command.v, 0.0) << t;
    if (out.command.omega == 0.0 && stood_since < 0.0) stood_since = t;
    at.theta += out.command.omega * 0.1;
  }
  ASSERT_GE(stood_since, 0.0) << "the guard never stopped the turn";
  ASSERT_GT(planned_at, stood_since + 2.5) << "no replan after the turn stood";
  EXPECT_LT(planned_at, stood_since + 4.0);
  EXPECT_EQ(step.replans(), 1u);
  const trajectory::Trajectory& plan = step.newPlan().reference;
  ASSERT_GT(plan.size(), 2u);
  EXPECT_LT(plan[1].theta - plan[0].theta, 0.0) << "the replan turns clockwise";
}

}  // namespace
}  // namespace p3dx::daemon
