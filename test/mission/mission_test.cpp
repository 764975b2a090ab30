// End to end: planMission on the fifth floor and on small maps, every planner and interpolation
// through the same invariants (mission_check.hpp), and its error results.

#include "p3dx/mission/mission.hpp"

#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "mission_check.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/mission/waypoints.hpp"
#include "p3dx/trajectory/path_curve.hpp"

namespace p3dx::mission {
namespace {

using testing::expectValidMission;

map::ConfigSpace loadCspace(const std::string& yaml) {
  return map::ConfigSpace(map::loadMap(std::string(P3DX_SOURCE_DIR) + "/maps/" + yaml), {});
}

// An 8 x 6 m room (0.05 m/px) with a wall around it and a 2 x 2 m pillar in the middle.
map::ConfigSpace pillarRoom() {
  map::OccupancyGrid g(160, 120, 0.05, {});
  for (int r = 0; r < 120; ++r) {
    for (int c = 0; c < 160; ++c) {
      const bool border = r < 2 || c < 2 || r >= 118 || c >= 158;
      const bool pillar = c >= 60 && c < 100 && r >= 40 && r < 80;
      if (border || pillar) g.set(c, r, map::CellState::kOccupied);
    }
  }
  return map::ConfigSpace(std::move(g), {});
}

// Two rooms with no door between them (x < 3.9 m and x > 4.1 m).
map::ConfigSpace splitRoom() {
  map::OccupancyGrid g(160, 60, 0.05, {});
  for (int r = 0; r < 60; ++r) {
    for (int c = 0; c < 160; ++c) {
      if (r < 2 || c < 2 || r >= 58 || c >= 158 || (c >= 78 && c < 82)) {
        g.set(c, r, map::CellState::kOccupied);
      }
    }
  }
  return map::ConfigSpace(std::move(g), {});
}

TEST(Mission, FifthFloorPlansWithTheDefaults) {
  const map::ConfigSpace cs = loadCspace("fifth_floor.yaml");
  const std::vector<Eigen::Vector2d> wps =
      readWaypoints(std::string(P3DX_SOURCE_DIR) + "/maps/fifth_floor_mission.txt");
  const MissionOptions o;
  const MissionResult r = planMission(cs, wps, o);
  expectValidMission(cs, wps, r, o);
  EXPECT_GT(r.quadtree_leaves, r.quadtree_free_leaves);
  EXPECT_GT(r.quadtree_free_leaves, 0);
  // A lap of the four corridors and back into the lab is long.
  EXPECT_GT(r.path_length_m, 60.0);
  EXPECT_GT(r.trajectory.back().t, r.path_length_m / o.speed);
}

TEST(Mission, FifthFloorWithSplineAndRawPaths) {
  const map::ConfigSpace cs = loadCspace("fifth_floor.yaml");
  const std::vector<Eigen::Vector2d> wps =
      readWaypoints(std::string(P3DX_SOURCE_DIR) + "/maps/fifth_floor_mission.txt");
  for (const InterpKind interp : {InterpKind::kPchip, InterpKind::kSpline}) {
    for (const bool shorten : {true, false}) {
      MissionOptions o;
      o.interp = interp;
      o.shorten = shorten;
      o.min_cell_px = 5;  // also a finer decomposition
      SCOPED_TRACE(std::string(interp == InterpKind::kPchip ? "pchip" : "spline") +
                   (shorten ? " shortened" : " raw"));
      const MissionResult r = planMission(cs, wps, o);
      expectValidMission(cs, wps, r, o);
      if (!shorten) {
        EXPECT_EQ(r.path, r.raw_path);
      }
    }
  }
}

// The contract suite: every planner and both interpolations on the same small maps.
TEST(Mission, EveryPlannerAndInterpolationKeepsTheInvariants) {
  struct Case {
    std::string name;
    map::ConfigSpace cs;
    std::vector<Eigen::Vector2d> wps;
  };
  std::vector<Case> cases;
  cases.push_back(
      {"corridor", loadCspace("corridor_test.yaml"),
       readWaypoints(std::string(P3DX_SOURCE_DIR) + "/maps/corridor_test_mission.txt")});
  cases.push_back({"pillar", pillarRoom(), {{1.0, 1.0}, {7.0, 5.0}, {1.0, 5.0}}});
  for (const Case& c : cases) {
    for (const PlannerKind p : {PlannerKind::kQuadtree, PlannerKind::kRrtStar, PlannerKind::kPrm,
                                PlannerKind::kBitStar}) {
      for (const InterpKind interp : {InterpKind::kPchip, InterpKind::kSpline}) {
        MissionOptions o;
        o.planner = p;
        o.interp = interp;
        o.ompl_time_limit = 0.2;
        o.ompl_seed = 42;
        SCOPED_TRACE(c.name + " planner " + std::to_string(static_cast<int>(p)) +
                     (interp == InterpKind::kPchip ? " pchip" : " spline"));
        const MissionResult r = planMission(c.cs, c.wps, o);
        expectValidMission(c.cs, c.wps, r, o);
        if (p == PlannerKind::kQuadtree) {
          EXPECT_GT(r.quadtree_free_leaves, 0);
        }
      }
    }
  }
}

TEST(Mission, SplineLoopAroundAPillarKeepsClearance) {
  // A slalom around the pillar with a tight limit on the turn rate: the not-a-knot spline
  // through sparse knots swings wide; the result must still keep clearance everywhere.
  const map::ConfigSpace cs = pillarRoom();
  const std::vector<Eigen::Vector2d> wps{
      {0.8, 0.8}, {7.2, 0.8}, {7.2, 5.2}, {0.8, 5.2}, {0.8, 0.9}};
  MissionOptions o;
  o.interp = InterpKind::kSpline;
  o.max_omega = 0.5;
  expectValidMission(cs, wps, planMission(cs, wps, o), o);
}

// An 8 x 8 m block of wall with an L-shaped corridor 1 m wide: y 1..2 m for x 1..7 m, then
// x 6..7 m up to y = 7 m. The robot centre has a 0.4 m wide free band.
map::ConfigSpace lCorridor() {
  map::OccupancyGrid g(160, 160, 0.05, {}, map::CellState::kOccupied);
  for (int r = 0; r < 160; ++r) {
    for (int c = 0; c < 160; ++c) {
      const Eigen::Vector2d p = g.cellCenter(c, r);
      const bool low = p.x() > 1.0 && p.x() < 7.0 && p.y() > 1.0 && p.y() < 2.0;
      const bool up = p.x() > 6.0 && p.x() < 7.0 && p.y() > 1.0 && p.y() < 7.0;
      if (low || up) g.set(c, r, map::CellState::kFree);
    }
  }
  return map::ConfigSpace(std::move(g), {});
}

TEST(Mission, OvershootIntoAWallIsRefinedAway) {
  const map::ConfigSpace cs = lCorridor();
  const std::vector<Eigen::Vector2d> wps{{1.5, 1.5}, {6.5, 1.5}, {6.5, 6.5}};
  for (const InterpKind interp : {InterpKind::kSpline, InterpKind::kPchip}) {
    MissionOptions o;
    o.interp = interp;
    o.min_cell_px = 4;  // the free band is 8 px wide
    const MissionResult r = planMission(cs, wps, o);
    ASSERT_TRUE(r.ok) << r.error;
    if (interp == InterpKind::kSpline) {
      // Precondition: the spline through the planned knots alone would hit the wall.
      const trajectory::PathCurve raw_curve(r.path, trajectory::InterpMethod::kSpline);
      double worst = 1e9;
      for (const trajectory::CurvePoint& p : raw_curve.sample(0.01)) {
        worst = std::min(worst, cs.clearanceAt(p.p));
      }
      EXPECT_LT(worst, cs.params().robot_radius);
    }
    expectValidMission(cs, wps, r, o);
  }
}

TEST(Mission, ErrorsNameTheWaypointOrLeg) {
  const map::ConfigSpace cs = pillarRoom();
  const MissionOptions o;
  MissionResult r = planMission(cs, {{1, 1}, {9, 1}}, o);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.trajectory.empty());
  EXPECT_NE(r.error.find("waypoint 2 (9.00, 1.00) is outside the map"), std::string::npos)
      << r.error;
  r = planMission(cs, {{1, 1}, {4, 3}}, o);  // in the pillar
  EXPECT_NE(r.error.find("waypoint 2 (4.00, 3.00) is inside an obstacle, 1.30 m from free space"),
            std::string::npos)
      << r.error;
  r = planMission(cs, {{0.2, 1.0}, {4, 1}}, o);  // 0.1 m from the wall: not navigable
  EXPECT_NE(r.error.find("waypoint 1 (0.20, 1.00) is 0.20 m from free space"), std::string::npos)
      << r.error;
  r = planMission(cs, {{1, 1}}, o);
  EXPECT_NE(r.error.find("at least 2"), std::string::npos) << r.error;

