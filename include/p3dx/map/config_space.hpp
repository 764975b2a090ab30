#pragma once
/// @file
/// The configuration space of a disc robot over an occupancy grid: obstacles and unknown cells
/// inflated by robot radius + margin. Built in time linear in the cells from the first pass of
/// an exact Euclidean distance transform (Felzenszwalb and Huttenlocher 2012); 3 bytes a cell
/// with the grid (docs/performance.md, "Planner, whole process").

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "p3dx/io/memory.hpp"
#include "p3dx/map/occupancy_grid.hpp"

namespace p3dx::map {

/// Parameters of the configuration space.
struct ConfigSpaceParams {
  double robot_radius = 0.25;  ///< m (P3-DX)
  double margin = 0.05;        ///< m of extra clearance kept by the planner
};

/// Distance field and free/blocked mask. Immutable after construction; thread-safe to read.
class ConfigSpace {
 public:
  /// @throws MapError for a negative radius or margin.
  ConfigSpace(OccupancyGrid grid, const ConfigSpaceParams& params);

  /// Cells beyond which clearance() saturates.
  static constexpr int kSaturation = 255;

  const OccupancyGrid& grid() const { return grid_; }
  const ConfigSpaceParams& params() const { return params_; }
  /// robot_radius + margin, metres.
  double inflation() const { return params_.robot_radius + params_.margin; }

  /// Distance (m) from the centre of a cell to the nearest non-free (occupied or unknown) cell
  /// centre, less half a cell; 0 for a non-free cell. Cells outside the map count as non-free.
  /// Exact up to kSaturation cells, saturating there: a larger clearance reads as
  /// (kSaturation - 0.5) cells (12.7 m at 0.05 m/px; every use compares it with a margin of a
  /// few cells). Costs time proportional to the clearance in cells (a scan of the row's column
  /// distances out to it), at most kSaturation steps.
  double clearance(int col, int row) const;
  /// Clearance at a world point (of the cell holding it); 0 outside the map.
  double clearanceAt(const Eigen::Vector2d& p_world) const;
  /// clearanceAt(p_world) >= required, in time proportional to `required` (in cells) rather than
  /// to the clearance: for checks against a threshold far from walls.
  bool hasClearance(const Eigen::Vector2d& p_world, double required) const;
  /// Bilinearly interpolated clearance at a world point (smooth; used by localization).
  double clearanceInterpolated(const Eigen::Vector2d& p_world) const;

  /// True when the cell's clearance >= inflation(): the robot centre may be there.
  bool isFree(int col, int row) const;
  bool isFreeAt(const Eigen::Vector2d& p_world) const;
  /// True when every point of the segment (sampled at least every half cell) is free.
  bool segmentFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

  /// Row-major free mask (1 free, 0 blocked), row 0 at the top, for the quadtree.
  const std::vector<std::uint8_t>& freeMask() const { return free_; }

 private:
  OccupancyGrid grid_;
  ConfigSpaceParams params_;
  // Squared distance (cells^2) from (col, row) to the nearest non-free cell centre, or any value
  // >= limit once it is known to be at least limit.
  long long squaredDistance(int col, int row,
                            long long limit = std::numeric_limits<long long>::max()) const;

  // Rows to the nearest non-free cell of the column, row-major, saturating at kSaturation.
  std::vector<std::uint8_t, io::UninitializedAllocator<std::uint8_t>> column_;
  std::vector<std::uint8_t> free_;  // row-major
};

}  // namespace p3dx::map
