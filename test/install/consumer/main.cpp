// Plans across an empty 4 m x 4 m room with the quadtree planner; prints the status and the
// number of points, exits 0 when a path was found.
#include <iostream>

#include "p3dx/map/config_space.hpp"
#include "p3dx/planning/path_planner.hpp"

int main() {
  using namespace p3dx;
  map::OccupancyGrid grid(80, 80, 0.05, geometry::Pose2{});
  const map::ConfigSpace cspace(grid, map::ConfigSpaceParams{});
  const auto planner = planning::makeQuadtreePlanner(cspace, 1);
  const planning::LegResult leg = planner->plan({0.5, 0.5}, {3.5, 3.5});
  std::cout << "status " << static_cast<int>(leg.status) << " points " << leg.points.size() << "\n";
  return leg.status == planning::PlanStatus::kOk && leg.points.size() >= 2 ? 0 : 1;
}
