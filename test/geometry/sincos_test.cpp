#include "p3dx/geometry/sincos.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "p3dx/geometry/pose2.hpp"

namespace p3dx::geometry {
namespace {

TEST(SinCos, MatchesTheLibraryOverHeadingsAndTurns) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> heading(-kPi, kPi), wide(-1e5, 1e5);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double a = i % 4 == 0 ? wide(rng) : heading(rng);
    double s = 0.0, c = 0.0;
    sinCos(a, s, c);
    worst = std::max({worst, std::abs(s - std::sin(a)), std::abs(c - std::cos(a))});
  }
  EXPECT_LT(worst, 4e-16);
  // The quadrant boundaries and exact values.
  for (int q = -8; q <= 8; ++q) {
    const double a = q * kPi / 4.0;
    double s = 0.0, c = 0.0;
    sinCos(a, s, c);
    EXPECT_NEAR(s, std::sin(a), 4e-16) << a;
    EXPECT_NEAR(c, std::cos(a), 4e-16) << a;
  }
  double s = 1.0, c = 0.0;
  sinCos(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
}

TEST(SinCos, OutsideItsRangeItIsTheLibrarys) {
  double s = 0.0, c = 0.0;
  sinCos(3e7, s, c);
  EXPECT_EQ(s, std::sin(3e7));
  EXPECT_EQ(c, std::cos(3e7));
  sinCos(std::numeric_limits<double>::quiet_NaN(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

}  // namespace
}  // namespace p3dx::geometry