  const map::ConfigSpace split = splitRoom();
  r = planMission(split, {{1, 1.5}, {3, 1.5}, {6, 1.5}}, o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("no path for leg 2, waypoint 2 (3.00, 1.50) -> waypoint 3 (6.00, 1.50)"),
            std::string::npos)
      << r.error;
  MissionOptions ompl = o;
  ompl.planner = PlannerKind::kRrtStar;
  ompl.ompl_time_limit = 0.1;
  r = planMission(split, {{1, 1.5}, {6, 1.5}}, ompl);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("no path for leg 1"), std::string::npos) << r.error;
}

TEST(Mission, RejectsInvalidOptions) {
  const map::ConfigSpace cs = pillarRoom();
  MissionOptions o;
  o.min_cell_px = 0;
  EXPECT_THROW(planMission(cs, {{1, 1}, {2, 1}}, o), std::invalid_argument);
  o = MissionOptions{};
  o.dt = -0.1;
  EXPECT_THROW(planMission(cs, {{1, 1}, {2, 1}}, o), std::invalid_argument);
  o = MissionOptions{};
  o.planner = PlannerKind::kPrm;
  o.ompl_time_limit = 0.0;
  EXPECT_THROW(planMission(cs, {{1, 1}, {2, 1}}, o), std::invalid_argument);
}

