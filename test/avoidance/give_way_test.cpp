// Giving way on the fifth floor: the pocket nearest behind the robot in the 1.8 m south
// corridor with someone standing ahead of it.

#include "p3dx/avoidance/give_way.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "p3dx/map/occupancy_grid.hpp"

namespace p3dx::avoidance {
namespace {

map::ConfigSpace fifthFloor() {
  map::ConfigSpaceParams cs;
  cs.margin = 0.1;
  return map::ConfigSpace(map::loadMap("maps/fifth_floor.yaml"), cs);
}

// The south corridor's middle (y = 5.5), where the reference and someone walking it go.
std::vector<Eigen::Vector2d> southLane(double x0, double x1) {
  std::vector<Eigen::Vector2d> lane;
  for (double x = x0; x <= x1; x += 0.05) lane.emplace_back(x, 5.5);
  return lane;
}

// Someone 0.25 m in radius standing at (x, 5.5): the face the robot's sonars see.
std::vector<Eigen::Vector2d> personAt(double x) {
  std::vector<Eigen::Vector2d> pts;
  for (double a = -0.6; a <= 0.61; a += 0.2) {
    pts.emplace_back(x - 0.25 * std::cos(a), 5.5 + 0.25 * std::sin(a));
  }
  return pts;
}

TEST(GiveWay, TheNearestPocketBehindIsTheOpenOfficeDoor) {
  const map::ConfigSpace cspace = fifthFloor();
  // Heading east at x = 16.8, someone standing 0.45 m ahead of the nose: the open office door
  // at x 12.8..13.7 (south side) is 3.5 m behind; the lift lobby (north side, x 20..23.6) lies
  // beyond the person.
  const geometry::Pose2 robot{16.8, 5.5, 0.0};
  Eigen::Vector2d pocket;
  ASSERT_TRUE(findPocket(cspace, robot, southLane(8.0, 20.0), personAt(17.7), {}, pocket));
  EXPECT_GT(pocket.x(), 12.8);
  EXPECT_LT(pocket.x(), 13.7);
  EXPECT_LE(pocket.y(), 5.5 - 1.1);
  EXPECT_GE(cspace.clearanceAt(pocket), PocketParams{}.clearance - 0.05);
}

TEST(GiveWay, AnAlcoveBesideTheRobotIsTaken) {
  const map::ConfigSpace cspace = fifthFloor();
  // At x = 21.6 (the lift lobby, x 20..23.6, opens north off the corridor), someone ahead.
  const geometry::Pose2 robot{21.6, 5.5, 0.0};
  Eigen::Vector2d pocket;
  ASSERT_TRUE(findPocket(cspace, robot, southLane(12.0, 25.0), personAt(22.5), {}, pocket));
  EXPECT_GT(pocket.y(), 5.5 + 1.1 - 1e-9);
  EXPECT_GT(pocket.x(), 20.0);
  EXPECT_LT(pocket.x(), 21.6 + 0.3 + 1e-9);  // not past the axle's 0.3 m ahead
}

TEST(GiveWay, NoPocketWithinRangeOrPastWhatStandsAhead) {
  const map::ConfigSpace cspace = fifthFloor();
  const geometry::Pose2 robot{16.8, 5.5, 0.0};
  Eigen::Vector2d pocket;
  PocketParams near;
  near.range = 3.0;  // the door is 3.5 m behind and 1 m aside
  EXPECT_FALSE(findPocket(cspace, robot, southLane(8.0, 20.0), personAt(17.7), near, pocket));
  // Heading west at x = 17.3, the open office door 4 m ahead: the search stays behind the axle
  // (what holds the robot is ahead), so it finds the lift lobby, 3 m behind.
  const geometry::Pose2 west{17.3, 5.5, geometry::kPi};
  ASSERT_TRUE(findPocket(cspace, west, southLane(10.0, 25.0), {}, {}, pocket));
  EXPECT_GT(pocket.x(), 17.3 - 0.3 - 1e-9);
  EXPECT_GT(pocket.y(), 5.5 + 1.1 - 1e-9);
}

}  // namespace
}  // namespace p3dx::avoidance
