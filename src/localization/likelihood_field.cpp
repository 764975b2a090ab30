#include "p3dx/localization/likelihood_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "p3dx/io/memory.hpp"
#include "p3dx/map/distance_transform.hpp"

namespace p3dx::localization {

namespace {

// Cell marks of the construction (one byte a cell, reused by the three transforms).
constexpr std::uint8_t kOpen = 0;     // not a reflector
constexpr std::uint8_t kInner = 1;    // a reflector whose 4-neighbours all are
constexpr std::uint8_t kSurface = 2;  // a reflector with an open 4-neighbour (or the map's edge)

// A function of a float memoized by the float's bits in a small open-addressing table: for
// the field's distances, which take few values over many cells.
class ExpMemo {
 public:
  template <typename F>
  double get(float key, F&& compute) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &key, sizeof bits);
    std::size_t slot = (bits * 2654435761u) >> (32 - kLogSize);
    for (std::size_t probes = 0; probes < kSize; ++probes) {
      Entry& e = table_[slot];
      if (!e.used) {
        e = {bits, true, compute()};
        return e.value;
      }
      if (e.bits == bits) return e.value;
      slot = (slot + 1) & (kSize - 1);
    }
    return compute();  // full: more distinct values than expected
  }

 private:
  static constexpr int kLogSize = 12;
  static constexpr std::size_t kSize = std::size_t{1} << kLogSize;
  struct Entry {
    std::uint32_t bits = 0;
    bool used = false;
    double value = 0.0;
  };
  std::vector<Entry> table_ = std::vector<Entry>(kSize);
};

// The unit normal (grid coordinates: u along the columns, v down the rows) of the surface cell
// (c, r) from the principal axes of the surface cells in the window around it, (0, 0) for
// corners, clutter and specks (they echo from any direction).
void surfaceNormal(const std::uint8_t* mark, int width, int height, int c, int r,
                   const LikelihoodFieldParams& params, float& nu, float& nv) {
  const int w = std::max(1, params.normal_window);
  double sxx = 0.0, syy = 0.0, sxy = 0.0, sx = 0.0, sy = 0.0;
  int cnt = 0;
  for (int dr = std::max(-w, -r); dr <= std::min(w, height - 1 - r); ++dr) {
    const std::uint8_t* row = mark + static_cast<std::size_t>(r + dr) * width;
    for (int dc = std::max(-w, -c); dc <= std::min(w, width - 1 - c); ++dc) {
      // Surface cells only: the two faces of a thick wall are not one line.
      if (row[c + dc] != kSurface) continue;
      sx += dc;
      sy += dr;
      sxx += dc * dc;
      syy += dr * dr;
      sxy += dc * dr;
      ++cnt;
    }
  }
  if (cnt < 3) return;  // an isolated speck
  const double mx = sx / cnt, my = sy / cnt;
  const double a = sxx / cnt - mx * mx, b = sxy / cnt - mx * my, d = syy / cnt - my * my;
  const double half_tr = 0.5 * (a + d);
  const double disc = std::sqrt(std::max(0.0, 0.25 * (a - d) * (a - d) + b * b));
  const double l_max = half_tr + disc, l_min = half_tr - disc;
  if (!(l_max > 0.0) || l_min / l_max > params.corner_ratio) return;  // a corner
  // The wall runs along the eigenvector of l_max, (cos ang, sin ang) in (col, row) axes; the
  // normal is perpendicular to it.
  const double ang = 0.5 * std::atan2(2.0 * b, a - d);
  nu = static_cast<float>(-std::sin(ang));
  nv = static_cast<float>(std::cos(ang));
}

}  // namespace

