#pragma once
// Procedural office floors for the planning benchmarks: a grid of 2 m corridors between blocks
// of rooms (0.15 m walls, doors onto the corridors, desks inside). Seeded, deterministic.

#include <random>
#include <vector>

#include <Eigen/Core>

#include "p3dx/map/occupancy_grid.hpp"

namespace p3dx::planning::bench {

/// An office floor of `side_px` x `side_px` cells at `resolution` m/px.
struct OfficeMap {
  map::OccupancyGrid grid;
  Eigen::Vector2d start;  ///< corridor crossing near the top-left corner (world, m)
  Eigen::Vector2d goal;   ///< corridor crossing near the bottom-right corner
  /// A whole-floor mission (world, m): for the office and the hall, four points near the corners
  /// in the order top-left, top-right, bottom-left, bottom-right; for the wings, through both.
  std::vector<Eigen::Vector2d> mission;
};

/// Generates the floor. Rooms are 3-6 m wide and about 7 m deep; doors 1.2-1.8 m; a few desks.
OfficeMap makeOfficeMap(int side_px, double resolution = 0.05, unsigned seed = 1);
/// The same floor on a `width_px` x `height_px` map (streets between blocks of rooms).
OfficeMap makeOfficeMap(int width_px, int height_px, double resolution, unsigned seed);

/// Two wings of rooms on either side of a long wall, joined only by doors of `door_m` (0.9 m:
/// narrower than the 10 px minimum cell once inflated), corridors along each wing. Start in
/// the west wing, goal in the east wing (`start`, `goal`).
OfficeMap makeWingsMap(int width_px, int height_px, double resolution = 0.05, double door_m = 0.9,
                       unsigned seed = 1);

/// An open hall with rows of pillars and a few free-standing obstacles; start and goal at
/// opposite corners (the shortest path is mostly one diagonal).
OfficeMap makeHallMap(int width_px, int height_px, double resolution = 0.05, unsigned seed = 1);

}  // namespace p3dx::planning::bench
