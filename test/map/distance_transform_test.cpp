#include "p3dx/map/distance_transform.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace p3dx::map {
namespace {

// The nearest site by brute force: the smallest squared distance, then the smallest column
// among the sites whose column's nearest site is that one's row (the transform's tie rule:
// the upper of equally near sites in a column, then the left of equally near columns).
struct Brute {
  std::int64_t dist2 = -1;
  int index = -1;
};

Brute bruteForce(const std::vector<std::uint8_t>& site, int w, int h, int c, int r) {
  Brute best;
  for (int cc = 0; cc < w; ++cc) {
    // The column's nearest site to row r, the upper one of two.
    int row = -1;
    for (int rr = 0; rr < h; ++rr) {
      if (site[static_cast<std::size_t>(rr) * w + cc] == 0) continue;
      if (row < 0 || std::abs(rr - r) < std::abs(row - r)) row = rr;
    }
    if (row < 0) continue;
    const std::int64_t d2 = static_cast<std::int64_t>(cc - c) * (cc - c) +
                            static_cast<std::int64_t>(row - r) * (row - r);
    if (best.dist2 < 0 || d2 < best.dist2) best = {d2, row * w + cc};
  }
  return best;
}

void expectMatchesBruteForce(const std::vector<std::uint8_t>& site, int w, int h) {
  std::vector<std::int32_t> nearest(site.size()), dist2(site.size());
  nearestSites(site.data(), w, h, nearest.data());
  siteDistances2(site.data(), w, h, dist2.data());
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * w + c;
      const Brute b = bruteForce(site, w, h, c, r);
      ASSERT_EQ(nearest[i], b.index) << "cell " << c << ", " << r;
      ASSERT_EQ(dist2[i], b.dist2) << "cell " << c << ", " << r;
    }
  }
}

TEST(NearestSites, MatchesBruteForceOnRandomGrids) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 37), h = 1 + static_cast<int>(rng() % 29);
    const double density = trial % 4 == 0 ? 0.005 : trial % 4 == 1 ? 0.05 : 0.3;
    std::bernoulli_distribution is_site(density);
    std::vector<std::uint8_t> site(static_cast<std::size_t>(w) * h);
    for (auto& s : site) s = is_site(rng) ? 1 : 0;
    expectMatchesBruteForce(site, w, h);
  }
}

TEST(NearestSites, TiesAndEdgeCases) {
  // Two sites equally near the centre cell of a column, and of a row.
  std::vector<std::uint8_t> column(5, 0);
  column[0] = column[4] = 1;
  expectMatchesBruteForce(column, 1, 5);
  std::vector<std::int32_t> nearest(5);
  nearestSites(column.data(), 1, 5, nearest.data());
  EXPECT_EQ(nearest[2], 0);  // the upper one
  std::vector<std::uint8_t> row(5, 0);
  row[0] = row[4] = 1;
  nearestSites(row.data(), 5, 1, nearest.data());
  EXPECT_EQ(nearest[2], 0);  // the left one
  EXPECT_EQ(nearest[3], 4);
  // No site at all: -1 everywhere; every cell a site: itself, at 0.
  std::vector<std::uint8_t> none(12, 0), all(12, 1);
  std::vector<std::int32_t> out(12);
  nearestSites(none.data(), 4, 3, out.data());
  for (std::int32_t v : out) EXPECT_EQ(v, -1);
  siteDistances2(none.data(), 4, 3, out.data());
  for (std::int32_t v : out) EXPECT_EQ(v, -1);
  nearestSites(all.data(), 4, 3, out.data());
  for (int i = 0; i < 12; ++i) EXPECT_EQ(out[static_cast<std::size_t>(i)], i);
  siteDistances2(all.data(), 4, 3, out.data());
  for (std::int32_t v : out) EXPECT_EQ(v, 0);
}

TEST(NearestSites, OneSiteInALargeGrid) {
  const int w = 300, h = 200;
  std::vector<std::uint8_t> site(static_cast<std::size_t>(w) * h, 0);
  site[static_cast<std::size_t>(150) * w + 7] = 1;
  std::vector<std::int32_t> d2(site.size());
  siteDistances2(site.data(), w, h, d2.data());
  EXPECT_EQ(d2[0], 7 * 7 + 150 * 150);
  EXPECT_EQ(d2[static_cast<std::size_t>(h - 1) * w + w - 1], 292 * 292 + 49 * 49);
}

}  // namespace
}  // namespace p3dx::map
