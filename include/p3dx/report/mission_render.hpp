#pragma once
/// @file
/// The picture of a planned mission (p3plan --render): a PNG of the map, the quadtree, the raw
/// path, the trajectory coloured by speed and the waypoints, with a scale bar and a legend.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "p3dx/map/config_space.hpp"
#include "p3dx/mission/mission.hpp"
#include "p3dx/planning/quadtree.hpp"

namespace p3dx::report {

/// What to draw.
struct RenderInput {
  const map::ConfigSpace* cspace = nullptr;
  const mission::MissionResult* result = nullptr;
  const std::vector<Eigen::Vector2d>* waypoints = nullptr;
  const planning::Quadtree* tree = nullptr;  ///< nullptr: no leaves drawn
  std::string title;
  double cruise_speed = 0.3;  ///< m/s, top of the speed colour scale
};

/// Renders and writes the PNG. @throws std::runtime_error naming the file if it cannot be
/// written.
void renderMission(const RenderInput& in, const std::string& png_path);

}  // namespace p3dx::report
