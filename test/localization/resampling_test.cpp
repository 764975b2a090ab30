#include "p3dx/localization/resampling.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace p3dx::localization {
namespace {

std::vector<int> counts(const std::vector<double>& w, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::size_t> idx;
  lowVarianceResample(w, n, rng, idx);
  EXPECT_EQ(idx.size(), n);
  std::vector<int> c(w.size(), 0);
  for (const auto i : idx) ++c[i];
  return c;
}

TEST(Resampling, LowVarianceGivesTheExpectedCounts) {
  const std::vector<double> w{0.1, 0.2, 0.3, 0.4};
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto c = counts(w, 1000, seed);
    EXPECT_NEAR(c[0], 100, 1);
    EXPECT_NEAR(c[1], 200, 1);
    EXPECT_NEAR(c[2], 300, 1);
    EXPECT_NEAR(c[3], 400, 1);
  }
  // Unnormalised weights, zero weights never drawn, floor/ceil of the expected count.
  const std::vector<double> u{0.0, 3.0, 0.0, 1.0, 6.0};
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto c = counts(u, 7, seed);
    EXPECT_EQ(c[0], 0);
    EXPECT_EQ(c[2], 0);
    EXPECT_TRUE(c[1] == 2 || c[1] == 3);
    EXPECT_TRUE(c[3] == 0 || c[3] == 1);
    EXPECT_TRUE(c[4] == 4 || c[4] == 5);
  }
}

TEST(Resampling, DegenerateInputs) {
  std::mt19937_64 rng(1);
  std::vector<std::size_t> idx{1, 2, 3};
  lowVarianceResample({0.0, 0.0}, 5, rng, idx);
  EXPECT_TRUE(idx.empty());
  lowVarianceResample({}, 5, rng, idx);
  EXPECT_TRUE(idx.empty());
  lowVarianceResample({1.0}, 3, rng, idx);
  EXPECT_EQ(idx, (std::vector<std::size_t>{0, 0, 0}));
}

TEST(Resampling, EffectiveSampleSize) {
  EXPECT_DOUBLE_EQ(effectiveSampleSize({0.25, 0.25, 0.25, 0.25}), 4.0);
  EXPECT_DOUBLE_EQ(effectiveSampleSize({1.0, 0.0, 0.0}), 1.0);
  EXPECT_NEAR(effectiveSampleSize({0.5, 0.5, 0.0}), 2.0, 1e-12);
  EXPECT_EQ(effectiveSampleSize({}), 0.0);
}

TEST(Resampling, KldBoundGrowsWithTheOccupiedBins) {
  EXPECT_EQ(kldBound(1, 0.05, 2.33), 1u);
  std::size_t prev = 1;
  for (std::size_t k = 2; k < 500; k += 17) {
    const std::size_t n = kldBound(k, 0.05, 2.33);
    EXPECT_GT(n, prev);
    prev = n;
  }
  // Fox 2003: for large k the bound approaches (k - 1) / (2 epsilon).
  const double n = static_cast<double>(kldBound(10001, 0.05, 2.33));
  EXPECT_NEAR(n / (10000 / 0.1), 1.0, 0.1);
  // A tighter epsilon needs more particles.
  EXPECT_GT(kldBound(50, 0.01, 2.33), kldBound(50, 0.05, 2.33));
}

}  // namespace
}  // namespace p3dx::localization
