#pragma once
/// @file
/// The likelihood field of a range sensor over an occupancy grid (Thrun, Burgard, Fox,
/// "Probabilistic Robotics", 2005, sec. 6.4): for every cell, the distance to the nearest
/// reflector surface (outside: to the nearest reflector cell; inside thick walls: the depth),
/// computed once with a Euclidean distance transform, and the Gaussian hit likelihood of that
/// distance. Reflectors are the OCCUPIED cells and, with `unknown_reflects`, the UNKNOWN cells:
/// on a scan-built map unknown space next to free space is what the scan did not resolve
/// (unexplored rooms, glass, clutter, speckle), and a sonar does get echoes from it; an echo
/// whose nearest reflector is unknown scores `unknown_weight` times a wall's (docs/localization.md,
/// "Unknown space"). Sonar specular reflection (a wall seen at a grazing angle does not echo) is
/// modelled by storing, per cell, the surface normal of the nearest wall (the principal axis of the
/// occupied cells around it, world frame), so that the filter can discount end points on walls the
/// beam meets at a grazing angle.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "p3dx/map/occupancy_grid.hpp"

namespace p3dx::localization {

/// Parameters of the likelihood field.
struct LikelihoodFieldParams {
  double sigma_hit = 0.08;  ///< m, std of the hit Gaussian around the nearest wall
  double max_dist = 1.0;    ///< m, distances are clamped to this (AMCL laser_likelihood_max_dist)
  /// Half-size (cells) of the window over which a wall's direction is estimated (principal
  /// axis of the occupied cells around it).
  int normal_window = 2;
  /// Occupied patterns whose eigenvalue ratio (small / large) exceeds this are corners or
  /// clutter: they echo from every direction (no normal).
  double corner_ratio = 0.2;
  /// Unknown cells are reflectors too (false: only occupied cells, unknown is transparent).
  bool unknown_reflects = true;
  /// Hit likelihood factor of a cell whose nearest reflector is unknown, (0, 1].
  double unknown_weight = 0.5;
};

/// Distance to the nearest occupied cell and hit likelihood per cell. Immutable after
/// construction; thread-safe to read; lookups are O(1), allocation-free and real-time safe.
class LikelihoodField {
 public:
  /// Builds the field (one distance transform). A grid without occupied cells gives max_dist
  /// everywhere.
  /// @throws std::invalid_argument for an empty grid, non-positive sigma_hit / max_dist or an
  /// unknown_weight outside (0, 1].
  LikelihoodField(const map::OccupancyGrid& grid, const LikelihoodFieldParams& params);

  const LikelihoodFieldParams& params() const { return params_; }
  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }

  /// Distance (m) from the cell centre to the nearest reflector cell centre, clamped to
  /// max_dist; for a reflector cell its depth below the surface (0 on the surface, one
  /// resolution per cell deeper); max_dist outside the map.
  double distance(int col, int row) const;
  /// distance() of the cell holding a world point (nearest-cell lookup).
  double distanceAt(const Eigen::Vector2d& p_world) const;
  /// exp(-d^2 / (2 sigma_hit^2)) of the cell holding a world point (x, y in metres), times
  /// unknown_weight when the nearest reflector is unknown; 0 when d = max_dist (outside the
  /// map, or far from any reflector). Hot path of the particle filter.
  double hitLikelihoodAt(double x, double y) const {
    const int idx = cellIndex(x, y);
    return idx < 0 ? 0.0 : static_cast<double>(hit_[static_cast<std::size_t>(idx)]);
  }
  /// Unit normal (nx, ny) of the wall surface nearest to cell `idx` (sign arbitrary); (0, 0)
  /// at corners, clutter and far from walls (any incidence echoes). Precondition: idx valid.
  void nearestNormal(int idx, double& nx, double& ny) const {
    nx = normal_x_[static_cast<std::size_t>(idx)];
    ny = normal_y_[static_cast<std::size_t>(idx)];
  }
  /// World position (wx, wy) of the centre of the reflector cell nearest to cell `idx`; false
  /// when there is none within max_dist. Precondition: idx valid.
  bool nearestWall(int idx, double& wx, double& wy) const {
    const auto i = static_cast<std::size_t>(idx);
    if (!(dist_m_[i] < params_.max_dist)) return false;
    wx = wall_x_[i];
    wy = wall_y_[i];
    return true;
  }
  /// Hit likelihood of cell `idx` (precondition: idx valid).
  double hitLikelihood(int idx) const { return hit_[static_cast<std::size_t>(idx)]; }

  /// True when the cell holding the world point is in the map and free (not occupied, not
  /// unknown): where a robot centre can be.
  bool isFreeAt(double x, double y) const {
    const int idx = cellIndex(x, y);
    return idx >= 0 && state_[static_cast<std::size_t>(idx)] == kFreeCell;
  }
  /// distance() of cell `idx` (precondition: idx valid).
  double distanceOfCell(int idx) const { return dist_m_[static_cast<std::size_t>(idx)]; }
  /// True when cell `idx` is occupied (precondition: idx valid).
  bool isOccupied(int idx) const { return state_[static_cast<std::size_t>(idx)] == kOccupiedCell; }
  /// True when cell `idx` is explained by unknown space rather than a wall: no occupied cell
  /// about as near as its nearest reflector (precondition: idx valid).
  bool nearestIsUnknown(int idx) const { return nearest_unknown_[static_cast<std::size_t>(idx)]; }

  /// Row-major indices of the free cells whose distance() to every reflector is at least
  /// `clearance` m: where a robot's centre can be (global localization, recovery particles).
  std::vector<std::int32_t> freeCells(double clearance) const;
  /// World position (x, y) of the centre of cell `idx` (precondition: idx valid).
  void cellCenter(int idx, double& x, double& y) const {
    const double u = (idx % width_ + 0.5) * resolution_;
    const double v = (height_ - idx / width_ - 0.5) * resolution_;
    x = origin_x_ + cos_ * u - sin_ * v;
    y = origin_y_ + sin_ * u + cos_ * v;
  }

  /// Row-major index of the cell holding (x, y) (row 0 at the top, as OccupancyGrid), or -1
  /// outside the map.
  int cellIndex(double x, double y) const {
    const double dx = x - origin_x_;
    const double dy = y - origin_y_;
    const double u = (cos_ * dx + sin_ * dy) * inv_res_;
    const double v = static_cast<double>(height_) - (-sin_ * dx + cos_ * dy) * inv_res_;
    if (!(u >= 0.0 && v >= 0.0 && u < width_ && v < height_)) return -1;
    return static_cast<int>(v) * width_ + static_cast<int>(u);
  }

 private:
  LikelihoodFieldParams params_;
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 0.05;
  double inv_res_ = 20.0;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  double cos_ = 1.0;
  double sin_ = 0.0;
  std::vector<float> dist_m_;  // row-major, clamped
  std::vector<float> hit_;     // row-major, Gaussian of dist
  static constexpr std::uint8_t kUnknownCell = 0;
  static constexpr std::uint8_t kFreeCell = 1;
  static constexpr std::uint8_t kOccupiedCell = 2;
  std::vector<std::uint8_t> state_;            // row-major: kUnknownCell, kFreeCell, kOccupiedCell
  std::vector<std::uint8_t> nearest_unknown_;  // row-major, 1: the nearest reflector is unknown
  std::vector<float> normal_x_;  // row-major, normal of the nearest wall ((0, 0): none)
  std::vector<float> normal_y_;
  std::vector<float> wall_x_;  // row-major, world position of the nearest reflector cell
  std::vector<float> wall_y_;
};

}  // namespace p3dx::localization
