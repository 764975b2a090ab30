#include "p3dx/localization/likelihood_field.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace p3dx::localization {

namespace {

// Per cell, the world-frame normal of the nearest reflector surface ((0, 0) for corners and
// specks) and its position. `mask` is 0 on reflector cells.
void computeNormals(const map::OccupancyGrid& grid, const cv::Mat& mask,
                    const LikelihoodFieldParams& params_, std::vector<float>& normal_x_,
                    std::vector<float>& normal_y_, std::vector<float>& wall_x_,
                    std::vector<float>& wall_y_) {
  const int width_ = grid.width();
  const int height_ = grid.height();
  const double cos_ = std::cos(grid.origin().theta);
  const double sin_ = std::sin(grid.origin().theta);
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  normal_x_.assign(n, 0.0f);
  normal_y_.assign(n, 0.0f);
  wall_x_.assign(n, 0.0f);
  wall_y_.assign(n, 0.0f);
  // Normal of every reflector cell from the principal axes of its occupied neighbourhood, in
  // grid (col, row) axes first.
  std::vector<float> occ_nx(n, 0.0f), occ_ny(n, 0.0f);
  const int w = std::max(1, params_.normal_window);
  // Surface cells: occupied with a 4-neighbour that is not; a wall's face is the set of its
  // surface cells exposed on the same side (thick walls have two faces).
  std::vector<std::uint8_t> surface(n, 0);
  auto occupied = [&](int c, int r) {
    return grid.inBounds(c, r) && mask.at<std::uint8_t>(r, c) == 0;
  };
  bool any = false;
  for (int r = 0; r < height_; ++r) {
    for (int c = 0; c < width_; ++c) {
      if (!occupied(c, r)) continue;
      any = true;
      const bool inner =
          occupied(c + 1, r) && occupied(c - 1, r) && occupied(c, r + 1) && occupied(c, r - 1);
      surface[static_cast<std::size_t>(r) * width_ + c] = inner ? 0 : 1;
    }
  }
  auto exposure = [&](int c, int r) {
    return grid.inBounds(c, r) ? surface[static_cast<std::size_t>(r) * width_ + c] : 0;
  };
  for (int r = 0; r < height_; ++r) {
    for (int c = 0; c < width_; ++c) {
      const int own = exposure(c, r);
      if (own == 0) continue;
      double sxx = 0.0, syy = 0.0, sxy = 0.0, sx = 0.0, sy = 0.0;
      int cnt = 0;
      for (int dr = -w; dr <= w; ++dr) {
        for (int dc = -w; dc <= w; ++dc) {
          // The same face only: the two faces of a thick wall are not one line.
          if ((exposure(c + dc, r + dr) & own) == 0) continue;
          sx += dc;
          sy += dr;
          sxx += dc * dc;
          syy += dr * dr;
          sxy += dc * dr;
          ++cnt;
        }
      }
      if (cnt < 3) continue;  // an isolated speck: echoes from anywhere
      const double mx = sx / cnt, my = sy / cnt;
      const double a = sxx / cnt - mx * mx, b = sxy / cnt - mx * my, d = syy / cnt - my * my;
      const double half_tr = 0.5 * (a + d);
      const double disc = std::sqrt(std::max(0.0, 0.25 * (a - d) * (a - d) + b * b));
      const double l_max = half_tr + disc, l_min = half_tr - disc;
      if (!(l_max > 0.0) || l_min / l_max > params_.corner_ratio) continue;  // corner
      // Wall direction: eigenvector of l_max; the normal is perpendicular to it.
      const double ang = 0.5 * std::atan2(2.0 * b, a - d);
      // Grid axes: col right (+x of the map frame), row down (-y): flip the row component.
      const double gx = -std::sin(ang), gy = std::cos(ang);
      const double mxn = gx, myn = -gy;  // map frame
      const std::size_t i = static_cast<std::size_t>(r) * width_ + c;
      occ_nx[i] = static_cast<float>(cos_ * mxn - sin_ * myn);  // world frame
      occ_ny[i] = static_cast<float>(sin_ * mxn + cos_ * myn);
    }
  }
  if (!any) return;
  // Every cell takes the normal of its nearest occupied cell (labels of the distance
  // transform; labels number the zero pixels in raster order).
  cv::Mat dist, labels;
  cv::distanceTransform(mask, dist, labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
  std::vector<std::size_t> label_cell(1, 0);
  for (int r = 0; r < height_; ++r) {
    const auto* row = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < width_; ++c) {
      if (row[c] == 0) label_cell.push_back(static_cast<std::size_t>(r) * width_ + c);
    }
  }
  for (int r = 0; r < height_; ++r) {
    const int* lrow = labels.ptr<int>(r);
    for (int c = 0; c < width_; ++c) {
      const int label = lrow[c];
      if (label <= 0 || static_cast<std::size_t>(label) >= label_cell.size()) continue;
      const std::size_t src = label_cell[static_cast<std::size_t>(label)];
      const std::size_t i = static_cast<std::size_t>(r) * width_ + c;
      normal_x_[i] = occ_nx[src];
      normal_y_[i] = occ_ny[src];
      const Eigen::Vector2d wp =
          grid.cellCenter(static_cast<int>(src % width_), static_cast<int>(src / width_));
      wall_x_[i] = static_cast<float>(wp.x());
      wall_y_[i] = static_cast<float>(wp.y());
    }
  }
}

}  // namespace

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
  if (!(params.unknown_weight > 0.0 && params.unknown_weight <= 1.0)) {
    throw std::invalid_argument("LikelihoodField: unknown_weight must be in (0, 1], got " +
                                std::to_string(params.unknown_weight));
  }
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  // distanceTransform measures the distance to the nearest zero pixel: reflector cells are 0.
  cv::Mat mask(height_, width_, CV_8UC1);
  // Built array by array, then packed into cells_.
  std::vector<std::uint8_t> state(n, 0), nearest_unknown;
  std::vector<float> dist_m, hit, normal_x, normal_y, wall_x, wall_y;
  bool any_occupied = false;
  for (int r = 0; r < height_; ++r) {
    auto* row = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < width_; ++c) {
      const map::CellState s = grid.at(c, r);
      const bool reflector = s == map::CellState::kOccupied ||
                             (s == map::CellState::kUnknown && params.unknown_reflects);
      row[c] = reflector ? 0 : 255;
      any_occupied = any_occupied || reflector;
      state[static_cast<std::size_t>(r) * width_ + c] = s == map::CellState::kFree ? kFreeCell
                                                        : s == map::CellState::kOccupied
                                                            ? kOccupiedCell
                                                            : kUnknownCell;
    }
  }
  dist_m.assign(n, static_cast<float>(params.max_dist));
  nearest_unknown.assign(n, 0);
  if (any_occupied) {
    // Outside the walls: the distance to the nearest occupied cell. Inside a thick wall: the
    // depth below its surface (distance to the nearest non-occupied cell minus one cell), so
    // that an end point deep inside a wall does not score as a hit on its surface (that made
    // the filter prefer poses that push the end points into the walls: a bias towards them).
    cv::Mat dist, depth;
    cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    cv::Mat inverted;
    cv::bitwise_not(mask, inverted);
    cv::distanceTransform(inverted, depth, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    for (int r = 0; r < height_; ++r) {
      const float* row = dist.ptr<float>(r);
      const float* drow = depth.ptr<float>(r);
      const auto* mrow = mask.ptr<std::uint8_t>(r);
      for (int c = 0; c < width_; ++c) {
        const double cells = mrow[c] == 0 ? std::max(0.0, static_cast<double>(drow[c]) - 1.0)
                                          : static_cast<double>(row[c]);
        const double d = std::min(cells * resolution_, params.max_dist);
        dist_m[static_cast<std::size_t>(r) * width_ + c] = static_cast<float>(d);
      }
    }
    // Which reflector explains a cell: a wall when an occupied cell is (about) as near as the
    // nearest reflector, else unknown space. Measured against the occupied cells alone, so
    // that the unknown band behind a thin wall (end points a little too long) counts as the
    // wall, and unknown weighting does not push end points in front of walls.
    if (params.unknown_reflects) {
      cv::Mat occ_mask(height_, width_, CV_8UC1), occ_dist;
      bool any_wall = false;
      for (int r = 0; r < height_; ++r) {
        auto* row = occ_mask.ptr<std::uint8_t>(r);
        for (int c = 0; c < width_; ++c) {
          const bool wall = grid.at(c, r) == map::CellState::kOccupied;
          row[c] = wall ? 0 : 255;
          any_wall = any_wall || wall;
        }
      }
      if (any_wall) {
        cv::distanceTransform(occ_mask, occ_dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
      }
      for (int r = 0; r < height_; ++r) {
        const float* orow = any_wall ? occ_dist.ptr<float>(r) : nullptr;
        for (int c = 0; c < width_; ++c) {
          const std::size_t i = static_cast<std::size_t>(r) * width_ + c;
          const double to_wall = orow != nullptr ? orow[c] * resolution_ : 1e300;
          nearest_unknown[i] = to_wall > dist_m[i] + 1.5 * resolution_ ? 1 : 0;
        }
      }
    }
  }
  computeNormals(grid, mask, params_, normal_x, normal_y, wall_x, wall_y);
  hit.resize(n);
  const double inv_two_sigma2 = 1.0 / (2.0 * params.sigma_hit * params.sigma_hit);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = dist_m[i];
    // Far from every wall (clamped) means "no wall explains this echo": likelihood 0, the
    // random term of the mixture takes over.
    const double scale = nearest_unknown[i] != 0 ? params.unknown_weight : 1.0;
    hit[i] =
        d >= params.max_dist ? 0.0f : static_cast<float>(scale * std::exp(-d * d * inv_two_sigma2));
  }
  cells_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    FieldCell& k = cells_[i];
    k.hit = hit[i];
    k.dist = dist_m[i];
    if (!normal_x.empty()) {  // world frame -> grid coordinates (v runs down the rows)
      const double nx = normal_x[i], ny = normal_y[i];
      k.normal_u = static_cast<float>(cos_ * nx + sin_ * ny);
      k.normal_v = static_cast<float>(-(-sin_ * nx + cos_ * ny));
      const double dx = wall_x[i] - origin_x_, dy = wall_y[i] - origin_y_;
      k.wall_u = static_cast<float>((cos_ * dx + sin_ * dy) * inv_res_);
      k.wall_v = static_cast<float>(height_ - (-sin_ * dx + cos_ * dy) * inv_res_);
    }
    k.state = state[i];
    k.nearest_unknown = nearest_unknown[i];
    k.has_wall = dist_m[i] < params.max_dist ? 1 : 0;
  }
}

std::vector<std::int32_t> LikelihoodField::freeCells(double clearance) const {
  std::vector<std::int32_t> cells;
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    if (cells_[i].state == kFreeCell && cells_[i].dist >= clearance) {
      cells.push_back(static_cast<std::int32_t>(i));
    }
  }
  return cells;
}

double LikelihoodField::distance(int col, int row) const {
  if (col < 0 || row < 0 || col >= width_ || row >= height_) return params_.max_dist;
  return cells_[static_cast<std::size_t>(row) * width_ + col].dist;
}

double LikelihoodField::distanceAt(const Eigen::Vector2d& p_world) const {
  const int idx = cellIndex(p_world.x(), p_world.y());
  return idx < 0 ? params_.max_dist
                 : static_cast<double>(cells_[static_cast<std::size_t>(idx)].dist);
}

}  // namespace p3dx::localization
