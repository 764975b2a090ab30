#pragma once
// Baseline for the benchmarks: A* on the 8-connected pixel grid of a free mask.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace p3dx::planning::bench {

/// Result of gridAStar: pixel path (col, row) from start to goal, cost in pixels.
struct GridPath {
  bool found = false;
  double cost = 0.0;
  std::vector<Eigen::Vector2i> cells;
  long expanded = 0;
};

/// 8-connected A* (unit / sqrt 2 steps, octile heuristic; diagonal steps may not cut a blocked
/// corner). `mask` row-major, non-zero = free.
GridPath gridAStar(const std::vector<std::uint8_t>& mask, int width, int height,
                   Eigen::Vector2i start, Eigen::Vector2i goal);

/// Keeps only the cells where the direction of travel changes (and the ends).
std::vector<Eigen::Vector2i> turningPoints(const std::vector<Eigen::Vector2i>& cells);

}  // namespace p3dx::planning::bench
