#include "p3dx/view/map_image.hpp"

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "p3dx/image/png.hpp"

namespace p3dx::view {

std::string mapPng(const map::OccupancyGrid& grid) {
  std::vector<std::uint8_t> img(grid.cells().size());
  for (std::size_t i = 0; i < img.size(); ++i) {
    const map::CellState s = grid.cells()[i];
    img[i] = s == map::CellState::kFree ? 254 : s == map::CellState::kOccupied ? 0 : 205;
  }
  std::vector<std::uint8_t> png;
  try {
    png = image::encodePng(img.data(), grid.width(), grid.height(), 1);
  } catch (const image::PngError&) {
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
