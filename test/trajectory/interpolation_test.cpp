#include "p3dx/trajectory/interpolation.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace p3dx::trajectory {
namespace {

// MATLAB pchip reference values, worked out by hand from Fritsch-Carlson / MATLAB's pchip.m:
// interior slopes are the weighted harmonic mean of the secants (0 at extrema), end slopes the
// three-point formula with MATLAB's sign and 3x-secant rules; value at the midpoint of a piece
// is (y0 + y1) / 2 + h (d0 - d1) / 8.
TEST(Pchip, MatchesHandComputedMatlabValuesOnAHump) {
  const std::vector<double> x{0, 1, 2, 3};
  const std::vector<double> y{0, 1, 1, 0};
  const std::vector<double> d = pchipSlopes(x, y);
  ASSERT_EQ(d.size(), 4u);
  EXPECT_NEAR(d[0], 1.5, 1e-14);  // ((2h1+h2) del1 - h1 del2) / (h1+h2) = 3/2
  EXPECT_NEAR(d[1], 0.0, 1e-14);  // flat neighbour
  EXPECT_NEAR(d[2], 0.0, 1e-14);
  EXPECT_NEAR(d[3], -1.5, 1e-14);
  const PiecewiseCubic p = pchip(x, y);
  EXPECT_NEAR(p.value(0.5), 0.6875, 1e-14);
  EXPECT_NEAR(p.value(1.5), 1.0, 1e-14);
  EXPECT_NEAR(p.value(2.5), 0.6875, 1e-14);
}

TEST(Pchip, MatchesHandComputedMatlabValuesOnNonUniformKnots) {
  const std::vector<double> x{0, 1, 3};
  const std::vector<double> y{0, 1, 5};
  const std::vector<double> d = pchipSlopes(x, y);
  EXPECT_NEAR(d[0], 2.0 / 3.0, 1e-14);
  EXPECT_NEAR(d[1], 9.0 / 7.0, 1e-14);  // w1 = 4/9, w2 = 5/9, dmin / (w1 del1/dmax + w2 del2/dmax)
  EXPECT_NEAR(d[2], 8.0 / 3.0, 1e-14);
  const PiecewiseCubic p = pchip(x, y);
  EXPECT_NEAR(p.value(0.5), 0.5 - 13.0 / 168.0, 1e-14);
  EXPECT_NEAR(p.value(2.0), 3.0 - 29.0 / 84.0, 1e-14);
}

TEST(Pchip, EndSlopeRulesOfMatlab) {
  // Three-point estimate 6.5 on turning data is limited to 3 * del1 = 3.
  EXPECT_NEAR(pchipSlopes({0, 1, 2}, {0, 1, -9})[0], 3.0, 1e-14);
  EXPECT_NEAR(pchipSlopes({0, 1, 2}, {0, 1, -9})[2], -15.5, 1e-14);
  // Three-point estimate -1 disagrees in sign with del1 = 1: zero.
  const std::vector<double> d = pchipSlopes({0, 1, 2}, {0, 1, 6});
  EXPECT_EQ(d[0], 0.0);
  EXPECT_NEAR(d[1], 5.0 / 3.0, 1e-14);  // harmonic mean of 1 and 5
  EXPECT_NEAR(d[2], 7.0, 1e-14);
}

TEST(Pchip, TwoKnotsGiveTheLine) {
  const PiecewiseCubic p = pchip({1, 3}, {2, 6});
  EXPECT_NEAR(p.value(2.0), 4.0, 1e-14);
  EXPECT_NEAR(p.derivative(2.5), 2.0, 1e-14);
  EXPECT_NEAR(p.secondDerivative(2.5), 0.0, 1e-14);
}

TEST(Pchip, IsMonotoneAndNeverOvershootsOnMonotoneData) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(0.01, 2.0);
  std::bernoulli_distribution flat(0.2);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> x{0.0};
    std::vector<double> y{0.0};
    for (int i = 0; i < 12; ++i) {
      x.push_back(x.back() + step(rng));
      y.push_back(y.back() + (flat(rng) ? 0.0 : step(rng) * step(rng)));
    }
    const PiecewiseCubic p = pchip(x, y);
    double prev = p.value(x.front());
    for (int k = 1; k <= 2000; ++k) {
      const double t = x.front() + (x.back() - x.front()) * k / 2000.0;
      const double v = p.value(t);
      EXPECT_GE(v, prev - 1e-12) << "trial " << trial << " t " << t;
      const int i = p.pieceIndex(t);
      EXPECT_GE(v, y[static_cast<std::size_t>(i)] - 1e-12);
      EXPECT_LE(v, y[static_cast<std::size_t>(i) + 1] + 1e-12);
      prev = v;
    }
  }
}

