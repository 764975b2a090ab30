#include "p3dx/map/occupancy_grid.hpp"

#include <gtest/gtest.h>

namespace p3dx::map {
namespace {

TEST(OccupancyGrid, RowZeroIsTheTopOfTheMap) {
  const OccupancyGrid g(10, 4, 0.5, {1.0, 2.0, 0.0});
  // The top-left cell's centre is one half cell in from the map's top-left corner.
  const Eigen::Vector2d top_left = g.cellCenter(0, 0);
  EXPECT_NEAR(top_left.x(), 1.25, 1e-12);
  EXPECT_NEAR(top_left.y(), 2.0 + 4 * 0.5 - 0.25, 1e-12);
  int c = -1;
  int r = -1;
  ASSERT_TRUE(g.worldToCell({1.3, 2.1}, c, r));
  EXPECT_EQ(c, 0);
  EXPECT_EQ(r, 3);  // bottom row
  EXPECT_FALSE(g.worldToCell({0.9, 2.1}, c, r));
  EXPECT_FALSE(g.worldToCell({1.3, 4.01}, c, r));
}

TEST(OccupancyGrid, RotatedOriginRoundTrips) {
  const OccupancyGrid g(20, 10, 0.1, {3.0, -1.0, 1.0});
  for (int r = 0; r < 10; r += 3) {
    for (int c = 0; c < 20; c += 4) {
      int cc = -1;
      int rr = -1;
      ASSERT_TRUE(g.worldToCell(g.cellCenter(c, r), cc, rr));
      EXPECT_EQ(cc, c);
      EXPECT_EQ(rr, r);
    }
  }
}

TEST(OccupancyGrid, RejectsEmptyOrBadResolution) {
  EXPECT_THROW(OccupancyGrid(0, 5, 0.05, {}), MapError);
  EXPECT_THROW(OccupancyGrid(5, 5, 0.0, {}), MapError);
}

}  // namespace
}  // namespace p3dx::map
