#include "p3dx/avoidance/local_layer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace p3dx::avoidance {

LocalLayer::LocalLayer(const LocalLayerParams& params, const map::ConfigSpace* map)
    : params_(params), map_(map) {
  if (!(params_.size > 0.0) || !(params_.resolution > 0.0) || params_.resolution > params_.size) {
    throw std::invalid_argument("LocalLayer: size and resolution must be > 0, resolution <= size");
  }
  n_ = static_cast<int>(std::ceil(params_.size / params_.resolution));
  cells_.assign(static_cast<std::size_t>(n_) * n_, Cell{});
  scratch_.assign(cells_.size(), Cell{});
  origin_ = Eigen::Vector2d(-0.5 * n_ * params_.resolution, -0.5 * n_ * params_.resolution);
}

void LocalLayer::clear() {
  std::fill(cells_.begin(), cells_.end(), Cell{});
}

void LocalLayer::recenter(const Eigen::Vector2d& center) {
  const double res = params_.resolution;
  const double half = 0.5 * n_ * res;
  const Eigen::Vector2d mid = origin_ + Eigen::Vector2d(half, half);
  if ((center - mid).cwiseAbs().maxCoeff() < 0.25 * half) return;
  // Shift by whole cells so the kept cells stay aligned.
  const int dc = static_cast<int>(std::lround((center.x() - mid.x()) / res));
  const int dr = static_cast<int>(std::lround((center.y() - mid.y()) / res));
  std::fill(scratch_.begin(), scratch_.end(), Cell{});
  for (int r = 0; r < n_; ++r) {
    const int src_r = r + dr;
    if (src_r < 0 || src_r >= n_) continue;
    for (int c = 0; c < n_; ++c) {
      const int src_c = c + dc;
      if (src_c < 0 || src_c >= n_) continue;
      scratch_[static_cast<std::size_t>(r) * n_ + c] =
          cells_[static_cast<std::size_t>(src_r) * n_ + src_c];
    }
  }
  cells_.swap(scratch_);
  origin_ += Eigen::Vector2d(dc * res, dr * res);
}

bool LocalLayer::cellOf(const Eigen::Vector2d& p, int& col, int& row) const {
  const double u = (p.x() - origin_.x()) / params_.resolution;
  const double v = (p.y() - origin_.y()) / params_.resolution;
  if (!(u >= 0.0 && v >= 0.0 && u < n_ && v < n_)) return false;
  col = static_cast<int>(u);
  row = static_cast<int>(v);
  return true;
}

bool LocalLayer::marked(const Cell& c, double now_s) const {
  if (c.last_hit < 0.0f) return false;
  const double last = epoch_ + c.last_hit;
  if (now_s - last < params_.fade_time) return true;
  return c.last_hit - c.first_hit >= params_.static_time;
}

bool LocalLayer::explained(const Eigen::Vector2d& p) const {
  return map_ != nullptr && map_->clearanceAt(p) <= params_.map_tolerance;
}

