#include "p3dx/localization/likelihood_field.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace p3dx::localization {
namespace {

using map::CellState;
using map::OccupancyGrid;

// 100 x 60 cells of 5 cm, a vertical wall in column 40, unknown cells in columns 80+.
OccupancyGrid wallGrid() {
  OccupancyGrid g(100, 60, 0.05, geometry::Pose2{-1.0, 2.0, 0.0}, CellState::kFree);
  for (int r = 0; r < g.height(); ++r) {
    g.set(40, r, CellState::kOccupied);
    for (int c = 80; c < g.width(); ++c) g.set(c, r, CellState::kUnknown);
  }
  return g;
}

// The field with unknown space transparent (only occupied cells reflect).
LikelihoodFieldParams wallsOnly(double sigma_hit, double max_dist) {
  LikelihoodFieldParams p;
  p.sigma_hit = sigma_hit;
  p.max_dist = max_dist;
  p.unknown_reflects = false;
  return p;
}

TEST(LikelihoodField, DistanceToAKnownWall) {
  const OccupancyGrid g = wallGrid();
  const LikelihoodField f(g, wallsOnly(0.08, 1.0));
  EXPECT_DOUBLE_EQ(f.distance(40, 30), 0.0);
  for (int k = 1; k <= 19; ++k) {
    EXPECT_NEAR(f.distance(40 + k, 30), 0.05 * k, 1e-4) << k;
    EXPECT_NEAR(f.distance(40 - k, 30), 0.05 * k, 1e-4) << k;
  }
  // Clamped at max_dist; unknown cells are not reflectors with unknown_reflects off.
  EXPECT_DOUBLE_EQ(f.distance(70, 30), 1.0);
  EXPECT_DOUBLE_EQ(f.distance(90, 30), 1.0);
  EXPECT_DOUBLE_EQ(f.distance(-1, 30), 1.0);
  // World lookups: the wall column's centre is at x = -1 + 40.5 * 0.05.
  const double wall_x = -1.0 + 40.5 * 0.05;
  EXPECT_NEAR(f.distanceAt({wall_x + 0.30, 3.0}), 0.30, 1e-4);
  EXPECT_NEAR(f.distanceAt({wall_x - 0.30, 3.0}), 0.30, 1e-4);
}

TEST(LikelihoodField, InsideAThickWallTheDistanceIsTheDepth) {
  OccupancyGrid g(100, 20, 0.05, geometry::Pose2{}, CellState::kFree);
  for (int r = 0; r < g.height(); ++r) {
    for (int c = 40; c < 50; ++c) g.set(c, r, CellState::kOccupied);  // 0.5 m thick
  }
  const LikelihoodField f(g, LikelihoodFieldParams{0.08, 1.0});
  EXPECT_DOUBLE_EQ(f.distance(40, 10), 0.0);  // surfaces
  EXPECT_DOUBLE_EQ(f.distance(49, 10), 0.0);
  EXPECT_NEAR(f.distance(42, 10), 0.10, 1e-4);  // two cells deep
  EXPECT_NEAR(f.distance(44, 10), 0.20, 1e-4);
  EXPECT_NEAR(f.distance(37, 10), 0.15, 1e-4);  // outside, three cells away
  EXPECT_LT(f.hitLikelihoodAt(g.cellCenter(44, 10).x(), 0.5), 0.1);
}

TEST(LikelihoodField, HitLikelihoodIsTheGaussianOfTheDistance) {
  const OccupancyGrid g = wallGrid();
  const double sigma = 0.1;
  const LikelihoodField f(g, wallsOnly(sigma, 1.0));
  const double wall_x = -1.0 + 40.5 * 0.05;
  EXPECT_NEAR(f.hitLikelihoodAt(wall_x, 3.0), 1.0, 1e-6);
  EXPECT_NEAR(f.hitLikelihoodAt(wall_x + 0.2, 3.0), std::exp(-0.04 / (2 * sigma * sigma)), 1e-5);
  EXPECT_EQ(f.hitLikelihoodAt(wall_x + 1.5, 3.0), 0.0);  // beyond max_dist
  EXPECT_EQ(f.hitLikelihoodAt(-50.0, 3.0), 0.0);         // outside the map
}

// Scan-built maps: unknown space next to free space echoes (docs/localization.md), at
// unknown_weight of a wall's likelihood; the unknown band right behind a wall counts as the wall.
TEST(LikelihoodField, UnknownSpaceReflectsAtItsOwnWeight) {
  OccupancyGrid g = wallGrid();  // wall in column 40, unknown from column 80
  for (int r = 0; r < g.height(); ++r) g.set(41, r, CellState::kUnknown);  // behind the wall
  LikelihoodFieldParams p;
  p.sigma_hit = 0.1;
  p.max_dist = 1.0;
  p.unknown_weight = 0.4;
  const LikelihoodField f(g, p);
  // The unknown boundary at column 80 is a surface: distances fall towards it.
  EXPECT_DOUBLE_EQ(f.distance(80, 30), 0.0);
  EXPECT_NEAR(f.distance(75, 30), 0.25, 1e-4);
  EXPECT_NEAR(f.distance(90, 30), 0.50, 1e-4);  // inside: the depth below its surface
  const int at_boundary = f.cellIndex(g.cellCenter(80, 30).x(), g.cellCenter(80, 30).y());
  EXPECT_TRUE(f.nearestIsUnknown(at_boundary));
  EXPECT_NEAR(f.hitLikelihood(at_boundary), 0.4, 1e-6);
  const Eigen::Vector2d near_unknown = g.cellCenter(76, 30);  // 0.2 m in front of it
  EXPECT_NEAR(f.hitLikelihoodAt(near_unknown.x(), near_unknown.y()), 0.4 * std::exp(-2.0), 1e-5);
  // The wall and the unknown cell right behind it: a wall (weight 1).
  for (int c : {38, 40, 41}) {
    const Eigen::Vector2d q = g.cellCenter(c, 30);
    EXPECT_FALSE(f.nearestIsUnknown(f.cellIndex(q.x(), q.y()))) << c;
  }
  EXPECT_NEAR(f.hitLikelihoodAt(g.cellCenter(40, 30).x(), 3.0), 1.0, 1e-6);
  // Turned off, the same cells are transparent; a bad weight is refused.
  const LikelihoodField off(g, wallsOnly(0.1, 1.0));
  EXPECT_DOUBLE_EQ(off.distance(80, 30), 1.0);
  p.unknown_weight = 0.0;
  EXPECT_THROW(LikelihoodField(g, p), std::invalid_argument);
  p.unknown_weight = 1.5;
  EXPECT_THROW(LikelihoodField(g, p), std::invalid_argument);
}

TEST(LikelihoodField, CellIndexMatchesTheGridForARotatedOrigin) {
  OccupancyGrid g(50, 30, 0.1, geometry::Pose2{2.0, -1.0, 0.7}, CellState::kFree);
  const LikelihoodField f(g, LikelihoodFieldParams{});
  for (double x = -3.0; x < 8.0; x += 0.37) {
    for (double y = -3.0; y < 8.0; y += 0.41) {
      int c = 0, r = 0;
      const bool in = g.worldToCell({x, y}, c, r);
      const int idx = f.cellIndex(x, y);
      if (in) {
        EXPECT_EQ(idx, r * g.width() + c);
      } else {
        EXPECT_EQ(idx, -1);
      }
    }
  }
}

TEST(LikelihoodField, WallNormals) {
  // A vertical wall (column 40) and a horizontal wall (row 10, columns 50..70) meeting nothing.
  OccupancyGrid g = wallGrid();
  for (int c = 50; c <= 70; ++c) g.set(c, 10, CellState::kOccupied);
  const LikelihoodField f(g, LikelihoodFieldParams{});
  double nx = 0.0, ny = 0.0;
  f.nearestNormal(30 * g.width() + 43, nx, ny);  // 3 cells right of the vertical wall
  EXPECT_NEAR(std::abs(nx), 1.0, 1e-6);
  EXPECT_NEAR(ny, 0.0, 1e-6);
  f.nearestNormal(40 * g.width() + 40, nx, ny);  // on the vertical wall
  EXPECT_NEAR(std::abs(nx), 1.0, 1e-6);
  f.nearestNormal(13 * g.width() + 60, nx, ny);  // below the horizontal wall
  EXPECT_NEAR(nx, 0.0, 1e-6);
  EXPECT_NEAR(std::abs(ny), 1.0, 1e-6);
  // A rotated map rotates the normals into the world frame.
  OccupancyGrid r(100, 60, 0.05, geometry::Pose2{0.0, 0.0, 0.5}, CellState::kFree);
  for (int row = 0; row < r.height(); ++row) r.set(40, row, CellState::kOccupied);
  const LikelihoodField fr(r, LikelihoodFieldParams{});
  fr.nearestNormal(30 * r.width() + 43, nx, ny);
  EXPECT_NEAR(std::abs(nx * std::cos(0.5) + ny * std::sin(0.5)), 1.0, 1e-6);
}

TEST(LikelihoodField, FreeMaskAndErrors) {
  const OccupancyGrid g = wallGrid();
  const LikelihoodField f(g, LikelihoodFieldParams{});
  EXPECT_TRUE(f.isFreeAt(-0.5, 3.0));
  EXPECT_FALSE(f.isFreeAt(-1.0 + 40.5 * 0.05, 3.0));  // the wall
  EXPECT_FALSE(f.isFreeAt(-1.0 + 90.5 * 0.05, 3.0));  // unknown
  EXPECT_FALSE(f.isFreeAt(100.0, 3.0));               // outside
  EXPECT_THROW(LikelihoodField(g, LikelihoodFieldParams{0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(LikelihoodField(g, LikelihoodFieldParams{0.1, -1.0}), std::invalid_argument);
  // No occupied cell at all: max_dist everywhere.
  const OccupancyGrid empty(10, 10, 0.05, geometry::Pose2{}, CellState::kFree);
  const LikelihoodField fe(empty, LikelihoodFieldParams{0.08, 2.0});
  EXPECT_DOUBLE_EQ(fe.distance(5, 5), 2.0);
}

}  // namespace
}  // namespace p3dx::localization
