// Replanning on the fifth floor: the north corridor closed by a box -> the other way round.

#include "p3dx/avoidance/replanner.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "p3dx/avoidance/guard.hpp"
#include "p3dx/map/occupancy_grid.hpp"

namespace p3dx::avoidance {
namespace {

mission::MissionOptions options() {
  mission::MissionOptions o;
  o.min_cell_px = 1;
  return o;
}

// The box of the closed-corridor scenario: 0.4 m deep across the whole north corridor at x = 20,
// as the local layer's cells would hold it (its east face, every 0.1 m).
std::vector<Eigen::Vector2d> boxFace() {
  std::vector<Eigen::Vector2d> pts;
  for (double y = 18.6; y <= 20.41; y += 0.1) pts.emplace_back(20.2, y);
  return pts;
}

// The robot heading west, stopped before the box; the mission's next two waypoints beyond it.
ReplanRequest westPastTheBox() {
  ReplanRequest req;
  req.start = {21.2, 19.5, geometry::kPi};
  req.waypoints = {{5.5, 19.5}, {5.5, 12.5}};
  req.obstacles = boxFace();
  return req;
}

map::ConfigSpaceParams tenCentimetres() {
  map::ConfigSpaceParams cs;
  cs.margin = 0.1;
  return cs;
}

TEST(Replanner, AClosedNorthCorridorSendsTheRobotTheOtherWayRound) {
  Replanner replanner(map::loadMap("maps/fifth_floor.yaml"), tenCentimetres(), options());
  ReplanRequest req;
  req.start = {21.2, 19.5, geometry::kPi};  // heading west, stopped before the box
  req.waypoints = {{20.0, 19.5}, {5.5, 19.5}, {5.5, 12.5}, {5.5, 5.5},
                   {10.5, 5.5},  {10.5, 7.2}, {10.5, 9.5}};
  req.obstacles = boxFace();
  const ReplanResult r = replanner.plan(req);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.dropped, 1u);  // (20, 19.5) lies in the box
  // The way round: back east along the north corridor and down the east corridor; never past
  // the box.
  bool east_corridor = false;
  for (const auto& s : r.reference) {
    east_corridor = east_corridor || (s.x > 33.5 && s.y > 8.0 && s.y < 17.0);
    for (const auto& p : req.obstacles) {
      ASSERT_GT(std::hypot(s.x - p.x(), s.y - p.y()), 0.3) << "through the box at t = " << s.t;
    }
  }
  EXPECT_TRUE(east_corridor);
  // It starts with a turn on the spot from west to east.
  EXPECT_NEAR(r.reference.front().theta, geometry::kPi, 1e-9);
  EXPECT_NEAR(r.reference.front().x, 21.2, 1e-9);
  const auto& goal = r.reference.back();
  EXPECT_NEAR(goal.x, 10.5, 0.05);
  EXPECT_NEAR(goal.y, 9.5, 0.05);
  // The box stays in the map for the next replan.
  int c, row;
  ASSERT_TRUE(replanner.grid().worldToCell({20.2, 19.5}, c, row));
  EXPECT_EQ(replanner.grid().at(c, row), map::CellState::kOccupied);
}

// A detour's obstacles count for that plan only; kept obstacles are forgotten after memory_s.
TEST(Replanner, DetourObstaclesAreNotKeptAndKeptOnesExpire) {
  Replanner replanner(map::loadMap("maps/fifth_floor.yaml"), tenCentimetres(), options(), 60.0);
  ReplanRequest req = westPastTheBox();
  int c, row;
  ASSERT_TRUE(replanner.grid().worldToCell({20.2, 19.5}, c, row));
  req.keep_obstacles = false;
  const ReplanResult detour = replanner.plan(req);
  ASSERT_TRUE(detour.ok) << detour.error;
  for (const auto& smp : detour.reference) {
    ASSERT_FALSE(smp.y > 18.5 && smp.x > 19.7 && smp.x < 20.3) << "through the box at " << smp.t;
  }
  EXPECT_EQ(replanner.grid().at(c, row), map::CellState::kFree) << "a detour's obstacle kept";
  req.keep_obstacles = true;
  req.stamp_s = 100.0;
  ASSERT_TRUE(replanner.plan(req).ok);
  EXPECT_EQ(replanner.grid().at(c, row), map::CellState::kOccupied);
  // 70 s later, nothing in the way: the north corridor is open again (the plan goes west).
  ReplanRequest later = req;
  later.obstacles.clear();
  later.stamp_s = 170.0;
  const ReplanResult r = replanner.plan(later);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(replanner.grid().at(c, row), map::CellState::kFree);
  for (const auto& smp : r.reference) ASSERT_LT(smp.x, 21.5) << "went east at t = " << smp.t;
}

// A replan the robot does not take (its first turn stopped both ways: it moves first and plans
// again, docs/safety.md) is undone: what it kept leaves the map, what earlier plans kept stays.
TEST(Replanner, AReplanNotTakenIsUnkept) {
  Replanner replanner(map::loadMap("maps/fifth_floor.yaml"), tenCentimetres(), options(), 0.0);
  ReplanRequest req = westPastTheBox();
  req.stamp_s = 100.0;
  ASSERT_TRUE(replanner.plan(req).ok);
  int c, row, c2, row2;
  ASSERT_TRUE(replanner.grid().worldToCell({20.2, 19.5}, c, row));
  ASSERT_TRUE(replanner.grid().worldToCell({30.0, 19.5}, c2, row2));
  ReplanRequest next = req;
  next.start = {31.5, 19.5, geometry::kPi};
  next.obstacles = {{30.0, 19.5}};
  next.stamp_s = 110.0;
  replanner.plan(next);
  EXPECT_EQ(replanner.grid().at(c2, row2), map::CellState::kOccupied);
  replanner.unkeep(110.0);
  EXPECT_EQ(replanner.grid().at(c2, row2), map::CellState::kFree);
  EXPECT_EQ(replanner.grid().at(c, row), map::CellState::kOccupied) << "the box forgotten too";
}

// After a relocalization the obstacles kept so far stand where the old belief put them (kidnap
// seed 12, docs/localization.md "Known gaps"): kept across the south corridor at x = 18 and the
// north corridor at x = 31.3, they leave no way from (28.1, 19.5) to the east corridor's south
// end; a request that forgets them plans, and they are gone from the map.
TEST(Replanner, ARequestThatForgetsTheKeptObstaclesPlansThroughWhereTheyWere) {
  Replanner replanner(map::loadMap("maps/fifth_floor.yaml"), tenCentimetres(), options(), 120.0);
  ReplanRequest old;
  old.start = {15.0, 5.5, 0.0};
  old.waypoints = {{5.5, 5.5}};
  for (double y = 4.6; y <= 6.41; y += 0.1) old.obstacles.emplace_back(18.0, y);
  for (double y = 18.6; y <= 20.41; y += 0.1) old.obstacles.emplace_back(31.3, y);
  old.stamp_s = 94.0;
  ASSERT_TRUE(replanner.plan(old).ok);
  ReplanRequest req;
  req.start = {28.1, 19.5, 0.0};
  req.waypoints = {{34.5, 5.5}, {10.5, 5.5}};
  req.stamp_s = 100.0;
  const ReplanResult shut = replanner.plan(req);
  EXPECT_FALSE(shut.ok) << "the kept obstacles should shut both ways round";
  req.forget_kept = true;
  const ReplanResult r = replanner.plan(req);
  ASSERT_TRUE(r.ok) << r.error;
  int c, row;
  ASSERT_TRUE(replanner.grid().worldToCell({18.0, 5.5}, c, row));
  EXPECT_EQ(replanner.grid().at(c, row), map::CellState::kFree);
  ASSERT_TRUE(replanner.grid().worldToCell({31.3, 19.5}, c, row));
  EXPECT_EQ(replanner.grid().at(c, row), map::CellState::kFree);
}

TEST(Replanner, NoWayAtAllIsAnErrorNamingThePlace) {
  Replanner replanner(map::loadMap("maps/fifth_floor.yaml"), {}, options());
  ReplanRequest req;
  req.start = {10.5, 9.0, -geometry::kPi / 2};  // in the lab
  req.waypoints = {{10.5, 5.5}, {20.0, 5.5}};
  // The lab door shut.
  for (double x = 10.0; x <= 11.01; x += 0.1) req.obstacles.emplace_back(x, 6.5);
  const ReplanResult r = replanner.plan(req);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("(10.50, 9.00)"), std::string::npos) << r.error;
}

