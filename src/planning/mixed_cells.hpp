#pragma once
// The free pixels of a quadtree's mixed minimum cells (blocked leaves that are partly free), as
// the connected components inside each cell, joined with the free leaves into one search graph.
// A passage narrower than the minimum cell, or a diagonal corridor whose aligned free cells only
// touch at corners, holds no free leaf but runs through such components: with them, the graph
// is connected exactly where the free mask is (4-connected pixels), at the cost of one node per
// component (docs/planning.md, "Mixed minimum cells").

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "p3dx/planning/astar.hpp"
#include "p3dx/planning/quadtree.hpp"

namespace p3dx::planning {

class MixedCells {
 public:
  /// Cells larger than this many pixels a side are not split into components (labels are one
  /// byte: at most 128 components in a 16 x 16 cell).
  static constexpr int kMaxCellPx = 16;

  /// @p mask and @p tree as given to Quadtree (the tree built over this mask);
  /// tree.minCellPx() <= kMaxCellPx.
  MixedCells(const std::vector<std::uint8_t>& mask, const Quadtree& tree);

  /// Nodes 0 .. leafCount-1 are the tree's leaves (same edges between free leaves), then one
  /// node per component, at the centre of its pixel nearest to the mean of its pixels (px, as
  /// Quadtree::centerGrid).
  const GeometricGraph& graph() const { return graph_; }
  bool isComponent(int node) const { return node >= leaf_count_; }
  int componentCount() const { return static_cast<int>(comp_cell_.size()); }

  /// -1 for a node of the search; for a component left out of it (one along a wall beside a
  /// free leaf that joins the same places), that free leaf, 4-adjacent to it.
  int anchor(int node) const {
    return isComponent(node) ? anchor_[static_cast<std::size_t>(node - leaf_count_)] : -1;
  }

  /// The pixel of component @p comp its node stands at.
  Eigen::Vector2i pixelOf(int comp) const {
    const Eigen::Vector2d& p = graph_.position[static_cast<std::size_t>(comp)];
    return {static_cast<int>(p.x()), static_cast<int>(p.y())};
  }

  /// The node holding free pixel (col, row): its free leaf or its component; -1 for a blocked
  /// pixel or one outside the map.
  int nodeAt(int col, int row) const;

  /// A pixel of component @p comp 4-adjacent to node @p other (a free leaf or a component of a
  /// neighbouring cell), the one nearest to @p toward (px); false when there is none.
  bool pixelNextTo(int comp, int other, const Eigen::Vector2d& toward, Eigen::Vector2i& out) const;

  /// The 4-connected chain of pixels of component @p comp from @p a to @p b (both its pixels),
  /// both included.
  std::vector<Eigen::Vector2i> chain(int comp, const Eigen::Vector2i& a,
                                     const Eigen::Vector2i& b) const;

 private:
  struct Cell {
    int col, row;    // top-left pixel
    int first_node;  // node of label 1
  };
  using Labels = std::array<std::uint8_t, kMaxCellPx * kMaxCellPx>;
  using Reps = std::array<int, kMaxCellPx * kMaxCellPx / 2 + 1>;
  // Labels (1.., 0 for blocked pixels and those outside the map; m x m, row-major) of the
  // 4-connected free components of the minimum cell at (col, row), numbered in raster order of
  // their first pixel; returns their count (lab untouched for 0) and, with `reps`, sets
  // (*reps)[l] to the pixel (y * m + x) of component l nearest to the mean of its pixels.
  int labelCell(int col, int row, Labels& lab, Reps* reps) const;
  // Cell index and label of component `comp`.
  void cellOf(int comp, int& k, int& l) const;

  const std::vector<std::uint8_t>& mask_;
  const Quadtree& tree_;
  int m_ = 1;
  int leaf_count_ = 0;
  std::vector<int> cell_of_leaf_;  // mixed-cell index per leaf, -1 for the others
  std::vector<Cell> cells_;        // mixed minimum cells with free pixels
  std::vector<int> comp_cell_;     // cell index per component
  std::vector<int> anchor_;        // per component, see anchor()
  GeometricGraph graph_;
};

}  // namespace p3dx::planning