void LocalLayer::addReading(const geometry::Pose2& sensor, double range_m, double no_echo_range,
                            double stamp_s) {
  if (!std::isfinite(range_m) || range_m <= 0.0) return;
  if (!have_epoch_) {
    epoch_ = stamp_s;
    have_epoch_ = true;
  }
  const float t = static_cast<float>(stamp_s - epoch_);
  const double res = params_.resolution;
  const Eigen::Vector2d o(sensor.x, sensor.y);
  const bool echo = range_m < no_echo_range;
  // Free space seen: the central part of the cone, short of the echo by more than a cell's
  // diagonal (so clearing never touches a cell the same echo marks).
  const double clear_to = echo ? std::min(range_m, params_.max_range) - 1.5 * res
                               : std::min(params_.clear_range, params_.max_range);
  if (clear_to > 0.0) {
    const int n_r = static_cast<int>(std::ceil(clear_to / (0.5 * res)));
    for (int i = 1; i <= n_r; ++i) {
      const double r = clear_to * i / n_r;
      if (r < params_.blind_range) continue;
      const int n_a =
          1 + 2 * static_cast<int>(std::ceil(r * params_.clear_half_angle / (0.5 * res)));
      for (int j = 0; j < n_a; ++j) {
        const double a =
            sensor.theta +
            (n_a == 1 ? 0.0
                      : -params_.clear_half_angle + 2.0 * params_.clear_half_angle * j / (n_a - 1));
        int c, rr;
        if (!cellOf(o + r * Eigen::Vector2d(std::cos(a), std::sin(a)), c, rr)) continue;
        cells_[static_cast<std::size_t>(rr) * n_ + c] = Cell{};
      }
    }
  }
  if (!echo || range_m > params_.max_range) return;
  // The echo's arc: explained by the map if any of it lies on a map obstacle; else its central
  // part is marked (local_layer.hpp).
  const int n_a = 1 + 2 * static_cast<int>(std::ceil(range_m * params_.half_angle / (0.5 * res)));
  auto offset = [&](int j) {  // from the sonar's axis, rad
    return n_a == 1 ? 0.0 : -params_.half_angle + 2.0 * params_.half_angle * j / (n_a - 1);
  };
  auto arcPoint = [&](int j) {
    const double a = sensor.theta + offset(j);
    return Eigen::Vector2d(o + range_m * Eigen::Vector2d(std::cos(a), std::sin(a)));
  };
  for (int j = 0; j < n_a; ++j) {
    if (explained(arcPoint(j))) return;
  }
  for (int j = 0; j < n_a; ++j) {
    if (std::abs(offset(j)) > params_.clear_half_angle + 1e-9) continue;
    int c, rr;
    if (!cellOf(arcPoint(j), c, rr)) continue;
    Cell& cell = cells_[static_cast<std::size_t>(rr) * n_ + c];
    // A cell that had faded starts a new history.
    if (!marked(cell, stamp_s)) cell.first_hit = t;
    cell.last_hit = t;
  }
}

void LocalLayer::markStatic(const Eigen::Vector2d& p, double stamp_s) {
  if (!have_epoch_) {
    epoch_ = stamp_s;
    have_epoch_ = true;
  }
  int c, r;
  if (!cellOf(p, c, r)) return;
  Cell& cell = cells_[static_cast<std::size_t>(r) * n_ + c];
  cell.last_hit = static_cast<float>(stamp_s - epoch_);
  cell.first_hit = cell.last_hit - static_cast<float>(params_.static_time);
}

bool LocalLayer::occupied(const Eigen::Vector2d& p, double now_s) const {
  int c, r;
  if (!cellOf(p, c, r)) return false;
  return marked(cells_[static_cast<std::size_t>(r) * n_ + c], now_s);
}

bool LocalLayer::fresh(const Eigen::Vector2d& p, double now_s) const {
  int c, r;
  if (!cellOf(p, c, r)) return false;
  const Cell& cell = cells_[static_cast<std::size_t>(r) * n_ + c];
  return marked(cell, now_s) && cell.last_hit - cell.first_hit < params_.static_time;
}

void LocalLayer::occupiedCells(double now_s, std::vector<Eigen::Vector2d>& out) const {
  out.clear();
  const double res = params_.resolution;
  for (int r = 0; r < n_; ++r) {
    for (int c = 0; c < n_; ++c) {
      if (marked(cells_[static_cast<std::size_t>(r) * n_ + c], now_s)) {
        out.emplace_back(origin_.x() + (c + 0.5) * res, origin_.y() + (r + 0.5) * res);
      }
    }
  }
}

std::size_t LocalLayer::cellsNear(const Eigen::Vector2d& center, double radius, double now_s,
                                  Eigen::Vector2d* out, std::size_t capacity) const {
  const double res = params_.resolution;
  const int c0 =
      std::max(0, static_cast<int>(std::floor((center.x() - radius - origin_.x()) / res)));
  const int r0 =
      std::max(0, static_cast<int>(std::floor((center.y() - radius - origin_.y()) / res)));
  const int c1 =
      std::min(n_ - 1, static_cast<int>(std::floor((center.x() + radius - origin_.x()) / res)));
  const int r1 =
      std::min(n_ - 1, static_cast<int>(std::floor((center.y() + radius - origin_.y()) / res)));
  std::size_t n = 0;
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1 && n < capacity; ++c) {
      if (!marked(cells_[static_cast<std::size_t>(r) * n_ + c], now_s)) continue;
      const Eigen::Vector2d p(origin_.x() + (c + 0.5) * res, origin_.y() + (r + 0.5) * res);
      if ((p - center).squaredNorm() <= radius * radius) out[n++] = p;
    }
  }
  return n;
}

}  // namespace p3dx::avoidance
