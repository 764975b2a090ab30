#include "p3dx/planning/quadtree.hpp"

#include <algorithm>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "test_maps.hpp"

namespace p3dx::planning {
namespace {

struct Case {
  int w, h, min_cell, blobs;
  double noise;
};

// Non-square and non-power-of-two sizes, several minimum cells.
const Case kCases[] = {{64, 64, 1, 6, 0.0}, {64, 64, 4, 10, 0.01}, {37, 53, 1, 5, 0.02},
                       {37, 53, 3, 5, 0.0}, {100, 30, 10, 8, 0.0}, {123, 77, 5, 12, 0.005},
                       {1, 1, 1, 0, 0.0},   {17, 5, 10, 1, 0.0},   {90, 90, 2, 20, 0.0}};

bool pixelFree(const std::vector<std::uint8_t>& m, int w, int h, int c, int r) {
  return c < w && r < h && m[static_cast<std::size_t>(r) * w + c] != 0;
}

// Counts free and non-free pixels of the square (outside the map counts as blocked).
std::pair<long, long> countSquare(const std::vector<std::uint8_t>& m, int w, int h, int col,
                                  int row, int size) {
  long f = 0, b = 0;
  for (int r = row; r < row + size; ++r)
    for (int c = col; c < col + size; ++c) (pixelFree(m, w, h, c, r) ? f : b) += 1;
  return {f, b};
}

bool shareEdge(const QuadLeaf& a, const QuadLeaf& b) {
  auto overlap = [](int a0, int a1, int b0, int b1) { return std::min(a1, b1) > std::max(a0, b0); };
  const bool vertical_touch = a.col + a.size == b.col || b.col + b.size == a.col;
  const bool horizontal_touch = a.row + a.size == b.row || b.row + b.size == a.row;
  return (vertical_touch && overlap(a.row, a.row + a.size, b.row, b.row + b.size)) ||
         (horizontal_touch && overlap(a.col, a.col + a.size, b.col, b.col + b.size));
}

class QuadtreeRandom : public ::testing::TestWithParam<Case> {};

TEST_P(QuadtreeRandom, InvariantsHold) {
  const Case& k = GetParam();
  for (unsigned seed = 1; seed <= 4; ++seed) {
    std::mt19937 rng(seed * 7919u + static_cast<unsigned>(k.w));
    const std::vector<std::uint8_t> mask = test::randomMask(k.w, k.h, k.blobs, k.noise, rng);
    const Quadtree qt(mask, k.w, k.h, k.min_cell);
    SCOPED_TRACE(::testing::Message()
                 << k.w << "x" << k.h << " min " << k.min_cell << " seed " << seed);

    // Root: min_cell * 2^j, the smallest such covering the map.
    EXPECT_GE(qt.rootSize(), std::max(k.w, k.h));
    EXPECT_TRUE(qt.rootSize() == k.min_cell || qt.rootSize() / 2 < std::max(k.w, k.h));

    // Leaves tile the map exactly.
    std::vector<int> cover(static_cast<std::size_t>(k.w) * k.h, 0);
    int free_count = 0;
    for (int i = 0; i < qt.leafCount(); ++i) {
      const QuadLeaf& f = qt.leaves()[static_cast<std::size_t>(i)];
      ASSERT_LT(f.col, k.w);
      ASSERT_LT(f.row, k.h);
      // Aligned squares of side min_cell * 2^j.
      ASSERT_EQ(f.size % k.min_cell, 0);
      const int ratio = f.size / k.min_cell;
      ASSERT_EQ(ratio & (ratio - 1), 0) << "size " << f.size;
      ASSERT_EQ(f.col % f.size, 0);
      ASSERT_EQ(f.row % f.size, 0);
      for (int r = f.row; r < std::min(k.h, f.row + f.size); ++r)
        for (int c = f.col; c < std::min(k.w, f.col + f.size); ++c) {
          ++cover[static_cast<std::size_t>(r) * k.w + c];
          ASSERT_EQ(qt.leafAt(c, r), i);
        }
      const auto [nf, nb] = countSquare(mask, k.w, k.h, f.col, f.row, f.size);
      if (f.free) {
        ++free_count;
        EXPECT_EQ(nb, 0) << "free leaf with blocked pixels";
      } else if (f.size > k.min_cell) {
        EXPECT_EQ(nf, 0) << "blocked leaf above the minimum size with free pixels";
      } else {
        EXPECT_GT(nb, 0) << "all-free minimum cell marked blocked";
      }
      // The cell this leaf was split from was mixed.
      if (f.size < qt.rootSize()) {
        const int ps = 2 * f.size;
        const auto [pf, pb] =
            countSquare(mask, k.w, k.h, f.col - f.col % ps, f.row - f.row % ps, ps);
        EXPECT_TRUE(pf > 0 && pb > 0) << "split cell was not mixed";
      }
    }
    EXPECT_EQ(free_count, qt.freeLeafCount());
    for (int v : cover) ASSERT_EQ(v, 1);
    EXPECT_EQ(qt.leafAt(-1, 0), -1);
    EXPECT_EQ(qt.leafAt(k.w, 0), -1);
    EXPECT_EQ(qt.leafAt(0, k.h), -1);

    // Neighbours: symmetric, free only, and equal to the brute-force relation.
    std::vector<std::set<int>> nbr(static_cast<std::size_t>(qt.leafCount()));
    for (int i = 0; i < qt.leafCount(); ++i) {
      const std::vector<int> n = qt.neighbors(i);
      nbr[static_cast<std::size_t>(i)] = std::set<int>(n.begin(), n.end());
      ASSERT_EQ(nbr[static_cast<std::size_t>(i)].size(), n.size()) << "duplicate neighbour";
    }
    for (int i = 0; i < qt.leafCount(); ++i) {
      const QuadLeaf& a = qt.leaves()[static_cast<std::size_t>(i)];
      for (int j = 0; j < qt.leafCount(); ++j) {
        const QuadLeaf& b = qt.leaves()[static_cast<std::size_t>(j)];
        const bool expected = i != j && a.free && b.free && shareEdge(a, b);
        ASSERT_EQ(nbr[static_cast<std::size_t>(i)].count(j) == 1, expected) << i << " " << j;
      }
    }
    // Graph node positions are the leaf centres.
    ASSERT_EQ(qt.graph().nodeCount(), qt.leafCount());
    for (int i = 0; i < qt.leafCount(); ++i) {
      EXPECT_EQ(qt.graph().position[static_cast<std::size_t>(i)], qt.centerGrid(i));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Maps, QuadtreeRandom, ::testing::ValuesIn(kCases));

TEST(Quadtree, AllFreePowerOfTwoMapIsOneLeaf) {
  const std::vector<std::uint8_t> mask(40 * 40, 1);
  const Quadtree qt(mask, 40, 40, 10);
  ASSERT_EQ(qt.leafCount(), 1);
  EXPECT_TRUE(qt.leaves()[0].free);
  EXPECT_EQ(qt.leaves()[0].size, 40);
  EXPECT_EQ(qt.centerGrid(0), Eigen::Vector2d(20, 20));
  EXPECT_TRUE(qt.neighbors(0).empty());
}

TEST(Quadtree, NonSquareFreeMapSplitsAtTheBorder) {
  // 30 x 10 px, min cell 10: root 40; the outside is blocked, so three free 10-px leaves in a
  // row, each adjacent to the next.
  const std::vector<std::uint8_t> mask(30 * 10, 1);
  const Quadtree qt(mask, 30, 10, 10);
  EXPECT_EQ(qt.rootSize(), 40);
  EXPECT_EQ(qt.freeLeafCount(), 3);
  const int a = qt.leafAt(0, 0), b = qt.leafAt(15, 5), c = qt.leafAt(29, 9);
  EXPECT_EQ(qt.neighbors(a), std::vector<int>{b});
  EXPECT_EQ(qt.neighbors(c), std::vector<int>{b});
  EXPECT_EQ(qt.neighbors(b).size(), 2u);
}

TEST(Quadtree, AllBlockedHasNoFreeLeaf) {
  const std::vector<std::uint8_t> mask(50 * 20, 0);
  const Quadtree qt(mask, 50, 20, 4);
  EXPECT_EQ(qt.freeLeafCount(), 0);
  EXPECT_GT(qt.leafCount(), 0);
}

TEST(Quadtree, MixedMinimumCellIsBlocked) {
  std::vector<std::uint8_t> mask(20 * 20, 1);
  mask[5 * 20 + 5] = 0;  // one blocked pixel in the top-left 10-px cell
  const Quadtree qt(mask, 20, 20, 10);
  EXPECT_EQ(qt.leafCount(), 4);
  EXPECT_FALSE(qt.leaves()[static_cast<std::size_t>(qt.leafAt(0, 0))].free);
  EXPECT_TRUE(qt.leaves()[static_cast<std::size_t>(qt.leafAt(15, 15))].free);
  // With 1-px cells the same pixel is the only blocked leaf.
  const Quadtree fine(mask, 20, 20, 1);
  int blocked = 0;
  for (const QuadLeaf& f : fine.leaves()) blocked += f.free ? 0 : f.size * f.size;
  EXPECT_EQ(blocked, 1);  // 20 = 16 + 4: no blocked leaf sticks out of the map here
}

TEST(Quadtree, RejectsBadArguments) {
  const std::vector<std::uint8_t> mask(100, 1);
  EXPECT_THROW(Quadtree(mask, 10, 10, 0), std::invalid_argument);
  EXPECT_THROW(Quadtree(mask, 10, 9, 1), std::invalid_argument);
  EXPECT_THROW(Quadtree(mask, 0, 10, 1), std::invalid_argument);
}

}  // namespace
}  // namespace p3dx::planning
