#pragma once
/// @file
/// Occupancy grids in the ROS map_server convention.
///
/// Cell (col, row): col grows with world x, row 0 is the TOP row of the image (as stored in
/// the file). The world pose of the lower-left corner of the lower-left pixel is `origin`
/// (x, y, yaw); world coordinates are metres, x right, y up.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "p3dx/geometry/pose2.hpp"

namespace p3dx::map {

/// Tri-state cell occupancy (Nav2 map_server trinary semantics).
enum class CellState : std::uint8_t { kFree = 0, kOccupied = 100, kUnknown = 255 };

/// Error loading or validating a map; the message names the file and the offending value.
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A rectangular grid of cells with its placement in the world.
class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// Creates a grid of the given size, every cell set to `fill`.
  /// @throws MapError for a non-positive size or resolution.
  OccupancyGrid(int width, int height, double resolution, geometry::Pose2 origin,
                CellState fill = CellState::kFree);

  int width() const { return width_; }
  int height() const { return height_; }
  /// Metres per cell.
  double resolution() const { return resolution_; }
  /// World pose of the lower-left corner of the map.
  const geometry::Pose2& origin() const { return origin_; }

  bool inBounds(int col, int row) const {
    return col >= 0 && row >= 0 && col < width_ && row < height_;
  }
  /// Precondition: inBounds(col, row).
  CellState at(int col, int row) const {
    return cells_[static_cast<std::size_t>(row) * width_ + col];
  }
  void set(int col, int row, CellState s) {
    cells_[static_cast<std::size_t>(row) * width_ + col] = s;
  }
  /// Row-major cells, row 0 at the top.
  const std::vector<CellState>& cells() const { return cells_; }
  /// The same cells for writing many at once (width() * height() of them; map loaders).
  CellState* cellData() { return cells_.data(); }

  /// World position of the centre of a cell.
  Eigen::Vector2d cellCenter(int col, int row) const;
  /// The cell holding a world point; false (outputs untouched) when outside the map.
  bool worldToCell(const Eigen::Vector2d& p_world, int& col, int& row) const;
  /// Continuous cell coordinates of a world point: u along columns, v along rows (v = 0 at the
  /// top edge of the map), both in cells. Integer parts are the cell indices.
  Eigen::Vector2d worldToGrid(const Eigen::Vector2d& p_world) const;
  /// Inverse of worldToGrid.
  Eigen::Vector2d gridToWorld(const Eigen::Vector2d& uv) const;

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 0.05;
  geometry::Pose2 origin_;
  // cos and sin of origin_.theta, once: the transforms run per sample of every segment check.
  double cos_ = 1.0;
  double sin_ = 0.0;
  std::vector<CellState> cells_;
};

/// Options for loadMap.
struct LoadOptions {
  /// Used for a bare image without a YAML beside it (m/px).
  double default_resolution = 0.05;
  /// Refuse images with more pixels than this on either side (absurd dimensions).
  int max_side_px = 20000;
  /// Refuse image files larger than this, bytes (a 20000 x 20000 px 8-bit PGM is 400 MB).
  std::size_t max_file_bytes = 512u * 1024u * 1024u;
};

/// Loads a map. `path` is a `.yaml` (ROS map_server format: image, resolution, origin, negate,
/// occupied_thresh, free_thresh, optional mode trinary|scale|raw) or an image (`.pgm` P5/P2,
/// `.png`); for an image, the `.yaml` of the same stem beside it is used when it exists, else
/// default_resolution and origin (0, 0, 0) with the map_server default thresholds
/// (0.65 / 0.196). Only regular files are read (a FIFO or device is refused without blocking);
/// the YAML is at most 1 MiB, one document, without duplicate keys; an image's declared size
/// must fit in its file before any pixel is allocated (docs/robustness.md).
/// @throws MapError with a one-line message naming the file and the problem.
OccupancyGrid loadMap(const std::string& path, const LoadOptions& options = {});

/// Writes a grid as a P5 PGM (free 254, occupied 0, unknown 205) and its YAML beside it.
/// @throws MapError when a file cannot be written.
void saveMap(const OccupancyGrid& grid, const std::string& yaml_path);

}  // namespace p3dx::map
