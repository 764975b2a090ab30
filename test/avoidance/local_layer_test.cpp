// The local obstacle layer: marks what the map does not explain, clears with free space seen,
// lets what moves fade and keeps what stays.

#include "p3dx/avoidance/local_layer.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace p3dx::avoidance {
namespace {

// A 20 x 10 m free room with a wall along x = 15 (in the map).
map::ConfigSpace room() {
  map::OccupancyGrid g(400, 200, 0.05, {0.0, 0.0, 0.0}, map::CellState::kFree);
  for (int r = 0; r < g.height(); ++r) {
    for (int c = 300; c < 310; ++c) g.set(c, r, map::CellState::kOccupied);
  }
  return map::ConfigSpace(std::move(g), map::ConfigSpaceParams{});
}

constexpr double kNoEcho = 5.0;

TEST(LocalLayer, MarksAnEchoTheMapDoesNotExplainAndNotTheWall) {
  const map::ConfigSpace map = room();
  LocalLayer layer({}, &map);
  layer.recenter({11.0, 5.0});
  // An echo 2 m ahead in open space: marked.
  layer.addReading({10.0, 5.0, 0.0}, 2.0, kNoEcho, 1.0);
  EXPECT_TRUE(layer.occupied({12.0, 5.0}, 1.0));
  EXPECT_FALSE(layer.occupied({11.0, 5.0}, 1.0));  // short of the echo
  // The wall at x = 15 seen from 13 m: the map explains it.
  layer.addReading({13.0, 7.0, 0.0}, 2.0, kNoEcho, 1.0);
  EXPECT_FALSE(layer.occupied({15.0, 7.0}, 1.0));
}

// An echo's bearing is anywhere in the cone; a surface seen obliquely echoes from the cone's
// edge nearest to square-on, so the whole arc at that range would put the surface up to
// r tan(12.5 deg) (0.44 m at 2 m) beside where it is: only the cone's central part is marked.
TEST(LocalLayer, MarksTheConesCentralPartNotTheWholeArc) {
  const map::ConfigSpace map = room();
  LocalLayer layer({}, &map);
  layer.recenter({11.0, 5.0});
  layer.addReading({10.0, 5.0, 0.0}, 2.0, kNoEcho, 1.0);
  const auto arc = [](double a) {
    return Eigen::Vector2d(10.0 + 2.0 * std::cos(a), 5.0 + 2.0 * std::sin(a));
  };
  const double inner = layer.params().clear_half_angle - 0.02;
  const double outer = layer.params().half_angle - 0.02;
  EXPECT_TRUE(layer.occupied(arc(inner), 1.0));
  EXPECT_TRUE(layer.occupied(arc(-inner), 1.0));
  EXPECT_FALSE(layer.occupied(arc(outer), 1.0));
  EXPECT_FALSE(layer.occupied(arc(-outer), 1.0));
}

TEST(LocalLayer, FreeSpaceSeenLaterClearsAMark) {
  const map::ConfigSpace map = room();
  LocalLayer layer({}, &map);
  layer.recenter({11.0, 5.0});
  for (int k = 0; k < 30; ++k) layer.addReading({10.0, 5.0, 0.0}, 2.0, kNoEcho, 0.1 * k);
  ASSERT_TRUE(layer.occupied({12.0, 5.0}, 3.0));
  // Static by now: it does not fade...
  EXPECT_TRUE(layer.occupied({12.0, 5.0}, 30.0));
  // ...but an echo from farther away along the same line clears it.
  layer.addReading({10.0, 5.0, 0.0}, 3.5, kNoEcho, 31.0);
  EXPECT_FALSE(layer.occupied({12.0, 5.0}, 31.0));
  EXPECT_TRUE(layer.occupied({13.5, 5.0}, 31.0));
}

TEST(LocalLayer, WhatMovesFadesWithinSecondsWhatStaysStays) {
  const map::ConfigSpace map = room();
  LocalLayerParams p;
  p.fade_time = 2.0;
  p.static_time = 2.0;
  LocalLayer layer(p, &map);
  layer.recenter({11.0, 5.0});
  // A person seen once (moving on): gone 2 s later, with nothing clearing it.
  layer.addReading({10.0, 2.0, geometry::kPi / 2}, 1.5, kNoEcho, 1.0);
  EXPECT_TRUE(layer.occupied({10.0, 3.5}, 1.5));
  EXPECT_FALSE(layer.occupied({10.0, 3.5}, 3.1));
  // A bench seen for 3 s: stays after the robot has looked away.
  for (int k = 0; k <= 30; ++k) layer.addReading({8.0, 5.0, 0.0}, 1.0, kNoEcho, 10.0 + 0.1 * k);
  EXPECT_TRUE(layer.occupied({9.0, 5.0}, 60.0));
}

TEST(LocalLayer, RecenteringKeepsMarksThatStayInside) {
  LocalLayer layer({}, nullptr);
  layer.recenter({0.0, 0.0});
  for (int k = 0; k <= 30; ++k) layer.addReading({0.0, 0.0, 0.0}, 1.0, kNoEcho, 0.1 * k);
  ASSERT_TRUE(layer.occupied({1.0, 0.0}, 3.0));
  layer.recenter({3.0, 0.0});
  EXPECT_TRUE(layer.occupied({1.0, 0.0}, 3.0));
  layer.recenter({30.0, 0.0});  // far away: the old mark has left the grid
  EXPECT_FALSE(layer.occupied({1.0, 0.0}, 3.0));
}

}  // namespace
}  // namespace p3dx::avoidance
