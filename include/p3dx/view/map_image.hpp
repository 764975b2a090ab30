#pragma once
/// @file
/// The occupancy map as the page draws it: a grayscale PNG (free white, occupied black,
/// unknown grey; row 0 at the top, as map_server images) and its placement in the world.

#include <string>

#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/view/view_model.hpp"

namespace p3dx::view {

/// The PNG bytes of @p grid. @throws std::runtime_error when it cannot be encoded.
std::string mapPng(const map::OccupancyGrid& grid);

/// Size, resolution and origin of @p grid (the origin's yaw is not drawn: ROS maps use 0).
MapInfo mapInfo(const map::OccupancyGrid& grid);

}  // namespace p3dx::view
