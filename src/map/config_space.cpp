#include "p3dx/map/config_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "p3dx/io/memory.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace p3dx::map {
namespace {

// Clearance (m) of a cell whose nearest non-free cell centre is sqrt(d2) cells away, as the
// field has always been defined: the transform measures centre to centre; the obstacle cell's
// near edge is half a cell closer, so subtract it: clearance never overstates the room.
double clearanceOf(long long d2, double res) {
  const float d = static_cast<float>(std::sqrt(static_cast<double>(d2)));
  return std::max(0.0, (static_cast<double>(d) - 0.5) * res);
}

// One row of the top-down sweep: rows to the nearest non-free cell above, this one included,
// saturating at the type's largest value. Separate (restrict) pointers, so that the compiler
// vectorizes it.
template <typename T>
void sweepDown(const CellState* __restrict cells, const T* __restrict up, T* __restrict out,
               int w) {
  static_assert(static_cast<int>(CellState::kFree) == 0, "a free cell is the byte 0");
  constexpr T kTop = std::numeric_limits<T>::max();
  const auto* raw = reinterpret_cast<const std::uint8_t*>(cells);
  for (int c = 0; c < w; ++c) {
    // All ones for a free cell, else zero: no branch in the loop.
    const auto keep = static_cast<T>(raw[c] == 0 ? kTop : 0);
    out[c] = static_cast<T>((up[c] + (up[c] != kTop ? 1 : 0)) & keep);
  }
}

// One row of the bottom-up sweep: the nearer of this row's distance and the row below's + 1.
template <typename T>
void sweepUp(const T* __restrict down, T* __restrict out, int w) {
  constexpr T kTop = std::numeric_limits<T>::max();
  for (int c = 0; c < w; ++c) {
    const auto below = static_cast<T>(down[c] + (down[c] != kTop ? 1 : 0));
    out[c] = std::min(out[c], below);
  }
}

// Column distances (Felzenszwalb and Huttenlocher 2012, first pass) into `column`: rows to the
// nearest non-free cell of the same column, the rows above and below the map counting as
// non-free, saturating at T's largest value. A sweep top down over whole rows, then one bottom
// up that finishes each row and hands it to freeRow(r, row's distances) while it is in the cache.
template <typename T, typename FreeRow>
void columnDistances(const CellState* cells, int w, int h, T* column, FreeRow&& freeRow) {
  for (int c = 0; c < w; ++c) column[c] = cells[c] == CellState::kFree ? 1 : 0;
  for (int r = 1; r < h; ++r) {
    const std::size_t row = static_cast<std::size_t>(r) * w;
    sweepDown(cells + row, column + row - w, column + row, w);
  }
  T* last = column + static_cast<std::size_t>(h - 1) * w;
  for (int c = 0; c < w; ++c) last[c] = std::min<T>(last[c], 1);
  freeRow(h - 1, static_cast<const T*>(last));
  for (int r = h - 2; r >= 0; --r) {
    const std::size_t row = static_cast<std::size_t>(r) * w;
    sweepUp(column + row + w, column + row, w);
    freeRow(r, static_cast<const T*>(column + row));
  }
}

// A row's cells whose own column distance is at least `least` (and not 0: free themselves).
inline void freeCells(const std::uint8_t* __restrict dy, std::uint8_t* __restrict out, int w,
                      std::uint8_t least) {
  for (int x = 0; x < w; ++x) out[x] = static_cast<std::uint8_t>((dy[x] >= least) & (dy[x] != 0));
}

// Keeps free the cells whose columns on both sides at one offset (left[x], right[x]) have a
// column distance of at least `least`.
inline void lettingFree(const std::uint8_t* __restrict left, const std::uint8_t* __restrict right,
                        std::uint8_t* __restrict out, int w, std::uint8_t least) {
  for (int x = 0; x < w; ++x) {
    out[x] = static_cast<std::uint8_t>(out[x] & (std::min(left[x], right[x]) >= least));
  }
}

// 1 when min(p[-k], p[k]) >= least[k] for k = 1 .. sizeof...(I), unrolled (one expression)
// so that the loop over a row around it vectorizes.
template <std::size_t... I>
inline int bothSidesLet(const std::uint8_t* p, const std::uint8_t* least,
                        std::index_sequence<I...> /*offsets - 1*/) {
  constexpr int kAll = 1;
  return (
      kAll & ... &
      static_cast<int>(std::min(p[-static_cast<std::ptrdiff_t>(I + 1)], p[I + 1]) >= least[I + 1]));
}

// The free cells of a row of width w from its column distances dy: a cell is free
// when dy[x] >= least[0] (and not 0) and every column at offset 1 <= k <= K has a column
// distance of at least least[k], the columns beyond the row counting as 0. The columns in
// [K, w - K) need no bounds: there the compiler vectorizes the loop with all K offsets in one
// pass over the row.
// (Kept out of line: inlined into its caller, GCC 12 vectorizes it with a third more
// instructions.)
template <int K>
[[gnu::noinline]] void freeSpan(const std::uint8_t* __restrict dy, std::uint8_t* __restrict out,
                                int w, const std::uint8_t* least_in) {
  std::uint8_t least[K + 1];
  std::copy(least_in, least_in + K + 1, least);
  auto at = [&](int x) { return x >= 0 && x < w ? dy[x] : std::uint8_t{0}; };
  auto edge = [&](int x) {
    bool ok = dy[x] >= least[0] && dy[x] != 0;
    for (int k = 1; k <= K; ++k) ok = ok && std::min(at(x - k), at(x + k)) >= least[k];
    out[x] = ok ? 1 : 0;
  };
  const int lo = std::min(K, w);
  const int hi = std::max(lo, w - K);
  for (int x = 0; x < lo; ++x) edge(x);
  for (int x = lo; x < hi; ++x) {
    out[x] = static_cast<std::uint8_t>((dy[x] >= least[0]) & (dy[x] != 0) &
                                       bothSidesLet(dy + x, least, std::make_index_sequence<K>()));
  }
  for (int x = hi; x < w; ++x) edge(x);
}

// freeSpan<K> for K = taps when it is small (the usual inflations at the usual resolutions),
// false otherwise.
template <int K = 0>
bool freeRowFixed(int taps, const std::uint8_t* dy, std::uint8_t* out, int w,
                  const std::uint8_t* least) {
  if constexpr (K > 16) {
    return false;
  } else {
    if (taps != K) return freeRowFixed<K + 1>(taps, dy, out, w, least);
    freeSpan<K>(dy, out, w, least);
    return true;
  }
}

}  // namespace

