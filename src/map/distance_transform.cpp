#include "p3dx/map/distance_transform.hpp"

#include <algorithm>
#include <cstddef>
#include <vector>

namespace p3dx::map {

namespace {

// Along one row: arg[q] = the p minimising (q - p)^2 + f[p] (f < 0: no site; -1 when none at
// all), the lower envelope of the parabolas (Felzenszwalb and Huttenlocher 2012, fig. 2). The
// parabolas' intersections s(a, b) = (F(b) - F(a)) / (2 (b - a)), F(p) = f[p] + p^2, are
// compared cross-multiplied, in integers: no division (most of the time of the floating-point
// form) and no rounding.
void lowerEnvelope(const std::int64_t* f, int n, int* arg, int* v) {
  auto big = [f](int p) { return f[p] + static_cast<std::int64_t>(p) * p; };
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] < 0) continue;
    const std::int64_t fq = big(q);
    // Parabola v[k] is hidden when s(v[k], q) <= s(v[k - 1], v[k]).
    while (k > 0) {
      const int b = v[k], a = v[k - 1];
      const std::int64_t fb = big(b);
      if ((fq - fb) * (b - a) <= (fb - big(a)) * (q - b)) {
        --k;
      } else {
        break;
      }
    }
    v[++k] = q;
  }
  if (k < 0) {
    std::fill(arg, arg + n, -1);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    // The next parabola takes over past s(v[j], v[j + 1]) < q.
    while (j < k &&
           big(v[j + 1]) - big(v[j]) < 2 * static_cast<std::int64_t>(q) * (v[j + 1] - v[j])) {
      ++j;
    }
    arg[q] = v[j];
  }
}

// The transform into `out`: per cell the nearest site's index (squared = false) or the squared
// distance to it.
void transform(const std::uint8_t* site, int width, int height, std::int32_t* nearest,
               bool squared) {
  if (width <= 0 || height <= 0) return;
  const int w = width, h = height;
  // Columns: the nearest site row of each cell's column, the upper one of two equally near,
  // -1 when the column has none. Top down, the nearest at or above; bottom up, the nearer of
  // that and the nearest at or below (whole rows at a time: the memory is walked in order).
  for (int c = 0; c < w; ++c) nearest[c] = site[c] != 0 ? 0 : -1;
  for (int r = 1; r < h; ++r) {
    const std::uint8_t* s = site + static_cast<std::size_t>(r) * w;
    const std::int32_t* up = nearest + static_cast<std::size_t>(r - 1) * w;
    std::int32_t* out = nearest + static_cast<std::size_t>(r) * w;
    for (int c = 0; c < w; ++c) out[c] = s[c] != 0 ? r : up[c];
  }
  std::vector<std::int32_t> below(static_cast<std::size_t>(w), -1);
  for (int r = h - 1; r >= 0; --r) {
    const std::uint8_t* s = site + static_cast<std::size_t>(r) * w;
    std::int32_t* out = nearest + static_cast<std::size_t>(r) * w;
    for (int c = 0; c < w; ++c) {
      if (s[c] != 0) below[static_cast<std::size_t>(c)] = r;
      const std::int32_t a = out[c], b = below[static_cast<std::size_t>(c)];
      if (b >= 0 && (a < 0 || b - r < r - a)) out[c] = b;
    }
  }
  // Rows: the nearest of the columns' nearest sites, written over the row's column results.
  std::vector<std::int64_t> f(static_cast<std::size_t>(w));
  std::vector<int> arg(static_cast<std::size_t>(w)), v(static_cast<std::size_t>(w));
  std::vector<std::int32_t> rows(static_cast<std::size_t>(w));
  for (int r = 0; r < h; ++r) {
    std::int32_t* out = nearest + static_cast<std::size_t>(r) * w;
    for (int c = 0; c < w; ++c) {
      const std::int32_t sr = out[c];
      rows[static_cast<std::size_t>(c)] = sr;
      f[static_cast<std::size_t>(c)] = sr < 0 ? -1 : static_cast<std::int64_t>(r - sr) * (r - sr);
    }
    lowerEnvelope(f.data(), w, arg.data(), v.data());
    if (squared) {
      for (int c = 0; c < w; ++c) {
        const int p = arg[static_cast<std::size_t>(c)];
        out[c] = p < 0 ? -1 : (c - p) * (c - p) + static_cast<int>(f[static_cast<std::size_t>(p)]);
      }
    } else {
      for (int c = 0; c < w; ++c) {
        const int p = arg[static_cast<std::size_t>(c)];
        out[c] = p < 0 ? -1 : rows[static_cast<std::size_t>(p)] * w + p;
      }
    }
  }
}

}  // namespace

void nearestSites(const std::uint8_t* site, int width, int height, std::int32_t* nearest) {
  transform(site, width, height, nearest, false);
}

void siteDistances2(const std::uint8_t* site, int width, int height, std::int32_t* dist2) {
  transform(site, width, height, dist2, true);
}

}  // namespace p3dx::map
