#pragma once
/// @file
/// Occupancy grids drawn in code for the tests: rectangles of one cell state in world metres.

#include "p3dx/map/occupancy_grid.hpp"

namespace p3dx::test_support {

/// Sets the cells whose centres lie in the world rectangle [x0, x1] x [y0, y1] to @p state
/// (occupied by default).
inline void fillRect(map::OccupancyGrid& g, double x0, double y0, double x1, double y1,
                     map::CellState state = map::CellState::kOccupied) {
  for (int r = 0; r < g.height(); ++r) {
    for (int c = 0; c < g.width(); ++c) {
      const Eigen::Vector2d p = g.cellCenter(c, r);
      if (p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1) g.set(c, r, state);
    }
  }
}

}  // namespace p3dx::test_support
