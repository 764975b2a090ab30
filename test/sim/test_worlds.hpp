#pragma once
// Small worlds built in code for the simulator tests.

#include <vector>

#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/sim/world.hpp"

namespace p3dx::sim::testing {

// An all-free grid of w x h metres at `res`, origin (0, 0).
inline map::OccupancyGrid freeGrid(double w, double h, double res = 0.05) {
  return map::OccupancyGrid(static_cast<int>(w / res + 0.5), static_cast<int>(h / res + 0.5), res,
                            {0.0, 0.0, 0.0}, map::CellState::kFree);
}

// Marks the cells whose centres lie in [x0, x1] x [y0, y1] (world metres) occupied.
inline void fillRect(map::OccupancyGrid& g, double x0, double y0, double x1, double y1) {
  for (int r = 0; r < g.height(); ++r) {
    for (int c = 0; c < g.width(); ++c) {
      const double x = (c + 0.5) * g.resolution();
      const double y = (g.height() - r - 0.5) * g.resolution();
      if (x >= x0 && x <= x1 && y >= y0 && y <= y1) g.set(c, r, map::CellState::kOccupied);
    }
  }
}

}  // namespace p3dx::sim::testing