ConfigSpace::ConfigSpace(OccupancyGrid grid, const ConfigSpaceParams& params)
    : grid_(std::move(grid)), params_(params) {
  if (!(params.robot_radius >= 0.0) || !(params.margin >= 0.0)) {
    throw MapError("configuration space: robot_radius and margin must be >= 0");
  }
  const int w = grid_.width();
  const int h = grid_.height();
  if (h > std::numeric_limits<std::uint16_t>::max() - 1) {  // the wide distances' range
    throw MapError("configuration space: maps of more than 65534 rows are not supported, got " +
                   std::to_string(h));
  }
  const std::size_t n = static_cast<std::size_t>(w) * h;
  const CellState* cells = grid_.cells().data();

  // Free mask: the squared distance that is enough, as the smallest integer whose clearance
  // (computed as clearance() does) reaches the inflation.
  const double res = grid_.resolution();
  const double need = inflation();
  long long need2 = static_cast<long long>(std::floor(std::pow(need / res + 0.5, 2))) - 2;
  need2 = std::max(0LL, need2);
  while (clearanceOf(need2, res) < need) ++need2;
  while (need2 > 0 && clearanceOf(need2 - 1, res) >= need) --need2;
  // A column q whose nearest non-free cell is dy rows away blocks the cells x of its row with
  // (x - q)^2 + dy^2 < need2: |x - q| <= reach[dy]. reach[dy] for dy up to `big`, beyond which
  // no column blocks anything (reach -1); the columns left and right of the map are non-free.
  const int big = static_cast<int>(std::sqrt(static_cast<double>(need2))) + 1;
  std::vector<int> reach(static_cast<std::size_t>(big) + 1, -1);
  for (long long dy = 0; dy <= big; ++dy) {
    long long k = -1;
    while ((k + 1) * (k + 1) + dy * dy < need2) ++k;
    reach[static_cast<std::size_t>(dy)] = static_cast<int>(k);
  }
  const int taps = reach[0];  // the widest reach, of a non-free cell
  const int pad = std::max(taps, 0);
  // The usual case (inflation up to 127 cells): the column at distance k blocks a cell unless
  // its column distance is at least least[k], the smallest t with t^2 + k^2 >= need2 (at most
  // big); a cell is free when it is and every column within taps lets it be.
  std::vector<std::uint8_t> least(static_cast<std::size_t>(pad) + 1, 0);
  for (int k = 0; k <= taps; ++k) {
    int t = 0;
    while (static_cast<long long>(t) * t + static_cast<long long>(k) * k < need2) ++t;
    least[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(t);
  }
  std::vector<std::uint8_t> padded(static_cast<std::size_t>(w + 2 * pad), 0);  // pads: non-free
  auto reachOf = [&](int dy) { return reach[std::min(dy, big)]; };
  // The free cells of one row from its final column distances.
  auto freeRow = [&](int r, const auto* dy) {
    std::uint8_t* out = free_.data() + static_cast<std::size_t>(r) * w;
    if constexpr (sizeof(*dy) == 1) {
      if (taps >= 0 && freeRowFixed(taps, dy, out, w, least.data())) return;
      if (big <= 127) {
        // One pass a column offset over bytes, which the compiler vectorizes.
        std::uint8_t* row = padded.data() + pad;
        std::copy(dy, dy + w, row);
        freeCells(row, out, w, least[0]);
        for (int k = 1; k <= taps; ++k) {
          lettingFree(row - k, row + k, out, w, least[static_cast<std::size_t>(k)]);
        }
        return;
      }
    }
    // A large inflation in cells: constant work a cell whatever the reach, one sweep left to
    // right (columns blocking to their right), one right to left.
    int blocked_to = -1 + taps;  // rightmost cell blocked from the left so far
    for (int x = 0; x < w; ++x) {
      blocked_to = std::max(blocked_to, x + reachOf(dy[x]));
      out[x] = blocked_to >= x || dy[x] == 0 ? 0 : 1;
    }
    int blocked_from = w - taps;  // leftmost cell blocked from the right so far
    for (int x = w - 1; x >= 0; --x) {
      blocked_from = std::min(blocked_from, x - reachOf(dy[x]));
      out[x] = blocked_from <= x ? 0 : out[x];
    }
  };

  // The column distances are kept in one byte a cell (clearance() saturates at kSaturation
  // cells). The free mask needs them exact up to `big`: past 254 cells of inflation they are
  // computed in two bytes first, then narrowed.
  io::reserveHuge(free_, n);
  free_.resize(n);
  if (big < kSaturation) {
    io::reserveHuge(column_, n);
    column_.resize(n);  // not zeroed: written whole
    columnDistances(cells, w, h, column_.data(), freeRow);
  } else {
    std::vector<std::uint16_t, io::UninitializedAllocator<std::uint16_t>> wide(n);
    columnDistances(cells, w, h, wide.data(), freeRow);
    column_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      column_[i] = static_cast<std::uint8_t>(std::min<std::uint16_t>(wide[i], kSaturation));
    }
  }
}

