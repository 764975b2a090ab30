#pragma once
/// @file
/// The waypoints file (`x y` per line, metres) and the pose a mission starts from.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "p3dx/geometry/pose2.hpp"

namespace p3dx::mission {

/// Most waypoints a file may hold (a real mission has tens; 100 000 took 71 s and 3.4 GB).
inline constexpr std::size_t kMaxWaypoints = 1000;
/// Consecutive waypoints closer than this (m) are the same point: a leg of zero length.
inline constexpr double kMinWaypointSpacing = 1e-6;

/// Reads a waypoints file: `x y` per line, metres, `#` comments and blank lines ignored. Only a
/// regular file of at most 1 MiB is read (a FIFO or device is refused without blocking).
/// @throws std::runtime_error naming the file and line number for a malformed line, more than
/// kMaxWaypoints waypoints or one that repeats the one before (naming both lines), or when
/// fewer than two waypoints are given.
std::vector<Eigen::Vector2d> readWaypoints(const std::string& path);

/// The pose a mission starts from: at the first waypoint, heading to the second.
/// @throws std::invalid_argument for fewer than two waypoints.
geometry::Pose2 startPose(const std::vector<Eigen::Vector2d>& waypoints);

}  // namespace p3dx::mission
