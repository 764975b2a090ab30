#pragma once
// The mission picture's drawing (OpenCV), built as a module (libp3dx_report_mission_draw.so,
// p3dx/io/module.hpp) that renderMission loads on first use: OpenCV's libraries cost every
// start of p3plan about 4 ms of dynamic linking, and most runs draw nothing. The module has no
// p3dx code: renderMission hands it the scene in map pixels and encodes the picture itself.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace p3dx::report::mission_draw {

/// What the picture shows, in the map's pixel coordinates (u along columns, v down the rows).
struct Scene {
  int width = 0;  ///< map px
  int height = 0;
  double resolution = 0.05;            ///< m/px, for the scale bar
  std::vector<std::uint8_t> base_bgr;  ///< width x height BGR: states, inflation, free leaves
  bool tree = false;                   ///< a quadtree was given (its leaves in the legend)
  std::vector<std::array<int, 3>> free_leaves;  ///< col, row, size (px) of each free leaf
  std::vector<Eigen::Vector2d> raw_path;        ///< the planner's path
  std::vector<Eigen::Vector2d> trajectory;      ///< the samples' positions
  std::vector<double> speed;                    ///< per sample, m/s
  std::vector<Eigen::Vector2d> waypoints;       ///< one marker each
  std::vector<std::string> waypoint_labels;     ///< "3" or "3/12" (coincident ones)
  std::string title;
  double cruise_speed = 0.3;  ///< m/s, top of the speed colour scale
};

/// The drawn picture, BGR, row-major without padding.
struct Picture {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> bgr;
};

// The base's colours (BGR), filled in by renderMission, listed in the legend by the module.
inline constexpr std::array<std::uint8_t, 3> kFree{255, 255, 255};
inline constexpr std::array<std::uint8_t, 3> kOccupied{0, 0, 0};
inline constexpr std::array<std::uint8_t, 3> kUnknown{150, 150, 150};
inline constexpr std::array<std::uint8_t, 3> kInflated{215, 215, 250};  // free, too close
inline constexpr std::array<std::uint8_t, 3> kFreeLeaf{222, 245, 222};  // free quadtree leaf

/// The module's entry point (extern "C", found by name).
using Draw = void (*)(const Scene& scene, Picture& out);
inline constexpr const char* kDrawSymbol = "p3dx_draw_mission";

}  // namespace p3dx::report::mission_draw
