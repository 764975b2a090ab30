#include "p3dx/map/config_space.hpp"

#include <gtest/gtest.h>

namespace p3dx::map {
namespace {

// A 4 m x 2 m room at 0.05 m/px with a wall along the left edge (column 0).
OccupancyGrid roomWithLeftWall() {
  OccupancyGrid g(80, 40, 0.05, {0.0, 0.0, 0.0});
  for (int r = 0; r < 40; ++r) g.set(0, r, CellState::kOccupied);
  return g;
}

TEST(ConfigSpace, ClearanceIsDistanceToTheWallEdge) {
  // Only the left wall and the map border; measure far from the other borders.
  OccupancyGrid g(200, 200, 0.05, {0.0, 0.0, 0.0});
  for (int r = 0; r < 200; ++r) g.set(0, r, CellState::kOccupied);
  const ConfigSpace cs(g, {0.25, 0.05});
  // Column c is c cells from the wall's centre, c - 0.5 cells from the wall's edge.
  EXPECT_NEAR(cs.clearance(10, 100), 0.475, 1e-6);
  EXPECT_NEAR(cs.clearanceAt({0.05 * 20 + 0.025, 5.0}), 0.975, 1e-6);
  EXPECT_DOUBLE_EQ(cs.clearance(0, 100), 0.0);
  EXPECT_DOUBLE_EQ(cs.clearance(-1, 100), 0.0);
}

TEST(ConfigSpace, FreeNeedsInflationClearance) {
  const ConfigSpace cs(roomWithLeftWall(), {0.25, 0.05});
  EXPECT_FALSE(cs.isFree(6, 20));  // 0.275 m from the wall < 0.30
  EXPECT_TRUE(cs.isFree(7, 20));   // 0.325 m
  EXPECT_FALSE(cs.isFreeAt({-1.0, 1.0}));
  EXPECT_TRUE(cs.segmentFree({1.0, 0.8}, {3.0, 1.2}));
  EXPECT_FALSE(cs.segmentFree({1.0, 1.0}, {0.1, 1.0}));
}

TEST(ConfigSpace, UnknownCountsAsObstacle) {
  OccupancyGrid g = roomWithLeftWall();
  g.set(40, 20, CellState::kUnknown);
  const ConfigSpace cs(g, {0.25, 0.0});
  EXPECT_FALSE(cs.isFree(40, 20));
  EXPECT_NEAR(cs.clearance(41, 20), 0.025, 1e-6);
  EXPECT_NEAR(cs.clearance(44, 20), 0.175, 1e-6);
}

TEST(ConfigSpace, InterpolatedClearanceIsSmooth) {
  OccupancyGrid g(200, 200, 0.05, {0.0, 0.0, 0.0});
  for (int r = 0; r < 200; ++r) g.set(0, r, CellState::kOccupied);
  const ConfigSpace cs(g, {0.25, 0.05});
  // Half-way between two cell centres the value is the average.
  const double a = cs.clearance(10, 100);
  const double b = cs.clearance(11, 100);
  const Eigen::Vector2d between = (g.cellCenter(10, 100) + g.cellCenter(11, 100)) / 2.0;
  EXPECT_NEAR(cs.clearanceInterpolated(between), 0.5 * (a + b), 1e-6);
}

TEST(ConfigSpace, RejectsNegativeRadius) {
  EXPECT_THROW(ConfigSpace(roomWithLeftWall(), {-0.1, 0.0}), MapError);
}

}  // namespace
}  // namespace p3dx::map
