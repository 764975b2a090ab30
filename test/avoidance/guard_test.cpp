// The guard step: the stop zone on real sonar readings, waiting then asking for a replan, bumps.

#include "p3dx/avoidance/guard.hpp"

#include <cmath>
#include <limits>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

namespace p3dx::avoidance {
namespace {

// A 20 x 10 m free map.
map::ConfigSpace openMap() {
  return map::ConfigSpace(
      map::OccupancyGrid(400, 200, 0.05, {0.0, 0.0, 0.0}, map::CellState::kFree), {});
}

// A free 20 x 10 m map at 0.05 m a cell with one wall: the cells whose centres lie inside
// x0 < x < x1, y0 < y < y1.
map::ConfigSpace mapWithWall(double x0, double x1, double y0, double y1) {
  map::OccupancyGrid g(400, 200, 0.05, {0.0, 0.0, 0.0}, map::CellState::kFree);
  for (int r = 0; r < g.height(); ++r) {
    for (int c = 0; c < g.width(); ++c) {
      const Eigen::Vector2d q = g.cellCenter(c, r);
      if (q.x() > x0 && q.x() < x1 && q.y() > y0 && q.y() < y1) {
        g.set(c, r, map::CellState::kOccupied);
      }
    }
  }
  return map::ConfigSpace(std::move(g), {});
}

// The robot at (5, 5) facing +x, every front sonar reading `range` now.
robot::RobotState stateAt(double now, double front_range) {
  robot::RobotState s;
  s.stamp_s = now;
  s.odom = {0.0, 0.0, 0.0};
  for (int i = 0; i < robot::kNumFrontSonars; ++i) {
    const bool front = i == 3 || i == 4;
    s.sonar[i] = {front ? front_range : robot::kSonarMaxRange, now};
  }
  return s;
}

const geometry::Pose2 kPose{5.0, 5.0, 0.0};

TEST(Guard, StopsForAReturnInsideTheStopZoneWaitsThenAsksForAReplan) {
  const map::ConfigSpace map = openMap();
  AvoidanceParams p;
  p.wait_timeout = 3.0;
  Guard guard(p, &map);
  // Something 0.25 m ahead of the front sonars (0.2 m of travel): inside the stop zone.
  GuardOutput out;
  double t = 0.0;
  for (; t < 2.0; t += 0.1) {
    out = guard.step(kPose, stateAt(t, 0.25), t, {0.3, 0.0});
    ASSERT_DOUBLE_EQ(out.command.v, 0.0) << t;
  }
  EXPECT_EQ(out.mode, GuardMode::kWaiting);
  for (; t < 3.2; t += 0.1) out = guard.step(kPose, stateAt(t, 0.25), t, {0.3, 0.0});
  EXPECT_EQ(out.mode, GuardMode::kReplanDue);
  EXPECT_NEAR(guard.waitedSeconds(), 3.1, 0.15);
  // The unexplained echo is in the local layer.
  EXPECT_TRUE(guard.layer().occupied({5.0 + 0.166 + 0.25, 5.0}, t));
  // The way clears: the command passes again.
  t += 0.1;
  out = guard.step(kPose, stateAt(t, robot::kSonarMaxRange), t, {0.3, 0.0});
  EXPECT_EQ(out.mode, GuardMode::kClear);
  EXPECT_DOUBLE_EQ(out.command.v, 0.3);
}

TEST(Guard, StaleReturnsDoNotStopTheRobot) {
  AvoidanceParams p;
  Guard guard(p, nullptr);
  guard.step(kPose, stateAt(0.0, 0.35), 0.0, {0.3, 0.0});
  const GuardOutput out = guard.step(kPose, stateAt(0.0, 0.35), 1.0, {0.3, 0.0});
  EXPECT_DOUBLE_EQ(out.command.v, 0.3);
}

TEST(Guard, ABumpBacksOffWhenTheRearIsClearThenGoesOnAndRepeatedBumpsAreAFault) {
  const map::ConfigSpace map = openMap();
  AvoidanceParams p;
  p.max_bumps = 2;
  Guard guard(p, &map);
  robot::RobotState s = stateAt(0.0, robot::kSonarMaxRange);
  s.bumped = s.bump_front = true;
  GuardOutput out = guard.step(kPose, s, 0.0, {0.3, 0.0});
  EXPECT_TRUE(out.bumped);
  EXPECT_EQ(out.mode, GuardMode::kBackingOff);
  EXPECT_LT(out.command.v, 0.0);
  EXPECT_EQ(guard.bumps(), 1u);
  // Backing off (odometry moving back), then a pause, then the tracker's command again.
  double t = 0.0, x = 0.0;
  s.bumped = s.bump_front = false;
  while (out.mode == GuardMode::kBackingOff && t < 10.0) {
    t += 0.1;
    x += 0.1 * out.command.v;
    s = stateAt(t, robot::kSonarMaxRange);
    s.odom = {x, 0.0, 0.0};
    out = guard.step(kPose, s, t, {0.3, 0.0});
  }
  EXPECT_NEAR(x, -p.backoff_distance, 0.02);
  EXPECT_DOUBLE_EQ(out.command.v, 0.3);
  // The place is marked.
  EXPECT_TRUE(guard.layer().occupied({5.0 + 0.26, 5.0}, t));
  // A second bump at the same place ends it.
  s.bumped = s.bump_front = true;
  out = guard.step(kPose, s, t + 0.1, {0.3, 0.0});
  EXPECT_EQ(out.mode, GuardMode::kBumpFault);
  EXPECT_DOUBLE_EQ(out.command.v, 0.0);
}

// Something walking into the robot's tail: it moves forward, straight, away from it (a turn would
// swing the tail on into it), unless a return ahead is in the way.
TEST(Guard, ARearBumpMovesForwardStraightWhenTheFrontIsClear) {
  const map::ConfigSpace map = openMap();
  Guard guard({}, &map);
  robot::RobotState s = stateAt(0.0, robot::kSonarMaxRange);
  s.bumped = s.bump_rear = true;
  GuardOutput out = guard.step(kPose, s, 0.0, {0.3, 0.4});
  EXPECT_EQ(out.mode, GuardMode::kBackingOff);
  EXPECT_GT(out.command.v, 0.0);
  EXPECT_DOUBLE_EQ(out.command.omega, 0.0);
  double t = 0.0, x = 0.0;
  while (out.mode == GuardMode::kBackingOff && t < 10.0) {
    t += 0.1;
    x += 0.1 * out.command.v;
    EXPECT_DOUBLE_EQ(out.command.omega, 0.0);
    s = stateAt(t, robot::kSonarMaxRange);
    s.bumped = s.bump_rear = t < 0.5;  // still pressed for a while
    s.odom = {x, 0.0, 0.0};
    out = guard.step(kPose, s, t, {0.3, 0.4});
  }
  EXPECT_NEAR(x, AvoidanceParams{}.backoff_distance, 0.02);
  EXPECT_DOUBLE_EQ(out.command.v, 0.3);
  // A return 0.35 m ahead of the front sonars: no going forward, a pause instead.
  Guard blocked({}, &map);
  s = stateAt(0.0, 0.35);
  s.bumped = s.bump_rear = true;
  out = blocked.step(kPose, s, 0.0, {0.3, 0.0});
  EXPECT_EQ(out.mode, GuardMode::kBackingOff);
  EXPECT_DOUBLE_EQ(out.command.v, 0.0);
}

// Stopped by a return the map does not explain while still faster than the slowdown lets the
// robot be there (someone stepped into the path from beside it): the stop asks for stop_decel,
// straight, until the robot is down to v_creep; a wall of the map in the same place, or the
// robot at a detour's speed, is stopped for at the robot's own deceleration.
TEST(Guard, AStopAtSpeedForAnUnmappedReturnBrakesHardAndStraight) {
  const map::ConfigSpace open = openMap();
  AvoidanceParams p;
  robot::RobotState s = stateAt(0.0, 0.25);  // 0.2 m of travel: a stop
  s.v = 0.3;
  Guard guard(p, &open);
  GuardOutput out = guard.step(kPose, s, 0.0, {0.3, 0.5});
  EXPECT_EQ(out.monitor, control::MonitorState::kStop);
  EXPECT_TRUE(out.hard_stop);
  EXPECT_DOUBLE_EQ(out.command.v, 0.0);
  EXPECT_DOUBLE_EQ(out.command.omega, 0.0);
  EXPECT_DOUBLE_EQ(out.command.decel, p.stop_decel);
  s = stateAt(0.1, 0.25);
  s.v = 0.2;  // braking: held
  out = guard.step(kPose, s, 0.1, {0.3, 0.5});
  EXPECT_DOUBLE_EQ(out.command.decel, p.stop_decel);
  s = stateAt(0.2, 0.25);
  s.v = 0.03;  // down to v_creep: the robot's own again, the turn checked as ever
  out = guard.step(kPose, s, 0.2, {0.3, 0.5});
  EXPECT_FALSE(out.hard_stop);
  EXPECT_DOUBLE_EQ(out.command.decel, 0.0);

  // A first stop at speed v of a fresh guard for the same return ahead: at the robot's own
  // deceleration, not stop_decel.
  const auto expectOwnStop = [](Guard& fresh, double v) {
    robot::RobotState at = stateAt(0.0, 0.25);
    at.v = v;
    const GuardOutput stop = fresh.step(kPose, at, 0.0, {0.3, 0.0});
    EXPECT_EQ(stop.monitor, control::MonitorState::kStop) << v;
    EXPECT_FALSE(stop.hard_stop) << v;
    EXPECT_DOUBLE_EQ(stop.command.decel, 0.0) << v;
  };
  // At a detour's 0.15 m/s its own deceleration stops the robot within 4 cm: no harder.
  Guard slow(p, &open);
  expectOwnStop(slow, 0.15);
  // A wall of the map where the echo is (x 5.4-5.5): the reference passes it on purpose.
  const map::ConfigSpace walled = mapWithWall(5.4, 5.5, -1.0, 11.0);
  Guard mapped(p, &walled);
  expectOwnStop(mapped, 0.3);
  // stop_decel at the robot's own (or 0): never harder.
  p.stop_decel = 0.0;
  Guard off(p, &open);
  expectOwnStop(off, 0.3);
}

// Slowed for a return the map does not explain faster than the robot's own deceleration can
// shed before stop_distance of it (someone coming in from beside the path, the corridor test's
// crosser): the slowdown asks for stop_decel and keeps its arc; for a wall of the map, at a
// detour's speed, or with the return far enough ahead, the robot's own deceleration.
TEST(Guard, ASlowdownItsOwnBrakingCannotMeetBrakesHardForAnUnmappedReturn) {
  const map::ConfigSpace open = openMap();
  const AvoidanceParams p;
  // The first step of a fresh guard, every front sonar reading `range`, the robot at v.
  const auto firstStep = [&](const map::ConfigSpace& map, double range, double v,
                             const robot::VelocityCommand& desired) {
    robot::RobotState at = stateAt(0.0, range);
    at.v = v;
    Guard fresh(p, &map);
    return fresh.step(kPose, at, 0.0, desired);
  };
  // 0.4 m ahead of the front sonars: about 0.35 m of travel, 0.1 m beyond stop_distance; from
  // 0.3 m/s the robot's 0.3 m/s^2 takes 0.14 m to come down to the slowdown's 0.07 m/s.
  GuardOutput out = firstStep(open, 0.4, 0.3, {0.3, 0.1});
  EXPECT_EQ(out.monitor, control::MonitorState::kSlow);
  EXPECT_TRUE(out.hard_stop);
  EXPECT_GT(out.command.v, 0.0);
  EXPECT_LT(out.command.v, 0.1);
  EXPECT_NEAR(out.command.omega / out.command.v, 0.1 / 0.3, 1e-9);  // the same arc
  EXPECT_DOUBLE_EQ(out.command.decel, p.stop_decel);
  // The tracker asking for as little itself (its sonar reactions): the same.
  EXPECT_DOUBLE_EQ(firstStep(open, 0.4, 0.3, {0.05, 0.0}).command.decel, p.stop_decel);

  // 0.55 m of travel: its own braking is in time; a detour's speed: 3 cm of its own braking;
  // a wall of the map where the echo is: slowed for on time.
  const map::ConfigSpace walled = mapWithWall(5.5, 5.6, -1.0, 11.0);
  for (const auto& [map, range, v] :
       {std::tuple{&open, 0.6, 0.3}, std::tuple{&open, 0.4, 0.15}, std::tuple{&walled, 0.4, 0.3}}) {
    const GuardOutput o = firstStep(*map, range, v, {0.3, 0.0});
    EXPECT_FALSE(o.hard_stop) << range << " " << v;
    EXPECT_DOUBLE_EQ(o.command.decel, 0.0) << range << " " << v;
  }
}

// The end of a wall beside the robot's tail (x 4.0-4.9, y 5.35-5.6; the robot at (5, 5) facing
// +x, its rear-left corner at (4.7, 5.21)): turning clockwise on the spot swings that corner into
// it, where no front sonar looks. The turn is dropped for a creep straight on; the other way
// round, or far from the wall, it is kept.
TEST(Guard, ATurnThatSwingsTheTailIntoAWallIsDroppedForACreepStraightOn) {
  const map::ConfigSpace map = mapWithWall(4.0, 4.9, 5.35, 5.6);
  const AvoidanceParams p;
  const robot::RobotState s = stateAt(0.0, robot::kSonarMaxRange);
  Guard guard(p, &map);
  GuardOutput out = guard.step(kPose, s, 0.0, {0.0, -1.2});
  EXPECT_TRUE(out.tail_blocked);
  EXPECT_DOUBLE_EQ(out.command.omega, 0.0);
  EXPECT_DOUBLE_EQ(out.command.v, p.monitor.v_creep);
  // A tight arc the same way too.
  out = guard.step(kPose, s, 0.1, {0.1, -1.2});
  EXPECT_TRUE(out.tail_blocked);
  EXPECT_DOUBLE_EQ(out.command.omega, 0.0);
  // The other way, the tail swings away from the wall.
  out = guard.step(kPose, s, 0.2, {0.0, 1.2});
  EXPECT_FALSE(out.tail_blocked);
  EXPECT_DOUBLE_EQ(out.command.omega, 1.2);
  // A metre on, the wall is out of reach.
  out = guard.step({6.0, 5.0, 0.0}, s, 0.3, {0.0, -1.2});
  EXPECT_FALSE(out.tail_blocked);
  EXPECT_DOUBLE_EQ(out.command.omega, -1.2);
  // With a return just ahead, no creep either: a stop.
  Guard blocked(p, &map);
  out = blocked.step(kPose, stateAt(0.0, 0.3), 0.0, {0.0, -1.2});
  EXPECT_TRUE(out.tail_blocked);
  EXPECT_DOUBLE_EQ(out.command.v, 0.0);
  EXPECT_DOUBLE_EQ(out.command.omega, 0.0);
}

// bench seed 37 (docs/safety.md): the robot 0.27 m from a bench's corner that only the layer
// holds (the returns lie on the face beyond the corner's reach). Counter-clockwise the nose's
// left corner (0.30 m from the axle) meets it 0.9 rad on, clockwise the tail's (0.37 m) 0.4 rad
// on: a turn on the spot either way is dropped (a stop: the cell is too close beside the body
// for a creep straight on); a metre on both are free. turnStopped, given the cells, knows it
// before the turn starts; without them (main 05d0d5a) neither way was stopped.
TEST(Guard, ATurnOnTheSpotThatSweepsTheLayersCellsIsDropped) {
  const map::ConfigSpace map = openMap();
  const AvoidanceParams p;
  const geometry::Pose2 at{6.011, 5.472, 1.223};
  const std::vector<Eigen::Vector2d> bench = {{5.15, 5.45}, {5.25, 5.45}, {5.55, 5.45},
                                              {5.65, 5.45}, {5.75, 5.45}, {5.65, 5.55},
                                              {5.75, 5.65}, {5.75, 5.95}};
  robot::RobotState s = stateAt(0.0, robot::kSonarMaxRange);
  s.odom = at;
  for (const double w : {1.2, -1.2}) {
    Guard guard(p, &map);
    guard.step(at, s, 0.0, {});  // the layer's grid round the robot
    for (const Eigen::Vector2d& q : bench) guard.layer().markStatic(q, 0.0);
    // At the turn's start the lookahead (0.6 rad) does not reach the contact counter-clockwise:
    // 0.6 rad on it does.
    const geometry::Pose2 on{at.x, at.y, at.theta + (w > 0.0 ? 0.6 : 0.0)};
    s.odom = on;
    const GuardOutput out = guard.step(on, s, 0.1, {0.0, w});
    EXPECT_TRUE(out.tail_blocked) << w;
    EXPECT_DOUBLE_EQ(out.command.omega, 0.0) << w;
    // No creep on either: the corner's cell lies within the stop zone's side margin.
    EXPECT_DOUBLE_EQ(out.command.v, 0.0) << w;
    EXPECT_EQ(out.monitor, control::MonitorState::kStop) << w;
    const geometry::Pose2 away{at.x + 1.0, at.y, at.theta};
    s.odom = away;
    EXPECT_DOUBLE_EQ(guard.step(away, s, 0.2, {0.0, w}).command.omega, w) << w;
  }
  for (const double turn : {1.9, 1.9 - 2.0 * geometry::kPi}) {
    EXPECT_TRUE(turnStopped(p.monitor, &map, {}, at, turn, 1.2, bench)) << turn;
    EXPECT_FALSE(turnStopped(p.monitor, &map, {}, at, turn, 1.2)) << turn;
  }
}

// The slowdown beside what the layer holds (someone standing beside the way who may step in):
// a cell ahead of the nose within beside_width of the swept path slows a forward command as the
// stop zone slows for a return in its path, to beside_speed at the least. Beside the body (the
// nose past it), farther out, beyond beside_ahead, reversing, turning on the spot or with the
// slowdown off it does not; nor when the stop zone stops for something in the path before the
// nose comes abreast of it. On an arc the arc's own swept path counts.
TEST(Guard, BesideSpeedLimitSlowsForACellBesideTheWayAhead) {
  const AvoidanceParams p;
  const double half = 0.5 * p.monitor.footprint.width + p.monitor.side_margin;
  const double front = p.monitor.footprint.front;
  const double stop = p.monitor.stop_distance;
  const double inf = std::numeric_limits<double>::infinity();
  const auto limit = [&](const Eigen::Vector2d& q, const robot::VelocityCommand& cmd,
                         const AvoidanceParams& params = AvoidanceParams{},
                         double zone_travel = std::numeric_limits<double>::infinity()) {
    return besideSpeedLimit(&q, 1, cmd, params, zone_travel);
  };
  const robot::VelocityCommand ahead{0.3, 0.0};
  // 0.4 m of travel ahead, just beyond the swept path's side either way and at beside_width.
  for (const double y : {half + 0.05, -(half + 0.05), -(half + p.beside_width - 0.02)}) {
    EXPECT_DOUBLE_EQ(limit({front + 0.4, y}, ahead), p.beside_speed) << y;
  }
  // 0.9 m: as the stop zone's slowdown.
  EXPECT_NEAR(limit({front + 0.9, half + 0.1}, ahead), (0.9 - stop) / p.beside_time, 1e-9);
  AvoidanceParams flat = p;
  flat.beside_time = 0.0;
  EXPECT_DOUBLE_EQ(limit({front + 0.9, half + 0.1}, ahead, flat), p.beside_speed);
  EXPECT_EQ(limit({front + 0.4, half + p.beside_width + 0.05}, ahead), inf);
  EXPECT_EQ(limit({front + p.beside_ahead + 0.05, half + 0.1}, ahead), inf);
  EXPECT_EQ(limit({front - 0.05, half + 0.1}, ahead), inf);  // beside the body
  EXPECT_EQ(limit({front + 0.4, half + 0.1}, {-0.3, 0.0}), inf);
  EXPECT_EQ(limit({front + 0.4, half + 0.1}, {0.0, 0.5}), inf);
  AvoidanceParams off = p;
  off.beside_speed = 0.0;
  EXPECT_EQ(limit({front + 0.4, half + 0.1}, ahead, off), inf);
  // In the path: the stop zone's. A return in the path 0.6 m on stops the robot before the nose
  // is abreast of the cell 0.4 m on; 0.8 m on it does not.
  EXPECT_EQ(limit({front + 0.4, 0.0}, ahead), inf);
  EXPECT_EQ(limit({front + 0.4, half + 0.1}, ahead, p, 0.6), inf);
  EXPECT_DOUBLE_EQ(limit({front + 0.4, half + 0.1}, ahead, p, 0.8), p.beside_speed);
  // 0.6 m ahead and 1 m to the left: out of reach straight on and on a right arc of 2 m radius,
  // in reach about 1 m along a left one.
  const Eigen::Vector2d left{front + 0.6, 1.0};
  EXPECT_EQ(limit(left, ahead), inf);
  EXPECT_EQ(limit(left, {0.3, -0.15}), inf);
  const double on_arc = limit(left, {0.3, 0.15});
  EXPECT_GE(on_arc, p.beside_speed);
  EXPECT_LT(on_arc, (p.beside_ahead - stop) / p.beside_time);
}

// In the guard: a cell the layer holds beside the way ahead slows the tracker's command to
// beside_speed on the same arc (the echo is not in the stop zone's path, which lets it go);
// passed, it does not.
TEST(Guard, ACellBesideTheWayAheadSlowsTheCommandOnItsArc) {
  const map::ConfigSpace map = openMap();
  const AvoidanceParams p;
  Guard guard(p, &map);
  // The readings of t = 0 only (no echo): later steps get no new ones, which would clear the
  // cell (the layer's free space seen).
  const robot::RobotState s = stateAt(0.0, robot::kSonarMaxRange);
  guard.step(kPose, s, 0.0, {});  // the layer's grid round the robot
  // Someone standing 0.35 m ahead of the nose, 0.45 m to the right of the axis.
  const Eigen::Vector2d person{kPose.x + 0.55, kPose.y - 0.45};
  guard.layer().markStatic(person, 0.0);
  GuardOutput out = guard.step(kPose, s, 0.1, {0.3, 0.06});
  EXPECT_TRUE(out.beside_slow);
  EXPECT_EQ(out.monitor, control::MonitorState::kSlow);
  EXPECT_NEAR(out.command.v, p.beside_speed, 1e-12);
  EXPECT_NEAR(out.command.omega, 0.06 * p.beside_speed / 0.3, 1e-12);
  // Already slower: unchanged.
  out = guard.step(kPose, s, 0.2, {0.1, 0.0});
  EXPECT_FALSE(out.beside_slow);
  EXPECT_DOUBLE_EQ(out.command.v, 0.1);
  // The nose past them: full speed.
  const geometry::Pose2 past{kPose.x + 0.5, kPose.y, 0.0};
  out = guard.step(past, s, 0.3, {0.3, 0.0});
  EXPECT_FALSE(out.beside_slow);
  EXPECT_DOUBLE_EQ(out.command.v, 0.3);
  // Off: full speed.
  AvoidanceParams off = p;
  off.beside_speed = 0.0;
  Guard plain(off, &map);
  plain.step(kPose, s, 0.0, {});
  plain.layer().markStatic(person, 0.0);
  EXPECT_DOUBLE_EQ(plain.step(kPose, s, 0.1, {0.3, 0.0}).command.v, 0.3);
}

// Moving away from a bump that gets nowhere (something the robot does not see holds it) is
// given up after its time plus a second: the pause, then the tracker's command again.
TEST(Guard, MovingAwayFromABumpThatGetsNowhereIsGivenUp) {
  const map::ConfigSpace map = openMap();
  AvoidanceParams p;
  Guard guard(p, &map);
  robot::RobotState s = stateAt(0.0, robot::kSonarMaxRange);
  s.bumped = s.bump_rear = true;
  GuardOutput out = guard.step(kPose, s, 0.0, {0.3, 0.0});
  EXPECT_EQ(out.mode, GuardMode::kBackingOff);
  EXPECT_GT(out.command.v, 0.0);
  double t = 0.0;
  while (out.mode == GuardMode::kBackingOff && t < 10.0) {
    t += 0.1;
    s = stateAt(t, robot::kSonarMaxRange);  // the odometry never moves
    out = guard.step(kPose, s, t, {0.3, 0.0});
  }
  const double limit = p.backoff_distance / p.backoff_speed + 1.0 + 1.0;  // and the pause
  EXPECT_NEAR(t, limit, 0.15);
  EXPECT_DOUBLE_EQ(out.command.v, 0.3);
}

TEST(Guard, NoBackingOffIntoAWallBehind) {
  // A wall 0.2 m behind the rear edge.
  map::OccupancyGrid g(400, 200, 0.05, {0.0, 0.0, 0.0}, map::CellState::kFree);
  for (int r = 0; r < g.height(); ++r) {
    for (int c = 0; c < 90; ++c) g.set(c, r, map::CellState::kOccupied);  // x < 4.5
  }
  const map::ConfigSpace map(std::move(g), {});
  Guard guard({}, &map);
  robot::RobotState s = stateAt(0.0, robot::kSonarMaxRange);
  s.bumped = s.bump_front = true;
  const GuardOutput out = guard.step({4.8, 5.0, 0.0}, s, 0.0, {0.3, 0.0});
  EXPECT_EQ(out.mode, GuardMode::kBackingOff);  // stopped, pausing
  EXPECT_DOUBLE_EQ(out.command.v, 0.0);
}

// turnStopped is what Guard::step does to a turn on the spot under way: turned cycle by cycle
// (the tracker's pivot: omega at most 1.2 rad/s, slowing to end on the heading), a turn the
// guard stops somewhere (its tail check beside a wall, its stop zone on a return) is one
// turnStopped tells before it starts.
TEST(Guard, ATurnTheGuardStopsUnderWayIsKnownBeforeItStarts) {
  const map::ConfigSpace map = mapWithWall(4.0, 6.0, 5.4, 5.6);
  AvoidanceParams p;
  p.sonar_max_age = 1e3;  // one reading, kept: the return stands still while the robot turns
  const double dt = 0.1;
  int stopped_both = 0, free_both = 0;
  for (const double range : {robot::kSonarMaxRange, 0.45, 0.6}) {
    for (const double y : {4.95, 5.0, 5.05}) {
      for (const double theta : {-1.0, 0.0, 0.5}) {
        for (const double turn : {-3.0, -1.5, 1.5, 3.0}) {
          const geometry::Pose2 start{5.0, y, theta};
          Guard guard(p, &map);
          robot::RobotState s = stateAt(0.0, range);
          s.odom = start;
          std::vector<Eigen::Vector2d> points;
          guard.step(start, s, 0.0, {});
          guard.recentReturns(start, points);
          double done = 0.0, t = 0.0;
          bool stopped = false;
          while (std::abs(turn - done) > 0.02 && t < 30.0) {
            const double w = std::copysign(
                std::min(1.2, std::abs(turn - done) / p.monitor.turn_lookahead), turn);
            geometry::Pose2 pose = start;
            pose.theta += done;
            s.odom = pose;
            t += dt;
            const GuardOutput out = guard.step(pose, s, t, {0.0, w});
            if (out.command.omega == 0.0) {
              stopped = true;
              break;
            }
            done += w * dt;
          }
          const bool known = turnStopped(p.monitor, &map, points, start, turn, 1.2);
          EXPECT_TRUE(known || !stopped) << y << " " << theta << " " << turn << " " << range;
          stopped_both += stopped && known ? 1 : 0;
          free_both += !stopped && !known ? 1 : 0;
        }
      }
    }
  }
  // Both kinds are met, and it is not simply every turn refused.
  EXPECT_GT(stopped_both, 10);
  EXPECT_GT(free_both, 10);
}

// Backing off when asked (to turn from farther back): straight back the distance asked at
// backoff_speed, then the tracker's command at once (no pause); a rear bump ends it.
TEST(Guard, BackingOffWhenAskedGoesStraightBackTheDistanceThenOn) {
  const map::ConfigSpace map = openMap();
  AvoidanceParams p;
  Guard guard(p, &map);
  robot::RobotState s = stateAt(0.0, robot::kSonarMaxRange);
  guard.backOff(0.3);
  EXPECT_TRUE(guard.backingOff());
  double t = 0.0, x = 0.0;
  GuardOutput out = guard.step(kPose, s, t, {0.3, 0.0});
  int cycles = 0;
  while (out.mode == GuardMode::kBackingOff && t < 10.0) {
    EXPECT_DOUBLE_EQ(out.command.v, -p.backoff_speed);
    EXPECT_DOUBLE_EQ(out.command.omega, 0.0);
    ++cycles;
    t += 0.1;
    x += 0.1 * out.command.v;
    s = stateAt(t, robot::kSonarMaxRange);
    s.odom = {x, 0.0, 0.0};
    out = guard.step({kPose.x + x, kPose.y, 0.0}, s, t, {0.3, 0.0});
  }
  EXPECT_NEAR(x, -0.3, 0.011);
  EXPECT_FALSE(guard.backingOff());
  EXPECT_EQ(out.mode, GuardMode::kClear);
  EXPECT_DOUBLE_EQ(out.command.v, 0.3);
  EXPECT_EQ(guard.bumps(), 0u);
  // A rear bump ends it where it is, and is handled as a bump: counted, then forward.
  Guard bumped(p, &map);
  bumped.backOff(0.3);
  s = stateAt(0.0, robot::kSonarMaxRange);
  out = bumped.step(kPose, s, 0.0, {0.3, 0.0});
  EXPECT_LT(out.command.v, 0.0);
  s = stateAt(0.1, robot::kSonarMaxRange);
  s.bumped = s.bump_rear = true;
  out = bumped.step(kPose, s, 0.1, {0.3, 0.0});
  EXPECT_DOUBLE_EQ(out.command.v, 0.0);
  s.stamp_s = 0.2;
  out = bumped.step(kPose, s, 0.2, {0.3, 0.0});
  EXPECT_TRUE(out.bumped);
  EXPECT_EQ(bumped.bumps(), 1u);
  EXPECT_GT(out.command.v, 0.0);
}

}  // namespace
}  // namespace p3dx::avoidance
