#pragma once
/// @file
/// The figures of a run (p3report): map.png (reference, true, odometry and estimated paths over
/// the map), omega.png, v.png, sonar.png (ranges with the danger distances, beside omega) and
/// cross_track.png.

#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "p3dx/report/run_record.hpp"

namespace p3dx::report {

/// A map as a picture, lightened to draw paths over it.
struct MapImage {
  cv::Mat bgr;
  double resolution = 0;
  double origin_x = 0, origin_y = 0;
};

/// Reads a map as map::loadMap does (ROS map_server YAML, or a PGM/PNG image).
/// @throws map::MapError naming the file and the problem.
MapImage loadMapImage(const std::string& yaml_path);

/// The files written and the files that could not be written, in order.
struct FigureLog {
  std::vector<std::string> written;
  std::vector<std::string> failed;
};

/// Writes every figure of @p run into @p dir (which exists); @p map (may be null) is drawn
/// under the paths. Returns false when a figure could not be written (the others still are).
bool writeRunFigures(const RunRecord& run, const MapImage* map, const std::filesystem::path& dir,
                     FigureLog& log);

}  // namespace p3dx::report