TEST(Interpolants, PassThroughTheKnotsAndAreC1) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> step(0.1, 1.5);
  std::normal_distribution<double> val(0.0, 3.0);
  std::vector<double> x{0.0};
  std::vector<double> y{val(rng)};
  for (int i = 0; i < 15; ++i) {
    x.push_back(x.back() + step(rng));
    y.push_back(val(rng));
  }
  for (const PiecewiseCubic& p : {pchip(x, y), notAKnotSpline(x, y)}) {
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(p.value(x[i]), y[i], 1e-12);
    for (int k = 1; k + 1 < static_cast<int>(x.size()); ++k) {
      const double xk = x[static_cast<std::size_t>(k)];
      EXPECT_NEAR(p.value(xk, k - 1), p.value(xk, k), 1e-11);
      EXPECT_NEAR(p.derivative(xk, k - 1), p.derivative(xk, k), 1e-10);
    }
  }
}

TEST(Spline, ReproducesACubicExactly) {
  auto f = [](double t) { return 2.0 * t * t * t - 3.0 * t * t + t - 5.0; };
  auto df = [](double t) { return 6.0 * t * t - 6.0 * t + 1.0; };
  for (const std::vector<double>& x : std::vector<std::vector<double>>{
           {0, 1, 2, 3}, {-1, 0.2, 0.3, 2.5, 4}, {0, 0.1, 0.5, 0.7, 1.9, 2.0, 3.3, 5.0, 5.1, 7}}) {
    std::vector<double> y;
    for (double t : x) y.push_back(f(t));
    const PiecewiseCubic p = notAKnotSpline(x, y);
    for (int k = 0; k <= 100; ++k) {
      const double t = x.front() - 0.5 + (x.back() - x.front() + 1.0) * k / 100.0;
      EXPECT_NEAR(p.value(t), f(t), 1e-9 * (1.0 + std::abs(f(t)))) << "n=" << x.size();
      EXPECT_NEAR(p.derivative(t), df(t), 1e-8 * (1.0 + std::abs(df(t))));
    }
  }
}

TEST(Spline, IsC2WithNotAKnotEnds) {
  const std::vector<double> x{0, 0.5, 1.7, 2.0, 3.1, 4.0};
  const std::vector<double> y{1, -2, 0.5, 3, 3, -1};
  const PiecewiseCubic p = notAKnotSpline(x, y);
  for (int k = 1; k + 1 < static_cast<int>(x.size()); ++k) {
    const double xk = x[static_cast<std::size_t>(k)];
    EXPECT_NEAR(p.secondDerivative(xk, k - 1), p.secondDerivative(xk, k), 1e-9);
  }
  // Not-a-knot: the third derivative is continuous across the second and penultimate knots.
  EXPECT_NEAR(p.coefs()[0][3], p.coefs()[1][3], 1e-9);
  EXPECT_NEAR(p.coefs()[3][3], p.coefs()[4][3], 1e-9);
}

TEST(Spline, FewKnotsFallBackAsMatlab) {
  // Three knots: the parabola through them.
  const PiecewiseCubic p = notAKnotSpline({0, 1, 3}, {1, 2, 10});  // y = x^2 + 1
  EXPECT_NEAR(p.value(2.0), 5.0, 1e-12);
  EXPECT_NEAR(p.value(0.5), 1.25, 1e-12);
  EXPECT_NEAR(p.secondDerivative(2.5), 2.0, 1e-12);
  // Two knots: the line.
  const PiecewiseCubic q = notAKnotSpline({0, 2}, {1, 5});
  EXPECT_NEAR(q.value(1.5), 4.0, 1e-14);
}

TEST(Interpolants, RejectBadKnots) {
  EXPECT_THROW(pchip({0}, {1}), std::invalid_argument);
  EXPECT_THROW(pchip({0, 1}, {1}), std::invalid_argument);
  EXPECT_THROW(pchip({0, 0, 1}, {1, 2, 3}), std::invalid_argument);
  EXPECT_THROW(notAKnotSpline({0, 2, 1, 3}, {1, 2, 3, 4}), std::invalid_argument);
  EXPECT_THROW(notAKnotSpline({0, NAN}, {1, 2}), std::invalid_argument);
}

}  // namespace
}  // namespace p3dx::trajectory