LikelihoodField::LikelihoodField(const map::OccupancyGrid& grid,
                                 const LikelihoodFieldParams& params)
    : params_(params),
      width_(grid.width()),
      height_(grid.height()),
      resolution_(grid.resolution()),
      inv_res_(1.0 / grid.resolution()),
      origin_x_(grid.origin().x),
      origin_y_(grid.origin().y),
      cos_(std::cos(grid.origin().theta)),
      sin_(std::sin(grid.origin().theta)) {
  if (width_ <= 0 || height_ <= 0) {
    throw std::invalid_argument("LikelihoodField: empty grid");
  }
  if (!(params.sigma_hit > 0.0)) {
    throw std::invalid_argument("LikelihoodField: sigma_hit must be > 0, got " +
                                std::to_string(params.sigma_hit));
  }
  if (!(params.max_dist > 0.0)) {
    throw std::invalid_argument("LikelihoodField: max_dist must be > 0, got " +
                                std::to_string(params.max_dist));
  }
  if (!(params.unknown_weight > 0.0 && params.unknown_weight <= 1.0)) {
    throw std::invalid_argument("LikelihoodField: unknown_weight must be in (0, 1], got " +
                                std::to_string(params.unknown_weight));
  }
  const int w = width_, h = height_;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  // Written straight into the records, with one mark and one index a cell besides: on this
  // project's virtual machines a fresh 4 KiB page costs over a microsecond to fault in, and a
  // dozen full-map arrays made the first construction in a process five times slower than a
  // repeated one (docs/performance.md, "p3dxd start-up"). The records, kept, on huge pages of
  // their own; the two temporaries from the heap, where a process that keeps freed memory
  // (p3dxd) has them from what it built before and hands them on to what it builds next.
  cells_.reserve(n);
  std::vector<std::uint8_t, io::UninitializedAllocator<std::uint8_t>> mark(n);
  std::vector<std::int32_t, io::UninitializedAllocator<std::int32_t>> nearest(n);
  const float max_dist = static_cast<float>(params.max_dist);
  bool any_reflector = false, any_open = false, any_wall = false;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * w + c;
      const map::CellState s = grid.at(c, r);
      const bool reflector = s == map::CellState::kOccupied ||
                             (s == map::CellState::kUnknown && params.unknown_reflects);
      mark[i] = reflector ? kInner : kOpen;
      any_reflector = any_reflector || reflector;
      any_open = any_open || !reflector;
      any_wall = any_wall || s == map::CellState::kOccupied;
      // Each record written whole once here (a resize would first write every one with zeros).
      FieldCell k;
      k.state = s == map::CellState::kFree       ? kFreeCell
                : s == map::CellState::kOccupied ? kOccupiedCell
                                                 : kUnknownCell;
      k.dist = max_dist;
      cells_.push_back(k);
    }
  }
  if (any_reflector) {
    // Surface cells: reflectors with a 4-neighbour that is not one; a wall's face is the set of
    // its surface cells (thick walls have two faces).
    auto open = [&](int c, int r) {
      return c < 0 || r < 0 || c >= w || r >= h || mark[static_cast<std::size_t>(r) * w + c] == 0;
    };
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const std::size_t i = static_cast<std::size_t>(r) * w + c;
        if (mark[i] != kOpen &&
            (open(c + 1, r) || open(c - 1, r) || open(c, r + 1) || open(c, r - 1))) {
          mark[i] = kSurface;
        }
      }
    }
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const std::size_t i = static_cast<std::size_t>(r) * w + c;
        if (mark[i] == kSurface) {
          surfaceNormal(mark.data(), w, h, c, r, params, cells_[i].normal_u, cells_[i].normal_v);
        }
      }
    }
    // Every cell: its nearest reflector, the distance to it, and (outside the reflectors) its
    // normal. The nearest reflector of an open cell is a surface cell, whose normal is its own.
    map::nearestSites(mark.data(), w, h, nearest.data());
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const std::size_t i = static_cast<std::size_t>(r) * w + c;
        const auto src = static_cast<std::uint32_t>(nearest[i]);
        const auto src_c = static_cast<int>(src % static_cast<std::uint32_t>(w));
        const auto src_r = static_cast<int>(src / static_cast<std::uint32_t>(w));
        FieldCell& k = cells_[i];
        k.wall_u = static_cast<float>(src_c) + 0.5f;
        k.wall_v = static_cast<float>(src_r) + 0.5f;
        if (mark[i] != kOpen) {
          k.reflector = 1;
          continue;
        }
        const FieldCell& s = cells_[src];
        k.normal_u = s.normal_u;
        k.normal_v = s.normal_v;
        const double d2 =
            static_cast<double>((c - src_c) * (c - src_c) + (r - src_r) * (r - src_r));
        const double cells = static_cast<float>(std::sqrt(d2));
        k.dist = static_cast<float>(std::min(cells * resolution_, params.max_dist));
      }
    }
    // Inside a reflector: the depth below its surface (distance to the nearest open cell minus
    // one cell), so that an end point deep inside a wall does not score as a hit on its surface
    // (that made the filter prefer poses that push the end points into the walls).
    if (any_open) {
      for (std::size_t i = 0; i < n; ++i) mark[i] = mark[i] == kOpen ? 1 : 0;
      map::siteDistances2(mark.data(), w, h, nearest.data());
      for (std::size_t i = 0; i < n; ++i) {
        if (mark[i] != 0) continue;
        const double depth = static_cast<float>(std::sqrt(static_cast<double>(nearest[i])));
        cells_[i].dist =
            static_cast<float>(std::min(std::max(0.0, depth - 1.0) * resolution_, params.max_dist));
      }
    }
    // Which reflector explains a cell: a wall when an occupied cell is (about) as near as the
    // nearest reflector, else unknown space. Measured against the occupied cells alone, so
    // that the unknown band behind a thin wall (end points a little too long) counts as the
    // wall, and unknown weighting does not push end points in front of walls.
    if (params.unknown_reflects) {
      if (any_wall) {
        for (std::size_t i = 0; i < n; ++i) mark[i] = cells_[i].state == kOccupiedCell ? 1 : 0;
        map::siteDistances2(mark.data(), w, h, nearest.data());
      }
      for (std::size_t i = 0; i < n; ++i) {
        const double to_wall =
            any_wall ? static_cast<float>(std::sqrt(static_cast<double>(nearest[i]))) * resolution_
                     : 1e300;
        cells_[i].nearest_unknown = to_wall > cells_[i].dist + 1.5 * resolution_ ? 1 : 0;
      }
    }
  }
  const double inv_two_sigma2 = 1.0 / (2.0 * params.sigma_hit * params.sigma_hit);
  // The distances are those of cell centres, a few hundred values below max_dist: the
  // exponential once per value (the same arithmetic, so the same likelihoods).
  ExpMemo gauss;
  for (FieldCell& k : cells_) {
    const double d = k.dist;
    // Far from every wall (clamped) means "no wall explains this echo": likelihood 0, the
    // random term of the mixture takes over.
    const double scale = k.nearest_unknown != 0 ? params.unknown_weight : 1.0;
    k.hit = d >= params.max_dist ? 0.0f : static_cast<float>(scale * gauss.get(k.dist, [&] {
      return std::exp(-d * d * inv_two_sigma2);
    }));
    k.has_wall = d < params.max_dist ? 1 : 0;
    k.has_normal = k.normal_u != 0.0f || k.normal_v != 0.0f ? 1 : 0;
  }
}

std::vector<std::int32_t> LikelihoodField::freeCells(double clearance) const {
  auto wanted = [&](std::size_t i) {
    return cells_[i].state == kFreeCell && cells_[i].dist >= clearance;
  };
  std::size_t count = 0;
  for (std::size_t i = 0; i < cells_.size(); ++i) count += wanted(i) ? 1 : 0;
  std::vector<std::int32_t> cells;
  cells.reserve(count);  // counted first: no copies of a growing vector
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    if (wanted(i)) cells.push_back(static_cast<std::int32_t>(i));
  }
  return cells;
}

double LikelihoodField::distance(int col, int row) const {
  if (col < 0 || row < 0 || col >= width_ || row >= height_) return params_.max_dist;
  return cells_[static_cast<std::size_t>(row) * width_ + col].dist;
}

double LikelihoodField::distanceAt(const Eigen::Vector2d& p_world) const {
  const int idx = cellIndex(p_world.x(), p_world.y());
  return idx < 0 ? params_.max_dist
                 : static_cast<double>(cells_[static_cast<std::size_t>(idx)].dist);
}

}  // namespace p3dx::localization
