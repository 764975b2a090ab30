#include "p3dx/map/distance_transform.hpp"

#include <algorithm>
#include <cstddef>
#include <vector>

namespace p3dx::map {

namespace {

// One row of the columns' pass down: a site's own row, else the nearest site row above.
// Separate arrays (restrict): the loop vectorizes without run-time overlap checks.
void columnDown(const std::uint8_t* __restrict s, const std::int32_t* __restrict up,
                std::int32_t* __restrict row, int w, int r) {
  for (int c = 0; c < w; ++c) {
    const std::int32_t above = up[c];  // read whatever the site: no branch in the loop
    row[c] = s[c] != 0 ? r : above;
  }
}

// One row of the columns' pass up: the nearer of the site row above (`row`) and the one at or
// below (`below`, updated), the upper one of two equally near.
void columnUp(const std::uint8_t* __restrict s, std::int32_t* __restrict below,
              std::int32_t* __restrict row, int w, int r) {
  for (int c = 0; c < w; ++c) {
    const std::int32_t old = below[c];
    const std::int32_t b = s[c] != 0 ? r : old;
    below[c] = b;
    const std::int32_t a = row[c];
    const bool take = (b >= 0) & ((a < 0) | (b - r < r - a));
    row[c] = take ? b : a;
  }
}

// The transform into `out`: per cell the nearest site's index (squared = false) or the squared
// distance to it.
void transform(const std::uint8_t* site, int width, int height, std::int32_t* out, bool squared) {
  if (width <= 0 || height <= 0) return;
  const int w = width, h = height;
  // Columns: the nearest site row of each cell's column, the upper one of two equally near,
  // -1 when the column has none. Top down, the nearest at or above; bottom up, the nearer of
  // that and the nearest at or below (whole rows at a time: the memory is walked in order, and
  // the selections without branches vectorize).
  for (int c = 0; c < w; ++c) out[c] = site[c] != 0 ? 0 : -1;
  for (int r = 1; r < h; ++r) {
    columnDown(site + static_cast<std::size_t>(r) * w, out + static_cast<std::size_t>(r - 1) * w,
               out + static_cast<std::size_t>(r) * w, w, r);
  }
  std::vector<std::int32_t> below(static_cast<std::size_t>(w), -1);
  for (int r = h - 1; r >= 0; --r) {
    columnUp(site + static_cast<std::size_t>(r) * w, below.data(),
             out + static_cast<std::size_t>(r) * w, w, r);
  }
  // Rows: along each row, the lower envelope of the parabolas (q - p)^2 + f(p), f(p) the
  // squared distance to column p's nearest site (Felzenszwalb and Huttenlocher 2012, fig. 2),
  // kept with F(p) = f(p) + p^2. Two parabolas' intersection s(a, b) = (F(b) - F(a)) /
  // (2 (b - a)) is compared cross-multiplied, in integers: no division and no rounding. Each
  // parabola of the envelope then writes the run of cells it is lowest over, up to its
  // intersection with the next (a cell on the intersection keeps the left one). A site of the
  // row itself (f = 0) is nearer than any column beyond it to every cell on its other side, so
  // the cells between two of them depend only on the columns between: each such block is
  // written as soon as its right site is reached and the envelope starts again from that site.
  std::vector<int> v(static_cast<std::size_t>(w));
  std::vector<std::int64_t> fv(static_cast<std::size_t>(w));
  std::vector<std::int32_t> sv(static_cast<std::size_t>(w));
  for (int r = 0; r < h; ++r) {
    std::int32_t* row = out + static_cast<std::size_t>(r) * w;
    int k = -1;
    int next = 0;  // the first cell not yet written
    // Writes the cells [next, last) from the envelope v[0..k]: parabola j is lowest over the
    // cells with 2 q (b - p) <= F(b) - F(p) for the next parabola b; the last takes the rest.
    auto write = [&](int last) {
      int q = next;
      for (int j = 0; j <= k && q < last; ++j) {
        const int p = v[static_cast<std::size_t>(j)];
        int end = last;
        if (j < k) {
          const std::int64_t num =
              fv[static_cast<std::size_t>(j + 1)] - fv[static_cast<std::size_t>(j)];
          const std::int64_t den =
              2 * static_cast<std::int64_t>(v[static_cast<std::size_t>(j + 1)] - p);
          end = q;
          while (end < last && end * den <= num) ++end;
        }
        if (squared) {
          const std::int64_t fp =
              fv[static_cast<std::size_t>(j)] - static_cast<std::int64_t>(p) * p;
          for (; q < end; ++q) row[q] = static_cast<std::int32_t>((q - p) * (q - p) + fp);
        } else {
          std::fill(row + q, row + end, sv[static_cast<std::size_t>(j)] * w + p);
          q = end;
        }
      }
      next = last;
    };
    // A site of the row at q (its F is fq): its own nearest, and the envelope starts again
    // from it.
    auto restartAt = [&](int q, std::int64_t fq) {
      row[q] = squared ? 0 : r * w + q;
      next = q + 1;
      v[0] = q;
      fv[0] = fq;
      sv[0] = r;
      k = 0;
    };
    for (int q = 0; q < w; ++q) {
      const std::int32_t sr = row[q];
      if (sr < 0) continue;
      if (sr == r && next == q) {
        // A site right after written cells (a run of sites): nothing before it to write.
        restartAt(q, static_cast<std::int64_t>(q) * q);
        continue;
      }
      const std::int64_t dr = r - sr;
      const std::int64_t fq = dr * dr + static_cast<std::int64_t>(q) * q;
      // Parabola v[k] is hidden when s(v[k], q) <= s(v[k - 1], v[k]).
      while (k > 0) {
        const int b = v[static_cast<std::size_t>(k)], a = v[static_cast<std::size_t>(k - 1)];
        const std::int64_t fb = fv[static_cast<std::size_t>(k)];
        if ((fq - fb) * (b - a) <= (fb - fv[static_cast<std::size_t>(k - 1)]) * (q - b)) {
          --k;
        } else {
          break;
        }
      }
      ++k;
      v[static_cast<std::size_t>(k)] = q;
      fv[static_cast<std::size_t>(k)] = fq;
      sv[static_cast<std::size_t>(k)] = sr;
      if (sr == r) {
        // A site of the row: the block before it is complete.
        if (next < q) write(q);
        restartAt(q, fq);
      }
    }
    if (k < 0) {
      std::fill(row, row + w, -1);
      continue;
    }
    if (next < w) write(w);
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
