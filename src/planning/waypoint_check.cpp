#include "p3dx/planning/waypoint_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace p3dx::planning {
namespace {

std::string fmtMetres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f m", v);
  return buf;
}

// Distance (m) from cell (col, row) to the nearest cell where the robot centre may be; < 0
// when there is none. Only on the error path, so a plain scan.
double distanceToFreeSpace(const map::ConfigSpace& cspace, int col, int row) {
  const map::OccupancyGrid& grid = cspace.grid();
  const std::vector<std::uint8_t>& free = cspace.freeMask();
  long best = std::numeric_limits<long>::max();
  for (int r = 0; r < grid.height(); ++r) {
    const long dr = r - row;
    if (dr * dr >= best) continue;
    const std::size_t base = static_cast<std::size_t>(r) * static_cast<std::size_t>(grid.width());
    for (int c = 0; c < grid.width(); ++c) {
      if (free[base + static_cast<std::size_t>(c)] == 0) continue;
      const long dc = c - col;
      best = std::min(best, dr * dr + dc * dc);
    }
  }
  if (best == std::numeric_limits<long>::max()) return -1.0;
  return std::sqrt(static_cast<double>(best)) * grid.resolution();
}

// " is outside the map (x a..b m, y c..d m)".
std::string outsideTheMap(const map::OccupancyGrid& grid) {
  double x0 = std::numeric_limits<double>::infinity();
  double y0 = x0;
  double x1 = -x0;
  double y1 = -x0;
  for (const Eigen::Vector2d& uv :
       {Eigen::Vector2d(0, 0), Eigen::Vector2d(grid.width(), 0), Eigen::Vector2d(0, grid.height()),
        Eigen::Vector2d(grid.width(), grid.height())}) {
    const Eigen::Vector2d w = grid.gridToWorld(uv);
    x0 = std::min(x0, w.x());
    x1 = std::max(x1, w.x());
    y0 = std::min(y0, w.y());
    y1 = std::max(y1, w.y());
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, " is outside the map (x %.2f..%.2f m, y %.2f..%.2f m)", x0, x1, y0,
                y1);
  return buf;
}

}  // namespace

std::string formatPoint(const Eigen::Vector2d& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f)", p.x(), p.y());
  return buf;
}

namespace {

// Why the robot centre may not be at `p`: with the planner's margin (`with_margin`, the rule
// for waypoints) or with the robot radius alone (the robot's footprint).
std::string positionProblem(const map::ConfigSpace& cspace, const Eigen::Vector2d& p,
                            const std::string& what, bool with_margin) {
  const map::OccupancyGrid& grid = cspace.grid();
  const std::string name = what + " " + formatPoint(p);
  int col = 0;
  int row = 0;
  if (!p.allFinite() || !grid.worldToCell(p, col, row)) return name + outsideTheMap(grid);
  const double clearance = cspace.clearance(col, row);
  const double radius = cspace.params().robot_radius;
  if (!with_margin) {
    if (clearance >= radius) return {};
    const char* where = grid.at(col, row) == map::CellState::kOccupied ? " is inside an obstacle"
                        : grid.at(col, row) == map::CellState::kUnknown
                            ? " is in unknown space"
                            : " is too close to an obstacle";
    return name + where + ": clearance " + fmtMetres(clearance) +
           " is less than the robot radius " + fmtMetres(radius);
  }
  if (cspace.isFree(col, row)) return {};
  const double away = distanceToFreeSpace(cspace, col, row);
  const std::string from_free = away < 0.0 ? "the map has no free space for the robot at all"
                                           : fmtMetres(away) + " from free space";
  switch (grid.at(col, row)) {
    case map::CellState::kOccupied:
      return name + " is inside an obstacle, " + from_free;
    case map::CellState::kUnknown:
      return name + " is in unknown space, " + from_free;
    case map::CellState::kFree:
      break;
  }
  return name + " is " + from_free + ": clearance " + fmtMetres(clearance) +
         " is less than robot radius " + fmtMetres(radius) + " + margin " +
         fmtMetres(cspace.params().margin);
}

}  // namespace

std::string waypointProblem(const map::ConfigSpace& cspace, const Eigen::Vector2d& p,
                            const std::string& what) {
  return positionProblem(cspace, p, what, true);
}

std::string footprintProblem(const map::ConfigSpace& cspace, const Eigen::Vector2d& p,
                             const std::string& what) {
  return positionProblem(cspace, p, what, false);
}

}  // namespace p3dx::planning
