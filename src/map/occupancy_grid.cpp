#include "p3dx/map/occupancy_grid.hpp"

#include <cmath>

#include "p3dx/io/memory.hpp"

namespace p3dx::map {

OccupancyGrid::OccupancyGrid(int width, int height, double resolution, geometry::Pose2 origin,
                             CellState fill)
    : width_(width),
      height_(height),
      resolution_(resolution),
      origin_(origin),
      cos_(std::cos(origin.theta)),
      sin_(std::sin(origin.theta)) {
  if (width <= 0 || height <= 0) {
    throw MapError("map size " + std::to_string(width) + " x " + std::to_string(height) +
                   " px is not positive");
  }
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw MapError("map resolution " + std::to_string(resolution) + " m/px is not positive");
  }
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  io::reserveHuge(cells_, n);
  cells_.assign(n, fill);
}

Eigen::Vector2d OccupancyGrid::gridToWorld(const Eigen::Vector2d& uv) const {
  // Map frame: x along columns, y up from the bottom edge.
  const double mx = uv.x() * resolution_;
  const double my = (static_cast<double>(height_) - uv.y()) * resolution_;
  const double c = cos_;
  const double s = sin_;
  return {origin_.x + c * mx - s * my, origin_.y + s * mx + c * my};
}

Eigen::Vector2d OccupancyGrid::worldToGrid(const Eigen::Vector2d& p_world) const {
  const double dx = p_world.x() - origin_.x;
  const double dy = p_world.y() - origin_.y;
  const double c = cos_;
  const double s = sin_;
  const double mx = c * dx + s * dy;
  const double my = -s * dx + c * dy;
  return {mx / resolution_, static_cast<double>(height_) - my / resolution_};
}

Eigen::Vector2d OccupancyGrid::cellCenter(int col, int row) const {
  return gridToWorld({col + 0.5, row + 0.5});
}

bool OccupancyGrid::worldToCell(const Eigen::Vector2d& p_world, int& col, int& row) const {
  const Eigen::Vector2d uv = worldToGrid(p_world);
  if (!(uv.x() >= 0.0 && uv.y() >= 0.0 && uv.x() < width_ && uv.y() < height_)) return false;
  col = static_cast<int>(uv.x());
  row = static_cast<int>(uv.y());
  return true;
}

}  // namespace p3dx::map
