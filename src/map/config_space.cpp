#include "p3dx/map/config_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "p3dx/io/memory.hpp"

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

// A row's free cells: far enough (acc, the squared distance up to need) and free themselves.
template <typename T>
void freeCells(const std::int16_t* __restrict acc, const T* __restrict dy,
               std::uint8_t* __restrict out, int w, std::int16_t need) {
  for (int x = 0; x < w; ++x) out[x] = static_cast<std::uint8_t>((acc[x] >= need) & (dy[x] != 0));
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
  std::vector<std::int16_t> sq(static_cast<std::size_t>(w + 2 * pad), 0);  // pads: non-free
  std::vector<std::int16_t> acc(static_cast<std::size_t>(w));
  auto reachOf = [&](int dy) { return reach[std::min(dy, big)]; };
  // The free cells of one row from its final column distances.
  auto freeRow = [&](int r, const auto* dy) {
    std::uint8_t* out = free_.data() + static_cast<std::size_t>(r) * w;
    if (big <= 127) {
      // The usual case (inflation up to 127 cells): the smallest k^2 + min(dy, big)^2 over the
      // 2 * taps + 1 columns around each cell, in 16-bit lanes the compiler vectorizes.
      std::int16_t* s = sq.data() + pad;
      for (int x = 0; x < w; ++x) {
        const int d = std::min<int>(dy[x], big);
        s[x] = static_cast<std::int16_t>(d * d);
      }
      std::copy(s, s + w, acc.begin());
      for (int k = 1; k <= taps; ++k) {
        const auto k2 = static_cast<std::int16_t>(k * k);
        const std::int16_t* left = s - k;
        const std::int16_t* right = s + k;
        std::int16_t* a = acc.data();
        for (int x = 0; x < w; ++x) {
          const auto m = static_cast<std::int16_t>(std::min(left[x], right[x]) + k2);
          a[x] = std::min(a[x], m);
        }
      }
      freeCells(acc.data(), dy, out, w, static_cast<std::int16_t>(need2));
      return;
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
  auto freeSample = [&](int i) {
    const Eigen::Vector2d uv = ua + d * (static_cast<double>(i) / n);
    if (!(uv.x() >= 0.0 && uv.y() >= 0.0 && uv.x() < w && uv.y() < h)) return false;
    return free_[static_cast<std::size_t>(uv.y()) * w + static_cast<std::size_t>(uv.x())] != 0;
  };
  constexpr int kStride = 8;
  for (int i = 0; i <= n; i += kStride) {
    if (!freeSample(i)) return false;
  }
  if (!freeSample(n)) return false;
  for (int i = 1; i < n; ++i) {
    if (i % kStride != 0 && !freeSample(i)) return false;
  }
  return true;
}

}  // namespace p3dx::map
