#include "p3dx/localization/likelihood_field.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace p3dx::localization {

LikelihoodField::LikelihoodField(const map::OccupancyGrid& grid,
                                 const LikelihoodFieldParams& params)
    : params_(params),
      width_(grid.width()),
      height_(grid.height()),
      resolution_(grid.resolution()),
      inv_res_(1.0 / grid.resolution()),
      origin_x_(grid.origin().x),
      origin_y_(grid.origin().y),
      cos_(std::cos(grid.origin().theta)),
      sin_(std::sin(grid.origin().theta)) {
  if (width_ <= 0 || height_ <= 0) {
    throw std::invalid_argument("LikelihoodField: empty grid");
  }
  if (!(params.sigma_hit > 0.0)) {
    throw std::invalid_argument("LikelihoodField: sigma_hit must be > 0, got " +
                                std::to_string(params.sigma_hit));
  }
  if (!(params.max_dist > 0.0)) {
    throw std::invalid_argument("LikelihoodField: max_dist must be > 0, got " +
                                std::to_string(params.max_dist));
  }
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  // distanceTransform measures the distance to the nearest zero pixel: occupied cells are 0.
  cv::Mat mask(height_, width_, CV_8UC1);
  free_.assign(n, 0);
  bool any_occupied = false;
  for (int r = 0; r < height_; ++r) {
    auto* row = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < width_; ++c) {
      const map::CellState s = grid.at(c, r);
      row[c] = s == map::CellState::kOccupied ? 0 : 255;
      any_occupied = any_occupied || s == map::CellState::kOccupied;
      free_[static_cast<std::size_t>(r) * width_ + c] = s == map::CellState::kFree ? 1 : 0;
    }
  }
  dist_m_.assign(n, static_cast<float>(params.max_dist));
  if (any_occupied) {
    cv::Mat dist;
    cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    for (int r = 0; r < height_; ++r) {
      const float* row = dist.ptr<float>(r);
      for (int c = 0; c < width_; ++c) {
        const double d = std::min(static_cast<double>(row[c]) * resolution_, params.max_dist);
        dist_m_[static_cast<std::size_t>(r) * width_ + c] = static_cast<float>(d);
      }
    }
  }
  hit_.resize(n);
  const double inv_two_sigma2 = 1.0 / (2.0 * params.sigma_hit * params.sigma_hit);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = dist_m_[i];
    // Far from every wall (clamped) means "no wall explains this echo": likelihood 0, the
    // random term of the mixture takes over.
    hit_[i] = d >= params.max_dist ? 0.0f : static_cast<float>(std::exp(-d * d * inv_two_sigma2));
  }
}

double LikelihoodField::distance(int col, int row) const {
  if (col < 0 || row < 0 || col >= width_ || row >= height_) return params_.max_dist;
  return dist_m_[static_cast<std::size_t>(row) * width_ + col];
}

double LikelihoodField::distanceAt(const Eigen::Vector2d& p_world) const {
  const int idx = cellIndex(p_world.x(), p_world.y());
  return idx < 0 ? params_.max_dist : static_cast<double>(dist_m_[static_cast<std::size_t>(idx)]);
}

}  // namespace p3dx::localization
