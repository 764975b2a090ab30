#pragma once
/// @file
/// Why a point is not a valid robot position: the one check (and its messages) the planners use
/// for a leg's start and goal and the mission uses for every waypoint.

#include <string>

#include <Eigen/Core>

#include "p3dx/map/config_space.hpp"

namespace p3dx::planning {

/// "(12.00, 4.50)".
std::string formatPoint(const Eigen::Vector2d& p);

/// Empty when the robot centre may be at `p`; otherwise one phrase starting with `what` and
/// the point, saying why not: outside the map, inside an obstacle, in unknown space, or how far
/// from free space it is (clearance vs the configuration space's inflation).
std::string waypointProblem(const map::ConfigSpace& cspace, const Eigen::Vector2d& p,
                            const std::string& what);

/// Empty when the robot itself fits at `p`: inside the map, with a clearance of at least the
/// robot radius (the margin is the planner's reserve, not required where the robot may be, e.g.
/// a configured start pose or a sample of a given trajectory); otherwise one phrase starting
/// with `what` and the point, saying why not.
std::string footprintProblem(const map::ConfigSpace& cspace, const Eigen::Vector2d& p,
                             const std::string& what);

}  // namespace p3dx::planning
