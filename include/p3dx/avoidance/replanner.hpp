#pragma once
/// @file
/// Replanning around what blocks the way: the obstacles the local layer holds are added to the
/// planning map (they stay there: a closed corridor stays closed for the rest of the run), the
/// waypoints they cover are dropped, and the rest of the mission is planned again from where the
/// robot is with the mission's planner (the quadtree planner by default: the floor's other way
/// round when a corridor is shut). The new reference starts with a turn on the spot from the
/// robot's heading to the new path's, which the tracker handles like any corner.
///
/// plan() blocks for tens to hundreds of milliseconds (the configuration space's distance
/// transform, the planner): never on the control loop's thread in real time.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "p3dx/geometry/pose2.hpp"
#include "p3dx/map/config_space.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/mission/mission.hpp"
#include "p3dx/trajectory/trajectory.hpp"

namespace p3dx::avoidance {

/// What to plan.
struct ReplanRequest {
  geometry::Pose2 start;                   ///< the robot now, world
  std::vector<Eigen::Vector2d> waypoints;  ///< the rest of the mission in order, goal last
  std::vector<Eigen::Vector2d> obstacles;  ///< points to block (world), e.g. local layer cells
  double obstacle_radius = 0.1;            ///< m blocked around each point
};

/// The new plan.
struct ReplanResult {
  bool ok = false;
  std::string error;                       ///< why not (names the place)
  trajectory::Trajectory reference;        ///< from the start, world frame
  std::vector<Eigen::Vector2d> waypoints;  ///< planned through: the start, then those kept
  std::size_t dropped = 0;                 ///< waypoints dropped (covered by an obstacle)
  double plan_time_s = 0.0;
};

/// Index of each waypoint's sample in `reference` (searched forward from the previous one's;
/// the reference passes through its waypoints). A waypoint never met gets reference.size().
std::vector<std::size_t> waypointSamples(const trajectory::Trajectory& reference,
                                         const std::vector<Eigen::Vector2d>& waypoints);

/// Prepends to `reference` a turn on the spot at its first sample from `heading` (rad) to the
/// first sample's heading, sampled every `dt` s at `omega` rad/s; later samples are shifted in
/// time. Nothing happens for a turn below 0.05 rad.
void prependTurn(trajectory::Trajectory& reference, double heading, double omega, double dt);

/// The planner with its own copy of the map.
class Replanner {
 public:
  Replanner(map::OccupancyGrid grid, const map::ConfigSpaceParams& cspace,
            const mission::MissionOptions& options);
  /// Adds the request's obstacles to the map (points closer to the start than the robot's
  /// inflation plus a cell are left out: the robot is there) and plans. Never throws.
  ReplanResult plan(const ReplanRequest& request);
  /// The map with every obstacle added so far.
  const map::OccupancyGrid& grid() const { return grid_; }

 private:
  map::OccupancyGrid grid_;
  map::ConfigSpaceParams cspace_;
  mission::MissionOptions options_;
};

}  // namespace p3dx::avoidance
