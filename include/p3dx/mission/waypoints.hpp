#pragma once
/// @file
/// The waypoints file (`x y` per line, metres) and the pose a mission starts from.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "p3dx/geometry/pose2.hpp"

namespace p3dx::mission {

/// Reads a waypoints file: `x y` per line, metres, `#` comments and blank lines ignored.
/// @throws std::runtime_error naming the file and line number for a malformed line, or when
/// fewer than two waypoints are given.
std::vector<Eigen::Vector2d> readWaypoints(const std::string& path);

/// The pose a mission starts from: at the first waypoint, heading to the second.
/// @throws std::invalid_argument for fewer than two waypoints.
geometry::Pose2 startPose(const std::vector<Eigen::Vector2d>& waypoints);

}  // namespace p3dx::mission
