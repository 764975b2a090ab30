#include "p3dx/localization/ziggurat.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace p3dx::localization {
namespace {

double normalCdf(double x) {
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

TEST(ZigguratNormal, IsAStandardNormal) {
  std::mt19937_64 rng(11);
  const ZigguratNormal normal;
  const int n = 400000;
  std::vector<double> draws(n);
  double sum = 0.0, sum2 = 0.0, sum3 = 0.0, sum4 = 0.0;
  for (double& d : draws) {
    d = normal(rng);
    sum += d;
    sum2 += d * d;
    sum3 += d * d * d;
    sum4 += d * d * d * d;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.005);  // 3 standard errors of the mean
  EXPECT_NEAR(var, 1.0, 0.007);
  EXPECT_NEAR(sum3 / n, 0.0, 0.02);  // skewness
  EXPECT_NEAR(sum4 / n, 3.0, 0.05);  // kurtosis
  // Kolmogorov-Smirnov distance to N(0, 1): the 0.1 % critical value is 1.95 / sqrt(n).
  std::sort(draws.begin(), draws.end());
  double ks = 0.0;
  for (int i = 0; i < n; ++i) {
    const double f = normalCdf(draws[static_cast<std::size_t>(i)]);
    ks = std::max({ks, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
  }
  EXPECT_LT(ks, 1.95 / std::sqrt(static_cast<double>(n)));
  // The tail beyond the ziggurat's base (3.44) and the wedges are drawn too, at their rates.
  const auto beyond = [&](double x) {
    return static_cast<double>(std::count_if(draws.begin(), draws.end(),
                                             [x](double d) { return std::abs(d) > x; })) /
           n;
  };
  EXPECT_NEAR(beyond(3.5), 2.0 * (1.0 - normalCdf(3.5)), 1.5e-4);
  EXPECT_NEAR(beyond(2.0), 2.0 * (1.0 - normalCdf(2.0)), 1.5e-3);
  EXPECT_GT(beyond(4.0), 0.0);
}

TEST(ZigguratNormal, IsDeterministicForASeed) {
  std::mt19937_64 a(3), b(3);
  const ZigguratNormal normal;
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(normal(a), normal(b));
}

}  // namespace
}  // namespace p3dx::localization
