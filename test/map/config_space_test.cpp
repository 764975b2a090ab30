#include "p3dx/map/config_space.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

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

// Brute force: the squared distance in cells from (c, r) to the nearest non-free cell centre,
// the cells around the map counting as non-free.
long long bruteSquaredDistance(const OccupancyGrid& g, int c, int r) {
  long long best = std::numeric_limits<long long>::max();
  for (int y = -1; y <= g.height(); ++y) {
    for (int x = -1; x <= g.width(); ++x) {
      const bool blocked = !g.inBounds(x, y) || g.at(x, y) != CellState::kFree;
      if (!blocked) continue;
      const long long d2 =
          static_cast<long long>(x - c) * (x - c) + static_cast<long long>(y - r) * (y - r);
      best = std::min(best, d2);
    }
  }
  return best;
}

TEST(ConfigSpace, ClearanceAndFreeMaskAreExactOnRandomMaps) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 45);
    const int h = 1 + static_cast<int>(rng() % 45);
    const double res = trial % 3 == 0 ? 0.05 : 0.01 + 0.01 * (rng() % 10);
    OccupancyGrid g(w, h, res, {0.0, 0.0, 0.0});
    const int density = 1 + static_cast<int>(rng() % 40);  // percent
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const int v = static_cast<int>(rng() % 100);
        if (v < density) g.set(c, r, v % 4 == 0 ? CellState::kUnknown : CellState::kOccupied);
      }
    }
    const ConfigSpaceParams params{0.02 * (rng() % 20), 0.01 * (rng() % 10)};
    const ConfigSpace cs(g, params);
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const double d = std::sqrt(static_cast<double>(bruteSquaredDistance(g, c, r)));
        const double want = std::max(0.0, (d - 0.5) * res);
        ASSERT_NEAR(cs.clearance(c, r), want, 1e-6)
            << "trial " << trial << " cell " << c << "," << r;
        const bool free = g.at(c, r) == CellState::kFree && cs.clearance(c, r) >= cs.inflation();
        ASSERT_EQ(cs.isFree(c, r), free) << "trial " << trial << " cell " << c << "," << r;
        ASSERT_EQ(cs.freeMask()[static_cast<std::size_t>(r) * w + c] != 0, free);
      }
    }
  }
}

// The free mask of a grid whose only obstacles are @p obstacles (cells) and the border, against
// the brute-force distance to each: free when the clearance reaches 0.3 m (0.25 + 0.05).
void expectFreeMaskOfFewObstacles(const OccupancyGrid& g,
                                  const std::vector<Eigen::Vector2i>& obstacles) {
  const int w = g.width();
  const int h = g.height();
  const ConfigSpace cs(g, {0.25, 0.05});
  int free_cells = 0;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      long long d2 = std::min({c + 1, w - c, r + 1, h - r});
      d2 *= d2;
      for (const Eigen::Vector2i& o : obstacles) {
        d2 = std::min<long long>(d2, static_cast<long long>(o.x() - c) * (o.x() - c) +
                                         static_cast<long long>(o.y() - r) * (o.y() - r));
      }
      const double want =
          std::max(0.0, (std::sqrt(static_cast<double>(d2)) - 0.5) * g.resolution());
      const bool free = g.at(c, r) == CellState::kFree && want >= 0.3;
      free_cells += free ? 1 : 0;
      ASSERT_EQ(cs.isFree(c, r), free) << c << "," << r;
    }
  }
  EXPECT_GT(free_cells, 0);
}

TEST(ConfigSpace, FreeMaskIsExactForAnInflationOfManyCells) {
  // 0.3 m at 2 mm a cell: 150 cells, past the 16-bit row filter (the sweep path). A few
  // obstacle cells, so the brute force is over them and the border only.
  std::mt19937 rng(3);
  const int w = 600;
  const int h = 500;
  OccupancyGrid g(w, h, 0.002, {0.0, 0.0, 0.0});
  std::vector<Eigen::Vector2i> obstacles;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2i p(static_cast<int>(rng() % w), static_cast<int>(rng() % h));
    g.set(p.x(), p.y(), CellState::kOccupied);
    obstacles.push_back(p);
  }
  expectFreeMaskOfFewObstacles(g, obstacles);
}

TEST(ConfigSpace, ClearanceSaturatesFarFromWalls) {
  // A 30 m x 30 m hall at 0.05 m/px: the centre is 300 cells from the border, the clearance
  // reads as the saturation (254.5 cells); 101 cells from the border it is still exact.
  OccupancyGrid g(600, 600, 0.05, {0.0, 0.0, 0.0});
  const ConfigSpace cs(g, {0.25, 0.05});
  const double top = (ConfigSpace::kSaturation - 0.5) * 0.05;
  EXPECT_NEAR(cs.clearance(300, 300), top, 1e-6);
  EXPECT_NEAR(cs.clearance(100, 300), 100.5 * 0.05, 1e-6);
  EXPECT_TRUE(cs.hasClearance(g.cellCenter(300, 300), top - 0.01));
  EXPECT_FALSE(cs.hasClearance(g.cellCenter(100, 300), 100.5 * 0.05 + 0.01));
  EXPECT_TRUE(cs.isFree(300, 300));
}

TEST(ConfigSpace, FreeMaskIsExactForAnInflationPastTheSaturation) {
  // 0.3 m at 1 mm a cell: 300 cells, more than the one-byte column distances hold. One
  // obstacle cell; the border counts as non-free.
  const int w = 900;
  const int h = 800;
  OccupancyGrid g(w, h, 0.001, {0.0, 0.0, 0.0});
  const Eigen::Vector2i o(100, 100);
  g.set(o.x(), o.y(), CellState::kOccupied);
  expectFreeMaskOfFewObstacles(g, {o});
}

TEST(ConfigSpace, RejectsNegativeRadius) {
  EXPECT_THROW(ConfigSpace(roomWithLeftWall(), {-0.1, 0.0}), MapError);
}

}  // namespace
}  // namespace p3dx::map