long long ConfigSpace::squaredDistance(int col, int row, long long limit) const {
  const int w = grid_.width();
  const std::uint8_t* dy = column_.data() + static_cast<std::size_t>(row) * w;
  // A saturated column distance (kSaturation) is a lower bound, so best is exact below
  // kSaturation^2 and at least that otherwise: clamped there.
  constexpr long long kTop = static_cast<long long>(kSaturation) * kSaturation;
  long long best = static_cast<long long>(dy[col]) * dy[col];
  // Columns further than sqrt(best) cannot be nearer; the columns beyond the map's left and
  // right edges are non-free. Past sqrt(limit) the caller knows enough.
  for (long long k = 1; k * k < best && k * k < limit; ++k) {
    const long long k2 = k * k;
    const int left = col - static_cast<int>(k);
    const int right = col + static_cast<int>(k);
    const long long dl = left < 0 ? 0 : dy[left];
    const long long dr = right >= w ? 0 : dy[right];
    best = std::min(best, k2 + std::min(dl, dr) * std::min(dl, dr));
  }
  return std::min(best, kTop);
}

double ConfigSpace::clearance(int col, int row) const {
  if (!grid_.inBounds(col, row)) return 0.0;
  return clearanceOf(squaredDistance(col, row), grid_.resolution());
}
bool ConfigSpace::hasClearance(const Eigen::Vector2d& p_world, double required) const {
  int c = 0;
  int r = 0;
  if (!grid_.worldToCell(p_world, c, r)) return 0.0 >= required;
  // A free cell of the mask has a clearance of at least the inflation (which clearance()
  // computes with no limit, so at most what is computed below).
  if (required <= inflation() &&
      free_[static_cast<std::size_t>(r) * static_cast<std::size_t>(grid_.width()) +
            static_cast<std::size_t>(c)] != 0) {
    return true;
  }
  const double res = grid_.resolution();
  // The squared distance whose clearance is `required`, rounded down a little: cells at least
  // that far are then decided by their exact clearance.
  const double cells = std::max(0.0, required / res + 0.5);
  const auto limit = static_cast<long long>(std::min(cells * cells, 1e18)) + 2;
  return clearanceOf(squaredDistance(c, r, limit), res) >= required;
}

double ConfigSpace::clearanceAt(const Eigen::Vector2d& p_world) const {
  int c = 0;
  int r = 0;
  if (!grid_.worldToCell(p_world, c, r)) return 0.0;
  return clearance(c, r);
}

