#pragma once
/// @file
/// Quadtree decomposition of a free/blocked mask (the configuration-space free mask,
/// map::ConfigSpace::freeMask()) and the adjacency graph of its free leaves.
///
/// Geometry: the root is the smallest square of side `min_cell_px * 2^k` (k >= 0) covering the
/// map, anchored at pixel (0, 0) (top-left); the area of the root outside the map counts as
/// blocked. A cell that is all free or all blocked is a leaf; a mixed cell splits into four
/// equal quadrants; a mixed cell of the minimum size is a blocked leaf. Every cell side is thus
/// `min_cell_px * 2^j` and the minimum cells are exactly `min_cell_px` wide. Free leaves always
/// lie inside the map; blocked leaves may extend beyond its right and bottom edges (the part
/// outside is not part of the map). Leaves wholly outside the map are not listed.
///
/// Two free leaves are adjacent when they share a stretch of edge of positive length (corner
/// contact is not adjacency); neighbours may be of different sizes.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "p3dx/planning/astar.hpp"

namespace p3dx::planning {

/// One quadtree leaf: the square of `size` x `size` pixels whose top-left pixel is (col, row).
struct QuadLeaf {
  int col = 0;        ///< left column, px
  int row = 0;        ///< top row, px (row 0 is the top of the map)
  int size = 0;       ///< side, px
  bool free = false;  ///< all pixels free (a graph node) or blocked
};

/// An immutable quadtree over a mask. Construction is O(pixels) with small constants (one
/// pass over the mask, then a pyramid over minimum cells); thread-safe to read.
class Quadtree {
 public:
  /// Decomposes `mask` (row-major, `width * height` bytes, non-zero = free, row 0 at the top).
  /// @throws std::invalid_argument for a non-positive size, a mask of the wrong length, or
  /// min_cell_px < 1.
  Quadtree(const std::vector<std::uint8_t>& mask, int width, int height, int min_cell_px = 10);

  int width() const { return width_; }            ///< map width, px
  int height() const { return height_; }          ///< map height, px
  int minCellPx() const { return min_cell_px_; }  ///< minimum cell side, px
  int rootSize() const { return root_size_; }     ///< side of the root square, px

  /// All leaves intersecting the map, in depth-first order (quadrants TL, TR, BL, BR).
  const std::vector<QuadLeaf>& leaves() const { return leaves_; }
  int leafCount() const { return static_cast<int>(leaves_.size()); }
  int freeLeafCount() const { return free_leaf_count_; }

  /// Index into leaves() of the leaf holding pixel (col, row); -1 outside the map.
  int leafAt(int col, int row) const;
  /// The same for minimum cell (bx, by), the one holding pixel (bx, by) * minCellPx().
  /// Precondition: 0 <= bx < ceil(width / minCellPx()), 0 <= by < ceil(height / minCellPx()).
  int leafAtCell(int bx, int by) const {
    return block_leaf_[static_cast<std::size_t>(by) * static_cast<std::size_t>(blocks_w_) +
                       static_cast<std::size_t>(bx)];
  }

  /// Free neighbours (indices into leaves()) of leaf `i`, in no particular order; empty for a
  /// blocked leaf. Precondition: 0 <= i < leafCount().
  std::vector<int> neighbors(int i) const;

  /// Centre of leaf `i` in continuous grid coordinates (u along columns, v along rows, px; as
  /// map::OccupancyGrid::worldToGrid): the average point of the cell.
  Eigen::Vector2d centerGrid(int i) const;

  /// The free-leaf adjacency graph: one node per leaf (same indices as leaves(); blocked leaves
  /// have no edges), node positions = centerGrid() in px, edges in both directions.
  const GeometricGraph& graph() const { return graph_; }

 private:
  int width_ = 0;
  int height_ = 0;
  int min_cell_px_ = 1;
  int root_size_ = 0;
  int blocks_w_ = 0;  // minimum cells across the map (ceil(width / min_cell_px))
  int blocks_h_ = 0;
  int free_leaf_count_ = 0;
  std::vector<QuadLeaf> leaves_;
  std::vector<int> block_leaf_;  // leaf index per minimum cell, blocks_h_ x blocks_w_
  GeometricGraph graph_;
};

}  // namespace p3dx::planning
