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

#include "p3dx/io/memory.hpp"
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

/// Everything the particle filter reads about one cell, packed in one record (32 bytes, two per
/// cache line) so that a ray's end point costs one memory access rather than one per array.
/// Directions and positions are in grid coordinates (u: columns, v: rows from the top, in cells;
/// LikelihoodField::GridPose), where the filter's rays end.
struct FieldCell {
  float hit = 0.0f;       ///< hit likelihood (see LikelihoodField::hitLikelihoodAt)
  float dist = 0.0f;      ///< m, distance to the nearest reflector (depth inside), clamped
  float normal_u = 0.0f;  ///< unit normal of the nearest reflector face ((0, 0): none)
  float normal_v = 0.0f;
  float wall_u = 0.0f;  ///< grid position of the nearest reflector cell's centre
  float wall_v = 0.0f;
  std::uint8_t state = 0;            ///< LikelihoodField::kUnknownCell, kFreeCell, kOccupiedCell
  std::uint8_t nearest_unknown = 0;  ///< 1: the nearest reflector is unknown space
  std::uint8_t has_wall = 0;         ///< 1: a reflector lies within max_dist (wall_x/y valid)
  std::uint8_t reflector = 0;        ///< 1: the cell is a reflector (its own nearest one)
  std::uint8_t has_normal = 0;       ///< 1: normal_u, normal_v are not (0, 0)
  std::uint8_t pad[3] = {};
};
static_assert(sizeof(FieldCell) == 32, "FieldCell: one half cache line");

/// Distance to the nearest occupied cell and hit likelihood per cell. Immutable after
/// construction; thread-safe to read; lookups are O(1), allocation-free and real-time safe.
class LikelihoodField {
 public:
  static constexpr std::uint8_t kUnknownCell = 0;  ///< FieldCell::state values
  static constexpr std::uint8_t kFreeCell = 1;
  static constexpr std::uint8_t kOccupiedCell = 2;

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
    return idx < 0 ? 0.0 : static_cast<double>(cells_[static_cast<std::size_t>(idx)].hit);
  }
  /// Unit normal (nx, ny) of the wall surface nearest to cell `idx` (sign arbitrary); (0, 0)
  /// at corners, clutter and far from walls (any incidence echoes). Precondition: idx valid.
  void nearestNormal(int idx, double& nx, double& ny) const {
    const FieldCell& k = cells_[static_cast<std::size_t>(idx)];
    const double mx = k.normal_u, my = -k.normal_v;  // map frame
    nx = cos_ * mx - sin_ * my;
    ny = sin_ * mx + cos_ * my;
  }
  /// World position (wx, wy) of the centre of the reflector cell nearest to cell `idx`; false
  /// when there is none within max_dist. Precondition: idx valid.
  bool nearestWall(int idx, double& wx, double& wy) const {
    const FieldCell& k = cells_[static_cast<std::size_t>(idx)];
    if (k.has_wall == 0) return false;
    const double mx = k.wall_u * resolution_, my = (height_ - k.wall_v) * resolution_;
    wx = origin_x_ + cos_ * mx - sin_ * my;
    wy = origin_y_ + sin_ * mx + cos_ * my;
    return true;
  }
  /// Hit likelihood of cell `idx` (precondition: idx valid).
  double hitLikelihood(int idx) const { return cells_[static_cast<std::size_t>(idx)].hit; }
  /// The packed record of cell `idx` (precondition: idx valid). Hot path of the filter.
  const FieldCell& cell(int idx) const { return cells_[static_cast<std::size_t>(idx)]; }

  /// True when the cell holding the world point is in the map and free (not occupied, not
  /// unknown): where a robot centre can be.
  bool isFreeAt(double x, double y) const {
    const int idx = cellIndex(x, y);
    return idx >= 0 && cells_[static_cast<std::size_t>(idx)].state == kFreeCell;
  }
  /// distance() of cell `idx` (precondition: idx valid).
  double distanceOfCell(int idx) const { return cells_[static_cast<std::size_t>(idx)].dist; }
  /// True when cell `idx` is occupied (precondition: idx valid).
  bool isOccupied(int idx) const {
    return cells_[static_cast<std::size_t>(idx)].state == kOccupiedCell;
  }
  /// True when cell `idx` is explained by unknown space rather than a wall: no occupied cell
  /// about as near as its nearest reflector (precondition: idx valid).
  bool nearestIsUnknown(int idx) const {
    return cells_[static_cast<std::size_t>(idx)].nearest_unknown != 0;
  }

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

  /// A robot pose in grid coordinates (u: columns, v: rows from the top, in cells): a point
  /// (px, py) of the robot frame lies at u = u0 + uu_x px + uu_y py, v = v0 + vv_x px + vv_y py.
  /// The filter's rays go through this once per particle instead of through the world frame.
  struct GridPose {
    double u0 = 0.0, v0 = 0.0;
    double uu_x = 0.0, uu_y = 0.0, vv_x = 0.0, vv_y = 0.0;
  };
  /// The GridPose of a robot at (x, y, theta) with cos(theta) = c, sin(theta) = s.
  GridPose gridPose(double x, double y, double c, double s) const {
    const double dx = x - origin_x_;
    const double dy = y - origin_y_;
    const double cr = (c * cos_ + s * sin_) * inv_res_;  // cos(theta - origin theta) / res
    const double sr = (s * cos_ - c * sin_) * inv_res_;  // sin(theta - origin theta) / res
    return {(cos_ * dx + sin_ * dy) * inv_res_,
            static_cast<double>(height_) - (-sin_ * dx + cos_ * dy) * inv_res_,
            cr,
            -sr,
            -sr,
            -cr};
  }
  /// Row-major index of the cell at grid coordinates (u, v), or -1 outside the map.
  int indexAt(double u, double v) const {
    if (!(u >= 0.0 && v >= 0.0 && u < width_ && v < height_)) return -1;
    return static_cast<int>(v) * width_ + static_cast<int>(u);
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
  // Row-major, on huge pages of its own: 12.8 MB for the fifth floor, built once.
  std::vector<FieldCell, io::HugeAllocator<FieldCell>> cells_;
};

}  // namespace p3dx::localization
