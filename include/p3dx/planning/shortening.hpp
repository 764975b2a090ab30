#pragma once
/// @file
/// Path shortening beyond shortenPath (path_planner.hpp): greedy line of sight over a densified
/// copy of the path, so that corners can be cut between the original vertices (close to an
/// any-angle path; the quadtree's centroid path alone cannot cut a corridor corner).

#include <vector>

#include <Eigen/Core>

#include "p3dx/map/config_space.hpp"

namespace p3dx::planning {

/// Inserts evenly spaced points on every segment so that consecutive points are at most
/// `max_spacing` (m) apart; original points are kept. Pure.
/// @throws std::invalid_argument for max_spacing <= 0.
std::vector<Eigen::Vector2d> densifyPath(const std::vector<Eigen::Vector2d>& path,
                                         double max_spacing);

/// shortenPath(cspace, densifyPath(path, max_spacing)): endpoints kept exactly, every output
/// segment free (when the input's segments are), never longer than the input.
/// @throws std::invalid_argument for max_spacing <= 0.
std::vector<Eigen::Vector2d> shortenPathDense(const map::ConfigSpace& cspace,
                                              const std::vector<Eigen::Vector2d>& path,
                                              double max_spacing = 0.1);

}  // namespace p3dx::planning