TEST(Replanner, WaypointSamplesFollowTheReference) {
  trajectory::Trajectory ref;
  for (int i = 0; i <= 20; ++i) {
    trajectory::Sample s;
    s.x = i < 10 ? 0.1 * i : 1.0;
    s.y = i < 10 ? 0.0 : 0.1 * (i - 10);
    ref.push_back(s);
  }
  const auto idx = waypointSamples(ref, {{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}});
  ASSERT_EQ(idx.size(), 3u);
  EXPECT_EQ(idx[0], 0u);
  EXPECT_EQ(idx[1], 10u);
  EXPECT_EQ(idx[2], 20u);
}

TEST(Replanner, PrependTurnAddsATurnOnTheSpot) {
  trajectory::Trajectory ref(3);
  for (int i = 0; i < 3; ++i) {
    ref[i].x = 0.1 * i;
    ref[i].t = 0.1 * i;
    ref[i].s = 0.1 * i;
  }
  prependTurn(ref, geometry::kPi / 2, 0.8, 0.1);
  ASSERT_GT(ref.size(), 3u);
  EXPECT_NEAR(ref.front().theta, geometry::kPi / 2, 1e-12);
  EXPECT_LT(ref.front().omega, 0.0);  // to heading 0: clockwise
  for (std::size_t i = 1; i < ref.size(); ++i) EXPECT_GT(ref[i].t, ref[i - 1].t);
  EXPECT_NEAR(ref.back().x, 0.2, 1e-12);
}

