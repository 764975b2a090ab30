#include "office_map.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace p3dx::planning::bench {
namespace {

constexpr double kCorridor = 2.0;  // m
constexpr double kBlock = 16.0;    // m, block of two rows of rooms between corridors
constexpr double kWall = 0.15;     // m

// Paints the world rectangle [x0, x1) x [y0, y1) (m, y up) with state s.
void paint(map::OccupancyGrid& g, double x0, double y0, double x1, double y1, map::CellState s) {
  const double res = g.resolution();
  const int c0 = std::max(0, static_cast<int>(std::floor(x0 / res)));
  const int c1 = std::min(g.width(), static_cast<int>(std::ceil(x1 / res)));
  // Row 0 is the top: world y = (height - row) * res.
  const int r0 = std::max(0, static_cast<int>(std::floor(g.height() - y1 / res)));
  const int r1 = std::min(g.height(), static_cast<int>(std::ceil(g.height() - y0 / res)));
  for (int r = r0; r < r1; ++r)
    for (int c = c0; c < c1; ++c) g.set(c, r, s);
}

}  // namespace

OfficeMap makeOfficeMap(int side_px, double resolution, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  OfficeMap out{map::OccupancyGrid(side_px, side_px, resolution, geometry::Pose2{},
                                   map::CellState::kOccupied),
                {},
                {}};
  map::OccupancyGrid& g = out.grid;
  const double side = side_px * resolution;
  const double pitch = kBlock + kCorridor;
  // Corridor centre lines at 1 + k * pitch (k = 0..n), the last one within the map.
  const int n = std::max(1, static_cast<int>((side - 2.0 - kCorridor) / pitch));
  const double c_first = 0.5 + kCorridor / 2;
  const double c_last = c_first + n * pitch;
  auto corridorAt = [&](int k) { return c_first + k * pitch; };
  for (int k = 0; k <= n; ++k) {
    const double c = corridorAt(k);
    paint(g, c - kCorridor / 2, c_first - kCorridor / 2, c + kCorridor / 2, c_last + kCorridor / 2,
          map::CellState::kFree);
    paint(g, c_first - kCorridor / 2, c - kCorridor / 2, c_last + kCorridor / 2, c + kCorridor / 2,
          map::CellState::kFree);
  }
  // Blocks: two rows of rooms, each opening onto its corridor (below or above the block).
  for (int bx = 0; bx < n; ++bx) {
    for (int by = 0; by < n; ++by) {
      const double x0 = corridorAt(bx) + kCorridor / 2 + kWall;
      const double x1 = corridorAt(bx + 1) - kCorridor / 2 - kWall;
      const double y0 = corridorAt(by) + kCorridor / 2 + kWall;
      const double y1 = corridorAt(by + 1) - kCorridor / 2 - kWall;
      const double ym = 0.5 * (y0 + y1);
      for (int half = 0; half < 2; ++half) {
        const double ry0 = half == 0 ? y0 : ym + kWall / 2;
        const double ry1 = half == 0 ? ym - kWall / 2 : y1;
        double x = x0;
        while (x1 - x > 3.0) {
          double w = 3.0 + 3.0 * u01(rng);
          if (x1 - (x + w) < 3.0) w = x1 - x;
          const double xr = x + w;
          paint(g, x, ry0, xr, ry1, map::CellState::kFree);
          // Door in the corridor-side wall.
          const double door = 1.2 + 0.6 * u01(rng);
          const double dx = x + 0.3 + (w - door - 0.6) * u01(rng);
          if (half == 0) {
            paint(g, dx, ry0 - kWall - 0.01, dx + door, ry0, map::CellState::kFree);
          } else {
            paint(g, dx, ry1, dx + door, ry1 + kWall + 0.01, map::CellState::kFree);
          }
          // Desks (0.8 x 1.6 m) against the back wall, and one in the middle of large rooms.
          const double back = half == 0 ? ry1 - 0.8 : ry0;
          for (double d = x + 0.4; d + 1.6 < xr - 0.4; d += 2.4) {
            paint(g, d, back, d + 1.6, back + 0.8, map::CellState::kOccupied);
          }
          if (w > 4.5) {
            const double cx = 0.5 * (x + xr);
            const double cy = 0.5 * (ry0 + ry1);
            paint(g, cx - 0.6, cy - 0.4, cx + 0.6, cy + 0.4, map::CellState::kOccupied);
          }
          x = xr + kWall;
        }
      }
    }
  }
  // Some unknown space outside the building (beyond the last corridor).
  paint(g, c_last + kCorridor / 2 + 0.5, 0.0, side, side, map::CellState::kUnknown);
  paint(g, 0.0, c_last + kCorridor / 2 + 0.5, side, side, map::CellState::kUnknown);
  // Start top-left, goal bottom-right (world y up: the top is the largest y).
  out.start = {corridorAt(0), corridorAt(n)};
  out.goal = {corridorAt(n), corridorAt(0)};
  return out;
}

}  // namespace p3dx::planning::bench