std::string writeTemp(const std::string& name, const std::string& content) {
  const std::string path = ::testing::TempDir() + "p3dx_wp_" + name;
  std::ofstream(path) << content;
  return path;
}

std::string waypointsError(const std::string& path) {
  try {
    readWaypoints(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Waypoints, ReadsCommentsBlankLinesAndCrLf) {
  const auto w = readWaypoints(writeTemp("ok.txt", "# header\n\n1.5 2\r\n  -3e0\t4.25  # c\n"));
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0], Eigen::Vector2d(1.5, 2.0));
  EXPECT_EQ(w[1], Eigen::Vector2d(-3.0, 4.25));
}

TEST(Waypoints, StrictErrorsNameTheFileAndLine) {
  std::string e = waypointsError(writeTemp("bad.txt", "1 2\n# c\n1.5 abc\n3 4\n"));
  EXPECT_NE(e.find("p3dx_wp_bad.txt:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("'1.5 abc'"), std::string::npos) << e;
  e = waypointsError(writeTemp("three.txt", "1 2\n3 4 5\n"));
  EXPECT_NE(e.find(":2:"), std::string::npos) << e;
  e = waypointsError(writeTemp("nan.txt", "1 2\nnan 4\n"));
  EXPECT_NE(e.find(":2:"), std::string::npos) << e;
  e = waypointsError(writeTemp("one.txt", "# only one\n1 2\n"));
  EXPECT_NE(e.find("1 waypoint(s), a mission needs at least 2"), std::string::npos) << e;
  e = waypointsError(::testing::TempDir() + "no_such_dir/none.txt");
  EXPECT_NE(e.find("cannot open"), std::string::npos) << e;
}

}  // namespace
}  // namespace p3dx::mission
