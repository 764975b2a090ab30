#include "p3dx/localization/resampling.hpp"

#include <cmath>
#include <numeric>

namespace p3dx::localization {

double effectiveSampleSize(const std::vector<double>& normalized_weights) {
  double sum_sq = 0.0;
  for (const double w : normalized_weights) sum_sq += w * w;
  return sum_sq > 0.0 ? 1.0 / sum_sq : 0.0;
}

void lowVarianceResample(const std::vector<double>& weights, std::size_t count,
                         std::mt19937_64& rng, std::vector<std::size_t>& indices) {
  indices.clear();
  const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
  if (!(total > 0.0) || count == 0 || weights.empty()) return;
  const double step = total / static_cast<double>(count);
  std::uniform_real_distribution<double> u(0.0, step);
  const double r = u(rng);
  double c = weights[0];
  std::size_t i = 0;
  for (std::size_t m = 0; m < count; ++m) {
    const double target = r + static_cast<double>(m) * step;
    while (target > c && i + 1 < weights.size()) {
      ++i;
      c += weights[i];
    }
    indices.push_back(i);
  }
}

std::size_t kldBound(std::size_t k, double epsilon, double z) {
  if (k <= 1) return 1;
  // Wilson-Hilferty approximation of the chi-square quantile (Fox 2003, eq. 12).
  const double km1 = static_cast<double>(k - 1);
  const double a = 2.0 / (9.0 * km1);
  const double b = 1.0 - a + std::sqrt(a) * z;
  const double n = km1 / (2.0 * epsilon) * b * b * b;
  return static_cast<std::size_t>(std::ceil(n));
}

}  // namespace p3dx::localization
