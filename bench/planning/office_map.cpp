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
  return makeOfficeMap(side_px, side_px, resolution, seed);
}

OfficeMap makeOfficeMap(int width_px, int height_px, double resolution, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  OfficeMap out{map::OccupancyGrid(width_px, height_px, resolution, geometry::Pose2{},
                                   map::CellState::kOccupied),
                {},
                {},
                {}};
  map::OccupancyGrid& g = out.grid;
  const double side_x = width_px * resolution;
  const double side_y = height_px * resolution;
  const double pitch = kBlock + kCorridor;
  // Corridor centre lines at 1 + k * pitch (k = 0..n), the last one within the map.
  const int nx = std::max(1, static_cast<int>((side_x - 2.0 - kCorridor) / pitch));
  const int ny = std::max(1, static_cast<int>((side_y - 2.0 - kCorridor) / pitch));
  const double c_first = 0.5 + kCorridor / 2;
  const double cx_last = c_first + nx * pitch;
  const double cy_last = c_first + ny * pitch;
  auto corridorAt = [&](int k) { return c_first + k * pitch; };
  for (int k = 0; k <= nx; ++k) {
    const double c = corridorAt(k);
    paint(g, c - kCorridor / 2, c_first - kCorridor / 2, c + kCorridor / 2, cy_last + kCorridor / 2,
          map::CellState::kFree);
  }
  for (int k = 0; k <= ny; ++k) {
    const double c = corridorAt(k);
    paint(g, c_first - kCorridor / 2, c - kCorridor / 2, cx_last + kCorridor / 2, c + kCorridor / 2,
          map::CellState::kFree);
  }
  // Blocks: two rows of rooms, each opening onto its corridor (below or above the block).
  for (int bx = 0; bx < nx; ++bx) {
    for (int by = 0; by < ny; ++by) {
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
  paint(g, cx_last + kCorridor / 2 + 0.5, 0.0, side_x, side_y, map::CellState::kUnknown);
  paint(g, 0.0, cy_last + kCorridor / 2 + 0.5, side_x, side_y, map::CellState::kUnknown);
  // Start top-left, goal bottom-right (world y up: the top is the largest y).
  out.start = {corridorAt(0), corridorAt(ny)};
  out.goal = {corridorAt(nx), corridorAt(0)};
  out.mission = {
      out.start, {corridorAt(nx), corridorAt(ny)}, {corridorAt(0), corridorAt(0)}, out.goal};
  return out;
}

OfficeMap makeWingsMap(int width_px, int height_px, double resolution, double door_m,
                       unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  OfficeMap out{map::OccupancyGrid(width_px, height_px, resolution, geometry::Pose2{},
                                   map::CellState::kOccupied),
                {},
                {},
                {}};
  map::OccupancyGrid& g = out.grid;
  const double w = width_px * resolution;
  const double h = height_px * resolution;
  const double mid = 0.5 * w;
  // Each wing: a corridor along its outer side and one along the dividing wall, rooms between
  // them opening onto both; the dividing wall has three doors of door_m.
  for (int wing = 0; wing < 2; ++wing) {
    const double x0 = wing == 0 ? 0.5 : mid + kWall / 2;
    const double x1 = wing == 0 ? mid - kWall / 2 : w - 0.5;
    paint(g, x0, 0.5, x0 + kCorridor, h - 0.5, map::CellState::kFree);
    paint(g, x1 - kCorridor, 0.5, x1, h - 0.5, map::CellState::kFree);
    paint(g, x0, 0.5, x1, 0.5 + kCorridor, map::CellState::kFree);
    paint(g, x0, h - 0.5 - kCorridor, x1, h - 0.5, map::CellState::kFree);
    const double rx0 = x0 + kCorridor + kWall;
    const double rx1 = x1 - kCorridor - kWall;
    double y = 0.5 + kCorridor + kWall;
    while (h - 0.5 - kCorridor - kWall - y > 3.0 && rx1 - rx0 > 1.0) {
      double rh = 3.0 + 3.0 * u01(rng);
      if (h - 0.5 - kCorridor - kWall - (y + rh) < 3.0) rh = h - 0.5 - kCorridor - kWall - y;
      paint(g, rx0, y, rx1, y + rh, map::CellState::kFree);
      const double door = 1.0 + 0.6 * u01(rng);
      const double dy = y + 0.3 + (rh - door - 0.6) * u01(rng);
      paint(g, rx0 - kWall - 0.01, dy, rx0, dy + door, map::CellState::kFree);
      paint(g, rx1, dy, rx1 + kWall + 0.01, dy + door, map::CellState::kFree);
      y += rh + kWall;
    }
  }
  for (const double f : {0.2, 0.5, 0.8}) {
    const double dy = 0.5 + kCorridor + f * (h - 1.0 - 2 * kCorridor - door_m);
    paint(g, mid - kWall / 2 - 0.01, dy, mid + kWall / 2 + 0.01, dy + door_m,
          map::CellState::kFree);
  }
  const double west = 0.5 + kCorridor / 2;
  const double east = w - 0.5 - kCorridor / 2;
  const double south = 0.5 + kCorridor / 2;
  const double north = h - 0.5 - kCorridor / 2;
  out.start = {west, north};
  out.goal = {east, south};
  out.mission = {out.start, {east, north}, {west, south}, out.goal};
  return out;
}

OfficeMap makeHallMap(int width_px, int height_px, double resolution, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  OfficeMap out{
      map::OccupancyGrid(width_px, height_px, resolution, geometry::Pose2{}, map::CellState::kFree),
      {},
      {},
      {}};
  map::OccupancyGrid& g = out.grid;
  const double w = width_px * resolution;
  const double h = height_px * resolution;
  // Outer walls, pillars (0.6 m) on a 8 m grid, and free-standing boxes.
  paint(g, 0.0, 0.0, w, 0.3, map::CellState::kOccupied);
  paint(g, 0.0, h - 0.3, w, h, map::CellState::kOccupied);
  paint(g, 0.0, 0.0, 0.3, h, map::CellState::kOccupied);
  paint(g, w - 0.3, 0.0, w, h, map::CellState::kOccupied);
  for (double x = 8.0; x < w - 4.0; x += 8.0) {
    for (double y = 8.0; y < h - 4.0; y += 8.0) {
      paint(g, x - 0.3, y - 0.3, x + 0.3, y + 0.3, map::CellState::kOccupied);
    }
  }
  const int boxes = static_cast<int>(w * h / 400.0);
  for (int i = 0; i < boxes; ++i) {
    const double x = 4.0 + (w - 8.0) * u01(rng);
    const double y = 4.0 + (h - 8.0) * u01(rng);
    const double bw = 0.5 + 2.5 * u01(rng);
    const double bh = 0.5 + 2.5 * u01(rng);
    paint(g, x, y, x + bw, y + bh, map::CellState::kOccupied);
  }
  const Eigen::Vector2d tl{2.0, h - 2.0}, tr{w - 2.0, h - 2.0}, bl{2.0, 2.0}, br{w - 2.0, 2.0};
  for (const Eigen::Vector2d& p : {tl, tr, bl, br}) {
    paint(g, p.x() - 1.0, p.y() - 1.0, p.x() + 1.0, p.y() + 1.0, map::CellState::kFree);
  }
  out.start = tl;
  out.goal = br;
  out.mission = {tl, tr, bl, br};
  return out;
}

}  // namespace p3dx::planning::bench