// Stopped beside the south wall of the north corridor, at an office door's east jamb, heading
// east-north-east (where a detour round a bench left the robot), and planned west: turning the
// shorter way (counter-clockwise, through north) swings the tail's corner 0.37 m behind the
// axle into the jamb; clockwise the nose passes the wall with room, so the turn goes that way.
TEST(Replanner, AReplanTurnsTheWayThatKeepsTheTailOffTheWall) {
  map::ConfigSpaceParams cs;
  cs.margin = 0.0;
  Replanner replanner(map::loadMap("maps/fifth_floor.yaml"), cs, options());
  ReplanRequest req;
  req.start = {25.71, 18.94, 0.33};
  req.waypoints = {{20.0, 19.5}, {5.5, 19.5}};
  const ReplanResult r = replanner.plan(req);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_GT(r.reference.size(), 2u);
  EXPECT_LT(r.reference.front().omega, 0.0) << "clockwise, the longer way";
  const map::ConfigSpace cspace(map::loadMap("maps/fifth_floor.yaml"), cs);
  const double ccw = geometry::wrapAngle(r.reference[0].theta - req.start.theta);
  EXPECT_NEAR(ccw, 0.0, 1e-9);
  double total = 0.0;  // the prepended turn, as the tracker follows it (control::Tracker)
  for (std::size_t i = 1; i < r.reference.size() && r.reference[i].s == r.reference[0].s; ++i) {
    total += geometry::wrapAngle(r.reference[i].theta - r.reference[i - 1].theta);
  }
  EXPECT_LT(total, -geometry::kPi);
  const double short_way = total + 2.0 * geometry::kPi;
  EXPECT_LT(turnGap(cspace, {}, 0.0, req.start, short_way, req.footprint), 0.02);
  EXPECT_GT(turnGap(cspace, {}, 0.0, req.start, total, req.footprint), kTurnGap - 0.02);
}

TEST(Replanner, TurnGapSeesTheTailAndThePoints) {
  map::ConfigSpaceParams cs;
  const map::ConfigSpace cspace(map::loadMap("maps/fifth_floor.yaml"), cs);
  control::MonitorFootprint fp;
  // The middle of the 1.8 m north corridor: a whole turn keeps 0.9 - 0.37 m off the walls.
  const geometry::Pose2 mid{20.0, 19.5, 0.0};
  const double open = turnGap(cspace, {}, 0.0, mid, 2.0 * geometry::kPi, fp);
  EXPECT_GT(open, 0.45);
  EXPECT_LT(open, 0.6);
  // A point 0.45 m behind the axle: the tail (0.3 m) misses it heading east, a turn of a
  // quarter swings the tail's corner (0.37 m) to within 0.08 m of it.
  const std::vector<Eigen::Vector2d> behind = {{19.55, 19.5}};
  EXPECT_NEAR(turnGap(cspace, behind, 0.0, mid, 0.05, fp), 0.45 - fp.rear, 0.01);
  EXPECT_LT(turnGap(cspace, behind, 0.0, mid, geometry::kPi / 2, fp), 0.1);
  EXPECT_LT(turnGap(cspace, behind, 0.1, mid, geometry::kPi / 2, fp), 0.0);
}

