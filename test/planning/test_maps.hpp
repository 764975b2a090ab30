#pragma once
// Synthetic masks and configuration spaces for the planning tests.

#include <cstdint>
#include <random>
#include <vector>

#include "p3dx/map/config_space.hpp"
#include "support/grids.hpp"

namespace p3dx::planning::test {

/// A random mask: free background with `blobs` random blocked rectangles, plus salt noise.
inline std::vector<std::uint8_t> randomMask(int w, int h, int blobs, double noise,
                                            std::mt19937& rng) {
  std::vector<std::uint8_t> m(static_cast<std::size_t>(w) * h, 1);
  std::uniform_int_distribution<int> cx(0, w - 1);
  std::uniform_int_distribution<int> cy(0, h - 1);
  std::uniform_int_distribution<int> ext(1, std::max(2, std::max(w, h) / 4));
  for (int b = 0; b < blobs; ++b) {
    const int x0 = cx(rng);
    const int y0 = cy(rng);
    const int x1 = std::min(w, x0 + ext(rng));
    const int y1 = std::min(h, y0 + ext(rng));
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) m[static_cast<std::size_t>(y) * w + x] = 0;
  }
  std::bernoulli_distribution salt(noise);
  for (auto& v : m)
    if (salt(rng)) v = 0;
  return m;
}

/// A grid of `w` x `h` free cells at `res` m/px, origin (0, 0, 0).
inline map::OccupancyGrid freeGrid(int w, int h, double res = 0.05) {
  return map::OccupancyGrid(w, h, res, geometry::Pose2{}, map::CellState::kFree);
}

using test_support::fillRect;

/// 6 x 4 m room split by a vertical wall at x = 3 m with a door gap of `door` m centred at
/// y = 2 m. Start on the left, goal on the right.
inline map::ConfigSpace doorMap(double door = 0.9) {
  map::OccupancyGrid g = freeGrid(120, 80);
  fillRect(g, 2.9, 0.0, 3.1, 2.0 - door / 2);
  fillRect(g, 2.9, 2.0 + door / 2, 3.1, 4.0);
  return map::ConfigSpace(std::move(g), map::ConfigSpaceParams{});
}

/// An L-shaped corridor 1.2 m wide inside a 6 x 6 m block: from the bottom-left going right,
/// then up along the right side.
inline map::ConfigSpace lCorridorMap() {
  map::OccupancyGrid g = freeGrid(120, 120);
  fillRect(g, 0.0, 1.2, 4.8, 6.0);  // everything but the bottom strip and the right strip
  return map::ConfigSpace(std::move(g), map::ConfigSpaceParams{});
}

/// Two rooms separated by a full wall: no path between them.
inline map::ConfigSpace disconnectedMap() {
  map::OccupancyGrid g = freeGrid(120, 80);
  fillRect(g, 2.9, 0.0, 3.1, 4.0);
  return map::ConfigSpace(std::move(g), map::ConfigSpaceParams{});
}

}  // namespace p3dx::planning::test
