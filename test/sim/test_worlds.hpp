#pragma once
// Small worlds built in code for the simulator tests.

#include <vector>

#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/sim/world.hpp"
#include "support/grids.hpp"

namespace p3dx::sim::testing {

// An all-free grid of w x h metres at `res`, origin (0, 0).
inline map::OccupancyGrid freeGrid(double w, double h, double res = 0.05) {
  return map::OccupancyGrid(static_cast<int>(w / res + 0.5), static_cast<int>(h / res + 0.5), res,
                            {0.0, 0.0, 0.0}, map::CellState::kFree);
}

using test_support::fillRect;

}  // namespace p3dx::sim::testing
