#pragma once
// Procedural office floors for the planning benchmarks: a grid of 2 m corridors between blocks
// of rooms (0.15 m walls, doors onto the corridors, desks inside). Seeded, deterministic.

#include <random>

#include <Eigen/Core>

#include "p3dx/map/occupancy_grid.hpp"

namespace p3dx::planning::bench {

/// An office floor of `side_px` x `side_px` cells at `resolution` m/px.
struct OfficeMap {
  map::OccupancyGrid grid;
  Eigen::Vector2d start;  ///< corridor crossing near the top-left corner (world, m)
  Eigen::Vector2d goal;   ///< corridor crossing near the bottom-right corner
};

/// Generates the floor. Rooms are 3-6 m wide and about 7 m deep; doors 1.2-1.8 m; a few desks.
OfficeMap makeOfficeMap(int side_px, double resolution = 0.05, unsigned seed = 1);

}  // namespace p3dx::planning::bench
