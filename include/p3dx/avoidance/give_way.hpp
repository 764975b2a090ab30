#pragma once
/// @file
/// Giving way in a corridor too narrow to pass someone: the nearest place off the way the robot
/// can back off to (an office door's recess, a junction, an alcove), reached through free space
/// without passing what stands ahead, where the robot is out of the line of someone walking the
/// way and has room to turn on the spot (docs/safety.md, "Giving way").

#include <vector>

#include <Eigen/Core>

#include "p3dx/geometry/pose2.hpp"
#include "p3dx/map/config_space.hpp"

namespace p3dx::avoidance {

/// Where a pocket may be.
struct PocketParams {
  double range = 8.0;       ///< m: the way there (through free space) at most this long
  double offset = 1.1;      ///< m at least from every point of the lane
  double clearance = 0.47;  ///< m at least from the map's obstacles (room to turn on the spot)
  double ahead = 0.3;       ///< m the way there may go ahead of the robot's axle
  double behind = 1e9;      ///< m the pocket may lie behind the robot's axle
  /// m round each obstacle point the way there may not come (the robot's radius and a cell).
  double obstacle_radius = 0.35;
};

/// The pocket nearest to `start` by the length of the way there through the free cells of
/// `cspace` (8-connected), never more than `ahead` in front of the robot's axle (what holds it
/// stands ahead), never within `obstacle_radius` of an `obstacles` point (those closer to the
/// start than that are left out: the robot is there), at least `offset` from each of the `lane`
/// points (where someone walking the way goes: the reference round the robot) and `clearance`
/// from the map, at most `behind` behind the axle. Writes it to `pocket`; false when there is none
/// within `range`.
bool findPocket(const map::ConfigSpace& cspace, const geometry::Pose2& start,
                const std::vector<Eigen::Vector2d>& lane,
                const std::vector<Eigen::Vector2d>& obstacles, const PocketParams& params,
                Eigen::Vector2d& pocket);

}  // namespace p3dx::avoidance