double ConfigSpace::clearanceInterpolated(const Eigen::Vector2d& p_world) const {
  const Eigen::Vector2d uv = grid_.worldToGrid(p_world) - Eigen::Vector2d(0.5, 0.5);
  const double fu = std::floor(uv.x());
  const double fv = std::floor(uv.y());
  const int c0 = static_cast<int>(fu);
  const int r0 = static_cast<int>(fv);
  const double a = uv.x() - fu;
  const double b = uv.y() - fv;
  const double v00 = clearance(c0, r0);
  const double v10 = clearance(c0 + 1, r0);
  const double v01 = clearance(c0, r0 + 1);
  const double v11 = clearance(c0 + 1, r0 + 1);
  return (1 - a) * (1 - b) * v00 + a * (1 - b) * v10 + (1 - a) * b * v01 + a * b * v11;
}

bool ConfigSpace::isFree(int col, int row) const {
  if (!grid_.inBounds(col, row)) return false;
  return free_[static_cast<std::size_t>(row) * grid_.width() + col] != 0;
}

bool ConfigSpace::isFreeAt(const Eigen::Vector2d& p_world) const {
  int c = 0;
  int r = 0;
  if (!grid_.worldToCell(p_world, c, r)) return false;
  return isFree(c, r);
}

bool ConfigSpace::segmentFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const double len = (b - a).norm();
  const double step = 0.5 * grid_.resolution();
  const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
  // The samples a + (b - a) i / n, in grid coordinates (the map's placement is affine, so one
  // transform of the ends does). Every 8th sample first: a blocked segment usually shows it
  // there, and the answer does not depend on the order.
  const Eigen::Vector2d ua = grid_.worldToGrid(a);
  const Eigen::Vector2d d = grid_.worldToGrid(b) - ua;
  const int w = grid_.width();
  const int h = grid_.height();
  // Both ends a pixel or more inside the map: every sample is inside (its rounding is far below
  // a pixel), no bounds to check.
  const Eigen::Vector2d ub = ua + d;
  const bool inner = std::min(ua.x(), ub.x()) >= 1.0 && std::min(ua.y(), ub.y()) >= 1.0 &&
                     std::max(ua.x(), ub.x()) <= w - 1.0 && std::max(ua.y(), ub.y()) <= h - 1.0;
  auto freeSample = [&](int i) {
    const Eigen::Vector2d uv = ua + d * (static_cast<double>(i) / n);
    if (!inner && !(uv.x() >= 0.0 && uv.y() >= 0.0 && uv.x() < w && uv.y() < h)) return false;
    // Through int: non-negative and in the map, the same truncation, cheaper than to size_t.
    return free_[static_cast<std::size_t>(static_cast<int>(uv.y())) * w +
                 static_cast<std::size_t>(static_cast<int>(uv.x()))] != 0;
  };
  constexpr int kStride = 8;
  for (int i = 0; i <= n; i += kStride) {
    if (!freeSample(i)) return false;
  }
  if (!freeSample(n)) return false;
#if defined(__SSE2__)
  if (inner && static_cast<long long>(w) * h < (1LL << 31)) {
    // The rest two samples at a time, with freeSample's arithmetic (the same cells; the 8th
    // samples again, which changes nothing).
    const __m128d ax = _mm_set1_pd(ua.x()), ay = _mm_set1_pd(ua.y());
    const __m128d dx = _mm_set1_pd(d.x()), dy = _mm_set1_pd(d.y());
    const __m128d count = _mm_set1_pd(static_cast<double>(n));
    const __m128d width = _mm_set1_pd(static_cast<double>(w));
    const __m128d two = _mm_set1_pd(2.0);
    __m128d ii = _mm_set_pd(2.0, 1.0);
    const std::uint8_t* mask = free_.data();
    int i = 1;
    for (; i + 1 < n; i += 2) {
      const __m128d t = _mm_div_pd(ii, count);
      const __m128d x = _mm_add_pd(ax, _mm_mul_pd(dx, t));
      const __m128d y = _mm_add_pd(ay, _mm_mul_pd(dy, t));
      // row * w + column, exact in doubles, then ints (below 2^31).
      const __m128d col = _mm_cvtepi32_pd(_mm_cvttpd_epi32(x));
      const __m128d row = _mm_cvtepi32_pd(_mm_cvttpd_epi32(y));
      const __m128i idx = _mm_cvttpd_epi32(_mm_add_pd(_mm_mul_pd(row, width), col));
      const int i0 = _mm_cvtsi128_si32(idx);
      const int i1 = _mm_cvtsi128_si32(_mm_shuffle_epi32(idx, 1));
      if (mask[i0] == 0 || mask[i1] == 0) return false;
      ii = _mm_add_pd(ii, two);
    }
    for (; i < n; ++i) {
      if (!freeSample(i)) return false;
    }
    return true;
  }
#endif
  for (int i = 1; i < n; ++i) {
    if (i % kStride != 0 && !freeSample(i)) return false;
  }
  return true;
}

}  // namespace p3dx::map
