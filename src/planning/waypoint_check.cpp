#include "waypoint_check.hpp"

#include <cmath>
#include <cstdio>

namespace p3dx::planning::detail {
namespace {

std::string fmtMetres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f m", v);
  return buf;
}

}  // namespace

std::string formatPoint(const Eigen::Vector2d& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f)", p.x(), p.y());
  return buf;
}

std::string waypointProblem(const map::ConfigSpace& cspace, const Eigen::Vector2d& p,
                            const std::string& what) {
  const map::OccupancyGrid& grid = cspace.grid();
  const Eigen::Vector2d uv = grid.worldToGrid(p);
  const int col = static_cast<int>(std::floor(uv.x()));
  const int row = static_cast<int>(std::floor(uv.y()));
  const std::string name = what + " " + formatPoint(p);
  if (!grid.inBounds(col, row)) return name + " is outside the map";
  if (cspace.isFree(col, row)) return {};
  const map::CellState cell = grid.at(col, row);
  if (cell == map::CellState::kOccupied) return name + " is inside an obstacle";
  if (cell == map::CellState::kUnknown) return name + " is in unknown space";
  const double clearance = cspace.clearance(col, row);
  return name + " is " + fmtMetres(cspace.inflation() - clearance) +
         " from free space (clearance " + fmtMetres(clearance) + ", needs " +
         fmtMetres(cspace.inflation()) + ")";
}

}  // namespace p3dx::planning::detail
