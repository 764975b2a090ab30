#include "p3dx/report/mission_render.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "p3dx/image/png.hpp"
#include "p3dx/io/files.hpp"
#include "p3dx/io/module.hpp"

#include "mission_draw.hpp"

namespace p3dx::report {

void renderMission(const RenderInput& in, const std::string& png_path) {
  namespace md = mission_draw;
  const map::OccupancyGrid& grid = in.cspace->grid();
  const int w = grid.width();
  const int h = grid.height();
  md::Scene scene;
  scene.width = w;
  scene.height = h;
  scene.resolution = grid.resolution();
  // Native-resolution base: map states, inflation zone, free leaves.
  scene.base_bgr.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  const std::vector<std::uint8_t>& free = in.cspace->freeMask();
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const std::size_t i =
          static_cast<std::size_t>(r) * static_cast<std::size_t>(w) + static_cast<std::size_t>(c);
      std::array<std::uint8_t, 3> px = md::kFree;
      switch (grid.at(c, r)) {
        case map::CellState::kOccupied:
          px = md::kOccupied;
          break;
        case map::CellState::kUnknown:
          px = md::kUnknown;
          break;
        case map::CellState::kFree:
          px = free[i] ? md::kFree : md::kInflated;
          break;
      }
      std::copy(px.begin(), px.end(), scene.base_bgr.begin() + static_cast<std::ptrdiff_t>(3 * i));
    }
  }
  if (in.tree != nullptr) {
    scene.tree = true;
    for (const planning::QuadLeaf& leaf : in.tree->leaves()) {
      if (!leaf.free) continue;
      scene.free_leaves.push_back({leaf.col, leaf.row, leaf.size});
      const int c1 = std::min(leaf.col + leaf.size, w);
      const int r1 = std::min(leaf.row + leaf.size, h);
      for (int r = std::max(leaf.row, 0); r < r1; ++r) {
        for (int c = std::max(leaf.col, 0); c < c1; ++c) {
          const std::size_t i = static_cast<std::size_t>(r) * static_cast<std::size_t>(w) +
                                static_cast<std::size_t>(c);
          std::copy(md::kFreeLeaf.begin(), md::kFreeLeaf.end(),
                    scene.base_bgr.begin() + static_cast<std::ptrdiff_t>(3 * i));
        }
      }
    }
  }
  const mission::MissionResult& res = *in.result;
  for (const Eigen::Vector2d& p : res.raw_path) scene.raw_path.push_back(grid.worldToGrid(p));
  for (const trajectory::Sample& s : res.trajectory) {
    scene.trajectory.push_back(grid.worldToGrid({s.x, s.y}));
    scene.speed.push_back(s.v);
  }
  // Waypoints; coincident ones share a marker ("3/12").
  const std::vector<Eigen::Vector2d>& wps = *in.waypoints;
  std::vector<bool> done(wps.size(), false);
  for (std::size_t i = 0; i < wps.size(); ++i) {
    if (done[i]) continue;
    std::string label = std::to_string(i + 1);
    for (std::size_t j = i + 1; j < wps.size(); ++j) {
      if (!done[j] && (wps[j] - wps[i]).norm() < 0.2) {
        done[j] = true;
        label += "/" + std::to_string(j + 1);
      }
    }
    scene.waypoints.push_back(grid.worldToGrid(wps[i]));
    scene.waypoint_labels.push_back(label);
  }
  scene.title = in.title;
  scene.cruise_speed = in.cruise_speed;

  const io::ModuleLocation where P3DX_MISSION_DRAW_MODULE;
  const auto draw = reinterpret_cast<md::Draw>(
      io::moduleSymbol(where, md::kDrawSymbol, "the picture of a mission (--render)"));
  md::Picture picture;
  draw(scene, picture);
  std::vector<std::uint8_t> png;
  try {
    png = image::encodePng(picture.bgr.data(), picture.width, picture.height, 3, true);
  } catch (const image::PngError& e) {
    throw std::runtime_error(png_path + ": cannot encode the render (" + e.what() + ")");
  }
  if (png.empty()) throw std::runtime_error(png_path + ": cannot encode the render");
  // A full disk or a closed pipe is an error, and never leaves half a PNG (docs/robustness.md).
  io::writeFileAtomic(png_path, {reinterpret_cast<const char*>(png.data()), png.size()});
}

}  // namespace p3dx::report
