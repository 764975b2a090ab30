#include "p3dx/view/map_image.hpp"

#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace p3dx::view {

std::string mapPng(const map::OccupancyGrid& grid) {
  cv::Mat img(grid.height(), grid.width(), CV_8UC1);
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) {
      const map::CellState s = grid.at(c, r);
      img.at<unsigned char>(r, c) = s == map::CellState::kFree       ? 254
                                    : s == map::CellState::kOccupied ? 0
                                                                     : 205;
    }
  }
  std::vector<unsigned char> png;
  if (img.empty() || !cv::imencode(".png", img, png)) {
    throw std::runtime_error("view: the map cannot be encoded as PNG");
  }
  return std::string(png.begin(), png.end());
}

MapInfo mapInfo(const map::OccupancyGrid& grid) {
  MapInfo m;
  m.width = grid.width();
  m.height = grid.height();
  m.resolution = grid.resolution();
  m.origin_x = grid.origin().x;
  m.origin_y = grid.origin().y;
  return m;
}

}  // namespace p3dx::view
