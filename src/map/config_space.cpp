#include "p3dx/map/config_space.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace p3dx::map {

ConfigSpace::ConfigSpace(OccupancyGrid grid, const ConfigSpaceParams& params)
    : grid_(std::move(grid)), params_(params) {
  if (!(params.robot_radius >= 0.0) || !(params.margin >= 0.0)) {
    throw MapError("configuration space: robot_radius and margin must be >= 0");
  }
  const int w = grid_.width();
  const int h = grid_.height();
  // One pixel of non-free border: outside the map counts as an obstacle.
  cv::Mat src(h + 2, w + 2, CV_8U, cv::Scalar(0));
  for (int r = 0; r < h; ++r) {
    auto* p = src.ptr<std::uint8_t>(r + 1);
    for (int c = 0; c < w; ++c) p[c + 1] = grid_.at(c, r) == CellState::kFree ? 255 : 0;
  }
  cv::Mat dist;
  cv::distanceTransform(src, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  clearance_m_.resize(static_cast<std::size_t>(w) * h);
  free_.resize(clearance_m_.size());
  const double res = grid_.resolution();
  const double need = inflation();
  for (int r = 0; r < h; ++r) {
    const float* d = dist.ptr<float>(r + 1);
    for (int c = 0; c < w; ++c) {
      // The transform measures centre to centre; the obstacle cell's near edge is half a cell
      // closer, so subtract it: clearance never overstates the room the robot has.
      const double cl = std::max(0.0, (static_cast<double>(d[c + 1]) - 0.5) * res);
      const std::size_t i = static_cast<std::size_t>(r) * w + c;
      clearance_m_[i] = static_cast<float>(cl);
      free_[i] = (grid_.at(c, r) == CellState::kFree && cl >= need) ? 1 : 0;
    }
  }
}

double ConfigSpace::clearance(int col, int row) const {
  if (!grid_.inBounds(col, row)) return 0.0;
  return clearance_m_[static_cast<std::size_t>(row) * grid_.width() + col];
}

double ConfigSpace::clearanceAt(const Eigen::Vector2d& p_world) const {
  int c = 0;
  int r = 0;
  if (!grid_.worldToCell(p_world, c, r)) return 0.0;
  return clearance(c, r);
}

double ConfigSpace::clearanceInterpolated(const Eigen::Vector2d& p_world) const {
  const Eigen::Vector2d uv = grid_.worldToGrid(p_world) - Eigen::Vector2d(0.5, 0.5);
  const double fu = std::floor(uv.x());
  const double fv = std::floor(uv.y());
  const int c0 = static_cast<int>(fu);
  const int r0 = static_cast<int>(fv);
  const double a = uv.x() - fu;
  const double b = uv.y() - fv;
  const double v00 = clearance(c0, r0);
  const double v10 = clearance(c0 + 1, r0);
  const double v01 = clearance(c0, r0 + 1);
  const double v11 = clearance(c0 + 1, r0 + 1);
  return (1 - a) * (1 - b) * v00 + a * (1 - b) * v10 + (1 - a) * b * v01 + a * b * v11;
}

bool ConfigSpace::isFree(int col, int row) const {
  if (!grid_.inBounds(col, row)) return false;
  return free_[static_cast<std::size_t>(row) * grid_.width() + col] != 0;
}

bool ConfigSpace::isFreeAt(const Eigen::Vector2d& p_world) const {
  int c = 0;
  int r = 0;
  if (!grid_.worldToCell(p_world, c, r)) return false;
  return isFree(c, r);
}

bool ConfigSpace::segmentFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const double len = (b - a).norm();
  const double step = 0.5 * grid_.resolution();
  const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
  for (int i = 0; i <= n; ++i) {
    if (!isFreeAt(a + (b - a) * (static_cast<double>(i) / n))) return false;
  }
  return true;
}

}  // namespace p3dx::map
