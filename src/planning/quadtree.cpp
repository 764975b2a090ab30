#include "p3dx/planning/quadtree.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace p3dx::planning {
namespace {

// Cell states in the pyramid.
constexpr std::uint8_t kBlocked = 0;
constexpr std::uint8_t kFree = 1;
constexpr std::uint8_t kMixed = 2;

std::uint8_t combine(std::uint8_t a, std::uint8_t b, std::uint8_t c, std::uint8_t d) {
  return (a == b && b == c && c == d) ? a : kMixed;  // kMixed children give kMixed as well
}

}  // namespace

Quadtree::Quadtree(const std::vector<std::uint8_t>& mask, int width, int height, int min_cell_px)
    : width_(width), height_(height), min_cell_px_(min_cell_px) {
  if (width < 1 || height < 1) {
    throw std::invalid_argument("Quadtree: non-positive map size " + std::to_string(width) + "x" +
                                std::to_string(height));
  }
  if (min_cell_px < 1) {
    throw std::invalid_argument("Quadtree: min_cell_px must be >= 1, got " +
                                std::to_string(min_cell_px));
  }
  if (mask.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw std::invalid_argument("Quadtree: mask has " + std::to_string(mask.size()) +
                                " bytes, expected " + std::to_string(width) + "x" +
                                std::to_string(height));
  }
  const int m = min_cell_px;
  const int side = std::max(width, height);
  int nb = 1;  // minimum cells along the root's side, a power of two
  int levels = 1;
  while (static_cast<long long>(m) * nb < side) {
    nb *= 2;
    ++levels;
  }
  root_size_ = m * nb;
  blocks_w_ = (width + m - 1) / m;
  blocks_h_ = (height + m - 1) / m;

  // Level 0: the state of every minimum cell, from the count of free pixels in it. Cells that
  // stick out of the map cannot be all free (the outside is blocked).
  std::vector<std::vector<std::uint8_t>> pyramid(static_cast<std::size_t>(levels));
  pyramid[0].assign(static_cast<std::size_t>(nb) * nb, kBlocked);
  {
    // Per row of minimum cells: free pixels per column summed over its rows (whole rows, which
    // the compiler vectorizes), then per cell over its columns. Counts in 16 bits (eight a
    // vector rather than four) unless a cell's column can hold more pixels.
    const long long full = static_cast<long long>(m) * m;
    auto states = [&](auto zero) {
      using Count = decltype(zero);
      std::vector<Count> column(static_cast<std::size_t>(width));
      for (int br = 0; br < blocks_h_; ++br) {
        std::fill(column.begin(), column.end(), zero);
        const int r1 = std::min(height, (br + 1) * m);
        for (int r = br * m; r < r1; ++r) {
          const std::uint8_t* p = mask.data() + static_cast<std::size_t>(r) * width;
          Count* col = column.data();
          for (int x = 0; x < width; ++x) col[x] = static_cast<Count>(col[x] + (p[x] != 0));
        }
        std::uint8_t* out = pyramid[0].data() + static_cast<std::size_t>(br) * nb;
        for (int bc = 0; bc < blocks_w_; ++bc) {
          const int x0 = bc * m;
          const int x1 = std::min(width, x0 + m);
          long long c = 0;
          for (int x = x0; x < x1; ++x) c += column[static_cast<std::size_t>(x)];
          out[bc] = c == full ? kFree : (c == 0 ? kBlocked : kMixed);
        }
      }
    };
    if (m <= 65535) {
      states(std::uint16_t{0});
    } else {
      states(std::uint32_t{0});
    }
  }
  // Upper levels: a parent is uniform when its four children are uniform and equal.
  for (int l = 1, n = nb / 2; l < levels; ++l, n /= 2) {
    const std::vector<std::uint8_t>& below = pyramid[static_cast<std::size_t>(l - 1)];
    std::vector<std::uint8_t>& here = pyramid[static_cast<std::size_t>(l)];
    here.resize(static_cast<std::size_t>(n) * n);
    const std::size_t nb2 = static_cast<std::size_t>(2 * n);
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        const std::size_t i = static_cast<std::size_t>(2 * y) * nb2 + 2 * x;
        here[static_cast<std::size_t>(y) * n + x] =
            combine(below[i], below[i + 1], below[i + nb2], below[i + nb2 + 1]);
      }
    }
  }

  // Top-down: emit the leaves (depth first, explicit stack; quadrants TL, TR, BL, BR).
  struct Cell {
    int level, x, y;  // x, y in cells of that level
  };
  std::vector<Cell> stack;
  stack.push_back({levels - 1, 0, 0});
  leaves_.reserve(static_cast<std::size_t>(blocks_w_) * blocks_h_ / 4 + 16);
  while (!stack.empty()) {
    const Cell c = stack.back();
    stack.pop_back();
    const int size = m << c.level;
    const int col = c.x * size;
    const int row = c.y * size;
    if (col >= width || row >= height) continue;  // wholly outside the map
    const int n = nb >> c.level;
    const std::uint8_t st =
        pyramid[static_cast<std::size_t>(c.level)][static_cast<std::size_t>(c.y) * n + c.x];
    if (st != kMixed || c.level == 0) {
      const bool free = st == kFree;
      leaves_.push_back({col, row, size, free});
      free_leaf_count_ += free ? 1 : 0;
      continue;
    }
    // Pushed in reverse so that TL comes off first.
    const int l = c.level - 1;
    stack.push_back({l, 2 * c.x + 1, 2 * c.y + 1});
    stack.push_back({l, 2 * c.x, 2 * c.y + 1});
    stack.push_back({l, 2 * c.x + 1, 2 * c.y});
    stack.push_back({l, 2 * c.x, 2 * c.y});
  }

  // Leaf-id raster over minimum cells.
  block_leaf_.assign(static_cast<std::size_t>(blocks_w_) * blocks_h_, -1);
  for (int i = 0; i < leafCount(); ++i) {
    const QuadLeaf& f = leaves_[static_cast<std::size_t>(i)];
    const int bx = f.col / m;
    const int by = f.row / m;
    const int bs = f.size / m;
    const int bx1 = std::min(bx + bs, blocks_w_);
    const int by1 = std::min(by + bs, blocks_h_);
    for (int y = by; y < by1; ++y) {
      int* p = block_leaf_.data() + static_cast<std::size_t>(y) * blocks_w_;
      std::fill(p + bx, p + bx1, i);
    }
  }

  // Adjacency: walk the four sides of every free leaf over the raster, jumping over each
  // neighbour's extent. Free leaves are inside the map, so their raster range is too.
  graph_.position.resize(leaves_.size());
  graph_.offsets.assign(leaves_.size() + 1, 0);
  graph_.targets.clear();
  graph_.targets.reserve(static_cast<std::size_t>(free_leaf_count_) * 6);
  for (int i = 0; i < leafCount(); ++i) {
    const QuadLeaf& f = leaves_[static_cast<std::size_t>(i)];
    graph_.position[static_cast<std::size_t>(i)] = centerGrid(i);
    if (f.free) {
      const int bx = f.col / m;
      const int by = f.row / m;
      const int bs = f.size / m;
      auto visit = [&](int j) {
        if (leaves_[static_cast<std::size_t>(j)].free) graph_.targets.push_back(j);
      };
      // Left and right sides: step down the rows.
      for (int side_x : {bx - 1, bx + bs}) {
        if (side_x < 0 || side_x >= blocks_w_) continue;
        for (int y = by; y < by + bs;) {
          const int j = block_leaf_[static_cast<std::size_t>(y) * blocks_w_ + side_x];
          visit(j);
          const QuadLeaf& g = leaves_[static_cast<std::size_t>(j)];
          y = (g.row + g.size) / m;
        }
      }
      // Top and bottom sides: step along the columns.
      for (int side_y : {by - 1, by + bs}) {
        if (side_y < 0 || side_y >= blocks_h_) continue;
        const int* p = block_leaf_.data() + static_cast<std::size_t>(side_y) * blocks_w_;
        for (int x = bx; x < bx + bs;) {
          const int j = p[x];
          visit(j);
          const QuadLeaf& g = leaves_[static_cast<std::size_t>(j)];
          x = (g.col + g.size) / m;
        }
      }
    }
    graph_.offsets[static_cast<std::size_t>(i) + 1] = static_cast<int>(graph_.targets.size());
  }
}

int Quadtree::leafAt(int col, int row) const {
  if (col < 0 || row < 0 || col >= width_ || row >= height_) return -1;
  return block_leaf_[static_cast<std::size_t>(row / min_cell_px_) * blocks_w_ + col / min_cell_px_];
}

std::vector<int> Quadtree::neighbors(int i) const {
  const auto b = graph_.targets.begin();
  return std::vector<int>(b + graph_.offsets[static_cast<std::size_t>(i)],
                          b + graph_.offsets[static_cast<std::size_t>(i) + 1]);
}

Eigen::Vector2d Quadtree::centerGrid(int i) const {
  const QuadLeaf& f = leaves_[static_cast<std::size_t>(i)];
  return {f.col + 0.5 * f.size, f.row + 0.5 * f.size};
}

}  // namespace p3dx::planning