// A give-way's turn back on the spot (yielding_back_and_forth seeds 50 and 54): someone stands
// beside the tail. 0.14 m off the side, the shorter way (the map's choice before) swings the
// tail's corner (0.37 m from the axle) into them: the other way is taken, its nose's corners
// (0.30 m) pass them. 0.06 m off, both ways touch them: no turn at all.
TEST(Replanner, AGiveWayTurnNeverSweepsSomeoneStandingBesideTheTail) {
  map::ConfigSpaceParams cs;
  const map::ConfigSpace cspace(map::loadMap("maps/fifth_floor.yaml"), cs);
  control::MonitorFootprint body;
  control::MonitorFootprint walls = body;  // the give-way's turns: 5 cm more off the map
  walls.front += 0.05;
  walls.rear += 0.05;
  walls.width += 0.1;
  const geometry::Pose2 mid{20.0, 19.5, 0.0};         // the north corridor's middle, heading east
  const auto person = [&](double side, double off) {  // their echoes beside the tail
    std::vector<Eigen::Vector2d> pts;
    for (double x = -body.rear; x <= 1e-9; x += 0.05) {
      pts.emplace_back(mid.x + x, mid.y + side * (0.5 * body.width + off));
    }
    return pts;
  };
  for (const double side : {1.0, -1.0}) {
    // The pocket behind: the turn back west, the shorter way swinging the tail towards them.
    const double back = -side * (geometry::kPi - 0.1);
    const double other = back + side * 2.0 * geometry::kPi;
    EXPECT_EQ(chooseTurn(cspace, {}, mid, back, walls, body, 0.0), TurnWay::kShort);
    const std::vector<Eigen::Vector2d> beside = person(side, 0.14);
    EXPECT_LT(turnGap(cspace, beside, 0.0, mid, back, body), 0.0);
    EXPECT_GT(turnGap(cspace, beside, 0.0, mid, other, body), 0.03);
    EXPECT_EQ(chooseTurn(cspace, beside, mid, back, walls, body, 0.0), TurnWay::kLong);
    const std::vector<Eigen::Vector2d> close = person(side, 0.06);
    EXPECT_EQ(chooseTurn(cspace, close, mid, back, walls, body, 0.0), TurnWay::kRefused);
    EXPECT_EQ(chooseTurn(cspace, close, mid, other, walls, body, 0.0), TurnWay::kRefused);
  }
}

// yielding_back_and_forth seed 20, recorded: the robot held beside the south corridor's south
// wall, heading -0.3 rad, the yielding person standing ahead-left of its nose (their echoes
// and the layer's cells round them); the give-way's turn back west. The shorter way swings the
// tail within the guard's 8 cm of the wall, where the guard stops it under way (the robot then
// stood there until the run's end); the longer way swings the body through the person. With
// what the guard stops known, both are refused; 0.3 m back on the way it came, a way is free.
TEST(Replanner, AGiveWayTurnTheGuardWouldStopUnderWayIsRefused) {
  map::ConfigSpaceParams cs;
  const map::ConfigSpace cspace(map::loadMap("maps/fifth_floor.yaml"), cs);
  control::MonitorFootprint body;
  control::MonitorFootprint walls = body;
  walls.front += 0.05;
  walls.rear += 0.05;
  walls.width += 0.1;
  const geometry::Pose2 at{16.995, 5.014, -0.296};
  const double turn = 3.01;  // to heading 2.71, the way to the pocket behind
  const std::vector<Eigen::Vector2d> person = {
      {17.179, 5.396}, {17.208, 5.385}, {17.149, 5.403}, {17.329, 5.219}, {17.342, 5.198},
      {17.315, 5.239}, {17.25, 5.25},   {17.35, 5.25},   {17.15, 5.35},   {17.15, 5.45}};
  std::vector<Eigen::Vector2d> returns(person.begin(), person.begin() + 6);
  for (const Eigen::Vector2d& q :  // the south wall's echoes, which the stop zone has too
       {Eigen::Vector2d(17.660, 4.674), Eigen::Vector2d(17.378, 4.605),
        Eigen::Vector2d(17.182, 4.584), Eigen::Vector2d(16.930, 4.579)}) {
    returns.push_back(q);
  }
  TurnStop stop;
  stop.map = &cspace;
  stop.points = returns;
  stop.omega = 1.2;
  EXPECT_TRUE(turnStopped(stop.monitor, &cspace, {}, at, turn, stop.omega));  // the tail
  EXPECT_FALSE(turnStopped(stop.monitor, nullptr, returns, at, turn, stop.omega));
  EXPECT_LT(turnGap(cspace, person, 0.0, at, turn - 2.0 * geometry::kPi, body), 0.0);
  // Before: the shorter way, which the guard stops 0.8 rad on.
  EXPECT_EQ(chooseTurn(cspace, person, at, turn, walls, body, 0.0), TurnWay::kShort);
  EXPECT_EQ(chooseTurn(cspace, person, at, turn, walls, body, 0.0, &stop), TurnWay::kRefused);
  const geometry::Pose2 back{at.x - 0.3 * std::cos(at.theta), at.y - 0.3 * std::sin(at.theta),
                             at.theta};
  const TurnWay there = chooseTurn(cspace, person, back, turn, walls, body, 0.0, &stop);
  ASSERT_NE(there, TurnWay::kRefused);
  const double way = there == TurnWay::kShort ? turn : turn - 2.0 * geometry::kPi;
  EXPECT_FALSE(turnStopped(stop.monitor, &cspace, returns, back, way, stop.omega));
}

// A replan's (or a detour's) turn on the spot: the shorter way keeps the replanner's 5 cm from a
// wall but not the guard's 8 cm of tail, so the guard would stop it under way (the robot then
// stands); with the guard's checks in the request, the other way, which it does not stop.
TEST(Replanner, AReplanTurnsTheWayTheGuardDoesNotStop) {
  map::OccupancyGrid grid(400, 200, 0.05, {0.0, 0.0, 0.0}, map::CellState::kFree);
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) {
      const Eigen::Vector2d q = grid.cellCenter(c, r);
      // South of the robot: its tail's corner passes 0.37 m off the axle.
      if (q.x() > 4.5 && q.x() < 5.5 && q.y() < 4.56) grid.set(c, r, map::CellState::kOccupied);
    }
  }
  const map::ConfigSpaceParams cs;
  const map::ConfigSpace cspace(grid, cs);
  ReplanRequest req;
  req.start = {5.0, 4.985, 0.0};  // the tail 6.7 cm off the wall at its nearest
  req.waypoints = {{2.0, 5.0}};
  req.turn_stop.map = &cspace;
  req.turn_stop.omega = 1.2;
  // Back west: counter-clockwise (the shorter way, as wrapAngle gives +pi) swings the tail
  // south, past the wall.
  const double turn = geometry::kPi - 1e-6;
  ASSERT_GE(turnGap(cspace, {}, 0.0, req.start, turn, req.footprint), kTurnGap);
  ASSERT_TRUE(turnStopped(req.turn_stop.monitor, &cspace, {}, req.start, turn, 1.2));
  ASSERT_FALSE(
      turnStopped(req.turn_stop.monitor, &cspace, {}, req.start, turn - 2.0 * geometry::kPi, 1.2));
  const auto firstTurn = [](const ReplanResult& r) {
    return r.reference.size() > 1 ? r.reference[1].theta - r.reference[0].theta : 0.0;
  };
  Replanner with(grid, cs, {});
  const ReplanResult a = with.plan(req);
  ASSERT_TRUE(a.ok) << a.error;
  EXPECT_LT(firstTurn(a), 0.0) << "clockwise, the tail swung north";
  req.turn_stop.omega = 0.0;  // without: the shorter way
  Replanner without(grid, cs, {});
  const ReplanResult b = without.plan(req);
  ASSERT_TRUE(b.ok) << b.error;
  EXPECT_GT(firstTurn(b), 0.0);
}

}  // namespace
}  // namespace p3dx::avoidance
