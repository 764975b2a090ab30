#include "mixed_cells.hpp"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace p3dx::planning {

namespace {

// Bit x set where p[x] != 0, for x < n <= 16 (p + n <= end): sixteen bytes at once where they
// lie before end, else eight bytes at a time (the high bit of each non-zero byte, gathered into
// one byte by a multiplication).
std::uint32_t nonzeroBits(const std::uint8_t* p, int n, const std::uint8_t* end) {
#if defined(__SSE2__)
  if (end - p >= 16) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
    const auto zero =
        static_cast<std::uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, _mm_setzero_si128())));
    return ~zero & ((1U << n) - 1U);
  }
#endif
  std::uint32_t bits = 0;
  int x = 0;
  for (; x + 8 <= n; x += 8) {
    std::uint64_t v = 0;
    std::memcpy(&v, p + x, sizeof v);
    constexpr std::uint64_t kLow7 = 0x7f7f7f7f7f7f7f7fULL;
    const std::uint64_t high = (((v & kLow7) + kLow7) | v) & ~kLow7;
    bits |= static_cast<std::uint32_t>(((high >> 7) * 0x0102040810204080ULL) >> 56) << x;
  }
  for (; x < n; ++x) bits |= static_cast<std::uint32_t>(p[x] != 0) << x;
  return bits;
}

// The runs of row `r` (bits) that hold a bit of `s` (s within r): Kogge-Stone fills towards
// the high and the low bits, four steps each for rows of up to 16 bits.
std::uint32_t fillRuns(std::uint32_t r, std::uint32_t s) {
  std::uint32_t up = s;
  std::uint32_t p = r;
  up |= p & (up << 1);
  p &= p << 1;
  up |= p & (up << 2);
  p &= p << 2;
  up |= p & (up << 4);
  p &= p << 4;
  up |= p & (up << 8);
  std::uint32_t down = s;
  p = r;
  down |= p & (down >> 1);
  p &= p >> 1;
  down |= p & (down >> 2);
  p &= p >> 2;
  down |= p & (down >> 4);
  p &= p >> 4;
  down |= p & (down >> 8);
  return up | down;
}

}  // namespace

int MixedCells::labelCell(int col, int row, Labels& lab, Reps* reps) const {
  static_assert(kMaxCellPx <= 16, "fillRuns fills rows of up to 16 bits");
  const int m = m_;
  const int w = tree_.width();
  const int cw = std::min(m, w - col);
  const int ch = std::min(m, tree_.height() - row);
  // The cell's free pixels as bit rows (bit x of rest[y]: pixel (col + x, row + y)); most
  // blocked minimum cells are all blocked: nothing more to do for them.
  std::array<std::uint32_t, kMaxCellPx> rest{};
  std::uint32_t any = 0;
  const std::uint8_t* end = mask_.data() + mask_.size();
  for (int y = 0; y < ch; ++y) {
    rest[static_cast<std::size_t>(y)] =
        nonzeroBits(mask_.data() + static_cast<std::size_t>(row + y) * w + col, cw, end);
    any |= rest[static_cast<std::size_t>(y)];
  }
  if (any == 0) return 0;
  std::fill(lab.begin(), lab.begin() + static_cast<std::ptrdiff_t>(m * m), 0);
  // Most cells hold one component (a strip along a wall): when the rows with free pixels are
  // consecutive, each holds one run and each run shares a column with the next, the free
  // pixels are one component, with no sweeps.
  int first_row = 0;
  while (rest[static_cast<std::size_t>(first_row)] == 0) ++first_row;
  bool one = true;
  for (int y = first_row; y < ch && one; ++y) {
    const std::uint32_t r = rest[static_cast<std::size_t>(y)];
    if (r == 0) {
      for (int z = y + 1; z < ch && one; ++z) one = rest[static_cast<std::size_t>(z)] == 0;
      break;
    }
    one = ((r + (r & (0U - r))) & r) == 0 &&
          (y == first_row || (r & rest[static_cast<std::size_t>(y) - 1]) != 0);
  }
  // One 4-connected component at a time from the first free pixel left in raster order (so the
  // labels number the components by their first pixel): whole runs of a row at once, sweeps
  // down and up until one changes nothing.
  int count = 0;
  int y0 = 0;
  for (;;) {
    while (y0 < ch && rest[static_cast<std::size_t>(y0)] == 0) ++y0;
    if (y0 == ch) break;
    ++count;
    std::array<std::uint32_t, kMaxCellPx> comp{};
    if (one) {
      comp = rest;
    } else {
      const std::uint32_t first = rest[static_cast<std::size_t>(y0)];
      comp[static_cast<std::size_t>(y0)] = fillRuns(first, first & (0U - first));
      for (bool down = true;; down = !down) {
        bool changed = false;
        auto grow = [&](int y, int from) {
          const std::size_t i = static_cast<std::size_t>(y);
          const std::uint32_t seed = comp[static_cast<std::size_t>(from)] & rest[i] & ~comp[i];
          if (seed == 0) return;
          comp[i] = fillRuns(rest[i], comp[i] | seed);
          changed = true;
        };
        if (down) {
          for (int y = y0 + 1; y < ch; ++y) grow(y, y - 1);
        } else {
          for (int y = ch - 2; y >= y0; --y) grow(y, y + 1);
        }
        // Closed in both directions: this sweep's, and the one before's (for the first sweep
        // down, the rows above y0 have no free pixels left).
        if (!changed) break;
      }
    }
    const auto l = static_cast<std::uint8_t>(count);
    long long sx = 0;
    long long sy = 0;
    long long n = 0;
    for (int y = y0; y < ch; ++y) {
      std::uint32_t b = comp[static_cast<std::size_t>(y)];
      rest[static_cast<std::size_t>(y)] &= ~b;
      std::uint8_t* o = lab.data() + static_cast<std::size_t>(y) * m;
      for (; b != 0; b &= b - 1) {
        const int x = __builtin_ctz(b);
        o[x] = l;
        sx += x;
        sy += y;
        ++n;
      }
    }
    if (reps == nullptr) continue;
    // The component's node at its pixel nearest to the mean of its pixels (the first in raster
    // order of the nearest).
    const double mx = static_cast<double>(sx) / static_cast<double>(n);
    const double my = static_cast<double>(sy) / static_cast<double>(n);
    double best = std::numeric_limits<double>::infinity();
    int rep = 0;
    for (int y = y0; y < ch; ++y) {
      for (std::uint32_t b = comp[static_cast<std::size_t>(y)]; b != 0; b &= b - 1) {
        const int x = __builtin_ctz(b);
        const double dx = x - mx;
        const double dy = y - my;
        const double d2 = dx * dx + dy * dy;
        if (d2 < best) {
          best = d2;
          rep = y * m + x;
        }
      }
    }
    (*reps)[static_cast<std::size_t>(count)] = rep;
  }
  return count;
}

MixedCells::MixedCells(const std::vector<std::uint8_t>& mask, const Quadtree& tree)
    : mask_(mask), tree_(tree), m_(tree.minCellPx()), leaf_count_(tree.leafCount()) {
  if (m_ > kMaxCellPx) {
    throw std::invalid_argument("MixedCells: minimum cell " + std::to_string(m_) +
                                " px is larger than " + std::to_string(kMaxCellPx));
  }
  const int m = m_;
  const std::size_t cell_px = static_cast<std::size_t>(m) * m;
  const int bw = (tree.width() + m - 1) / m;
  const int bh = (tree.height() + m - 1) / m;
  cell_of_leaf_.assign(static_cast<std::size_t>(leaf_count_), -1);
  const GeometricGraph& leaf_graph = tree.graph();
  graph_.position.reserve(leaf_graph.position.size() * 2);
  graph_.position = leaf_graph.position;

  // Minimum cells in raster order, so that the labels of the cells above and to the left are at
  // hand (two rows of cells) for the edges between components of neighbouring cells; the
  // labels are not kept (queries label a cell again).
  std::vector<std::uint8_t> rows[2];
  std::vector<int> first_of[2];  // first component node per cell of the row, -1 for none
  for (int i = 0; i < 2; ++i) {
    rows[i].resize(static_cast<std::size_t>(bw) * cell_px);
    first_of[i].assign(static_cast<std::size_t>(bw), -1);
  }
  std::vector<std::pair<int, int>> extra;  // (from, to), both directions
  extra.reserve(leaf_graph.targets.size());
  std::vector<std::pair<int, int>> side_pairs;  // the edges found along one side
  Labels lab{};
  Reps rep{};
  for (int by = 0; by < bh; ++by) {
    std::vector<std::uint8_t>& here = rows[by & 1];
    const std::vector<std::uint8_t>& above = rows[(by + 1) & 1];
    std::vector<int>& first_here = first_of[by & 1];
    const std::vector<int>& first_above = first_of[(by + 1) & 1];
    std::fill(first_here.begin(), first_here.end(), -1);
    for (int bx = 0; bx < bw; ++bx) {
      const int col = bx * m;
      const int row = by * m;
      const int j = tree.leafAtCell(bx, by);
      const QuadLeaf& f = tree.leaves()[static_cast<std::size_t>(j)];
      if (f.free || f.size != m) continue;
      const int count = labelCell(col, row, lab, &rep);
      if (count == 0) continue;
      const int first = leaf_count_ + static_cast<int>(comp_cell_.size());
      const int k = static_cast<int>(cells_.size());
      for (int l = 1; l <= count; ++l) {
        comp_cell_.push_back(k);
        const int r = rep[static_cast<std::size_t>(l)];
        graph_.position.emplace_back(col + r % m + 0.5, row + r / m + 0.5);
      }
      cell_of_leaf_[static_cast<std::size_t>(j)] = k;
      cells_.push_back({col, row, first});
      first_here[static_cast<std::size_t>(bx)] = first;
      std::copy(lab.begin(), lab.begin() + static_cast<std::ptrdiff_t>(cell_px),
                here.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(bx) * cell_px));

      // A side: the cell's pixels (x0 + t dx, y0 + t dy), t < m, in cell coordinates; the
      // neighbour cell across it (nbx, nby); for a neighbour of mixed labels, its labels and
      // the pixel across in its coordinates.
      auto side = [&](int x0, int y0, int dx, int dy, int nbx, int nby, const std::uint8_t* nlab,
                      int nfirst, int qx0, int qy0) {
        if (nbx < 0 || nby < 0 || nbx >= bw || nby >= bh) return;
        const int jn = tree.leafAtCell(nbx, nby);
        const bool leaf = tree.leaves()[static_cast<std::size_t>(jn)].free;
        if (!leaf && nlab == nullptr) return;
        side_pairs.clear();
        std::uint64_t seen[2] = {0, 0};  // labels already joined to the free leaf jn
        for (int t = 0; t < m; ++t) {
          const int l = lab[static_cast<std::size_t>((y0 + t * dy) * m + x0 + t * dx)];
          if (l == 0) continue;
          int other = jn;
          if (leaf) {
            std::uint64_t& word = seen[l >> 6];
            const std::uint64_t bit = std::uint64_t{1} << (l & 63);
            if ((word & bit) != 0) continue;
            word |= bit;
          } else {
            const int l2 = nlab[static_cast<std::size_t>((qy0 + t * dy) * m + qx0 + t * dx)];
            if (l2 == 0) continue;
            other = nfirst + l2 - 1;
            const std::pair<int, int> e{first + l - 1, other};
            if (std::find(side_pairs.begin(), side_pairs.end(), e) != side_pairs.end()) continue;
            side_pairs.push_back(e);
          }
          extra.emplace_back(first + l - 1, other);
          extra.emplace_back(other, first + l - 1);
        }
      };
      const int fa = by > 0 ? first_above[static_cast<std::size_t>(bx)] : -1;
      const int fl = bx > 0 ? first_here[static_cast<std::size_t>(bx) - 1] : -1;
      const std::uint8_t* la =
          fa >= 0 ? above.data() + static_cast<std::size_t>(bx) * cell_px : nullptr;
      const std::uint8_t* ll =
          fl >= 0 ? here.data() + static_cast<std::size_t>(bx - 1) * cell_px : nullptr;
      side(0, 0, 1, 0, bx, by - 1, la, fa, 0, m - 1);       // top
      side(0, 0, 0, 1, bx - 1, by, ll, fl, m - 1, 0);       // left
      side(0, m - 1, 1, 0, bx, by + 1, nullptr, -1, 0, 0);  // bottom: free leaves only
      side(m - 1, 0, 0, 1, bx + 1, by, nullptr, -1, 0, 0);  // right: free leaves only
    }
  }

  // Compressed rows: the leaves' own edges first, then the new ones.
  GeometricGraph all;
  const int nodes = static_cast<int>(graph_.position.size());
  all.offsets.assign(static_cast<std::size_t>(nodes) + 1, 0);
  for (int u = 0; u < leaf_count_; ++u) {
    all.offsets[static_cast<std::size_t>(u) + 1] =
        leaf_graph.offsets[static_cast<std::size_t>(u) + 1] -
        leaf_graph.offsets[static_cast<std::size_t>(u)];
  }
  for (const auto& e : extra) ++all.offsets[static_cast<std::size_t>(e.first) + 1];
  for (int u = 0; u < nodes; ++u) {
    all.offsets[static_cast<std::size_t>(u) + 1] += all.offsets[static_cast<std::size_t>(u)];
  }
  all.targets.resize(static_cast<std::size_t>(all.offsets.back()));
  {
    std::vector<int> fill(all.offsets.begin(), all.offsets.end() - 1);
    for (int u = 0; u < leaf_count_; ++u) {
      const auto b = leaf_graph.targets.begin();
      const int d = leaf_graph.offsets[static_cast<std::size_t>(u) + 1] -
                    leaf_graph.offsets[static_cast<std::size_t>(u)];
      std::copy(b + leaf_graph.offsets[static_cast<std::size_t>(u)],
                b + leaf_graph.offsets[static_cast<std::size_t>(u)] + d,
                all.targets.begin() + fill[static_cast<std::size_t>(u)]);
      fill[static_cast<std::size_t>(u)] += d;
    }
    for (const auto& e : extra) {
      all.targets[static_cast<std::size_t>(fill[static_cast<std::size_t>(e.first)]++)] = e.second;
    }
  }
  extra = {};

  // Most components lie along a wall beside free leaves that already join whatever they join
  // (a strip of them along a room's wall): they are left out of the search, each with the leaf
  // beside it as its way in. Kept: a component with no free leaf beside it (inside a passage
  // narrower than a cell), one beside two free leaves that are not neighbours (a diagonal
  // corridor's cells touching at corners), one beside a component whose free leaf is neither its
  // own nor a neighbour of it, and the components next to those.
  auto span = [&](int u) {
    return std::pair<const int*, const int*>(
        all.targets.data() + all.offsets[static_cast<std::size_t>(u)],
        all.targets.data() + all.offsets[static_cast<std::size_t>(u) + 1]);
  };
  auto leavesAdjacent = [&](int a, int b) {
    if (a == b) return true;
    const auto* t = leaf_graph.targets.data();
    return std::find(t + leaf_graph.offsets[static_cast<std::size_t>(a)],
                     t + leaf_graph.offsets[static_cast<std::size_t>(a) + 1],
                     b) != t + leaf_graph.offsets[static_cast<std::size_t>(a) + 1];
  };
  const int comps = nodes - leaf_count_;
  std::vector<char> needed(static_cast<std::size_t>(comps), 0);
  for (int c = 0; c < comps; ++c) {
    const auto [b, e] = span(leaf_count_ + c);
    bool any_leaf = false;
    bool need = false;
    for (const int* p = b; p != e && !need; ++p) {
      if (isComponent(*p)) {
        const auto [b2, e2] = span(*p);
        for (const int* q = b; q != e && !need; ++q) {
          if (isComponent(*q)) continue;
          for (const int* r = b2; r != e2 && !need; ++r) {
            need = !isComponent(*r) && !leavesAdjacent(*q, *r);
          }
        }
        continue;
      }
      any_leaf = true;
      for (const int* q = p + 1; q != e && !need; ++q) {
        need = !isComponent(*q) && !leavesAdjacent(*p, *q);
      }
    }
    needed[static_cast<std::size_t>(c)] = need || !any_leaf ? 1 : 0;
  }
  anchor_.assign(static_cast<std::size_t>(comps), -1);
  for (int c = 0; c < comps; ++c) {
    if (needed[static_cast<std::size_t>(c)]) continue;
    const auto [b, e] = span(leaf_count_ + c);
    bool keep = false;
    int leaf = -1;
    for (const int* p = b; p != e; ++p) {
      if (isComponent(*p)) {
        keep = keep || needed[static_cast<std::size_t>(*p - leaf_count_)] != 0;
      } else if (leaf < 0) {
        leaf = *p;
      }
    }
    if (!keep) anchor_[static_cast<std::size_t>(c)] = leaf;
  }
  auto inSearch = [&](int u) {
    return !isComponent(u) || anchor_[static_cast<std::size_t>(u - leaf_count_)] < 0;
  };
  graph_.offsets.assign(static_cast<std::size_t>(nodes) + 1, 0);
  graph_.targets.clear();
  graph_.targets.reserve(all.targets.size());
  for (int u = 0; u < nodes; ++u) {
    if (inSearch(u)) {
      const auto [b, e] = span(u);
      for (const int* p = b; p != e; ++p) {
        if (inSearch(*p)) graph_.targets.push_back(*p);
      }
    }
    graph_.offsets[static_cast<std::size_t>(u) + 1] = static_cast<int>(graph_.targets.size());
  }
}

void MixedCells::cellOf(int comp, int& k, int& l) const {
  k = comp_cell_[static_cast<std::size_t>(comp - leaf_count_)];
  l = comp - cells_[static_cast<std::size_t>(k)].first_node + 1;
}

int MixedCells::nodeAt(int col, int row) const {
  const int j = tree_.leafAt(col, row);
  if (j < 0) return -1;
  if (tree_.leaves()[static_cast<std::size_t>(j)].free) return j;
  const int k = cell_of_leaf_[static_cast<std::size_t>(j)];
  if (k < 0) return -1;
  const Cell& c = cells_[static_cast<std::size_t>(k)];
  Labels lab{};
  labelCell(c.col, c.row, lab, nullptr);
  const int l = lab[static_cast<std::size_t>((row - c.row) * m_ + col - c.col)];
  return l == 0 ? -1 : c.first_node + l - 1;
}

bool MixedCells::pixelNextTo(int comp, int other, const Eigen::Vector2d& toward,
                             Eigen::Vector2i& out) const {
  int k = 0;
  int l = 0;
  cellOf(comp, k, l);
  const Cell& c = cells_[static_cast<std::size_t>(k)];
  Labels lab{};
  labelCell(c.col, c.row, lab, nullptr);
  // The other node: a free leaf, or a component of a neighbouring cell (its labels).
  const bool other_leaf = !isComponent(other);
  Labels olab{};
  int ol = 0;
  const Cell* oc = nullptr;
  if (!other_leaf) {
    int ok = 0;
    cellOf(other, ok, ol);
    oc = &cells_[static_cast<std::size_t>(ok)];
    labelCell(oc->col, oc->row, olab, nullptr);
  }
  auto isOther = [&](int x, int y) {
    if (other_leaf) return tree_.leafAt(x, y) == other;
    const int ox = x - oc->col;
    const int oy = y - oc->row;
    if (ox < 0 || oy < 0 || ox >= m_ || oy >= m_) return false;
    return olab[static_cast<std::size_t>(oy * m_ + ox)] == ol;
  };
  double best = std::numeric_limits<double>::infinity();
  const int last = m_ - 1;
  for (int y = 0; y < m_; ++y) {
    for (int x = 0; x < m_; ++x) {
      if (x != 0 && x != last && y != 0 && y != last) continue;  // the border only
      if (lab[static_cast<std::size_t>(y * m_ + x)] != l) continue;
      const int nx[4] = {x - 1, x + 1, x, x};
      const int ny[4] = {y, y, y - 1, y + 1};
      for (int d = 0; d < 4; ++d) {
        if (nx[d] >= 0 && nx[d] < m_ && ny[d] >= 0 && ny[d] < m_) continue;  // inside the cell
        if (!isOther(c.col + nx[d], c.row + ny[d])) continue;
        const double d2 =
            (Eigen::Vector2d(c.col + x + 0.5, c.row + y + 0.5) - toward).squaredNorm();
        if (d2 < best) {
          best = d2;
          out = {c.col + x, c.row + y};
        }
      }
    }
  }
  return best < std::numeric_limits<double>::infinity();
}

std::vector<Eigen::Vector2i> MixedCells::chain(int comp, const Eigen::Vector2i& a,
                                               const Eigen::Vector2i& b) const {
  int k = 0;
  int l = 0;
  cellOf(comp, k, l);
  const Cell& c = cells_[static_cast<std::size_t>(k)];
  std::vector<Eigen::Vector2i> out;
  const int ax = a.x() - c.col;
  const int ay = a.y() - c.row;
  const int bx = b.x() - c.col;
  const int by = b.y() - c.row;
  if (ax < 0 || ay < 0 || ax >= m_ || ay >= m_ || bx < 0 || by < 0 || bx >= m_ || by >= m_) {
    return out;
  }
  Labels lab{};
  labelCell(c.col, c.row, lab, nullptr);
  const int target = ay * m_ + ax;
  const int start = by * m_ + bx;
  if (lab[static_cast<std::size_t>(target)] != l || lab[static_cast<std::size_t>(start)] != l) {
    return out;
  }
  // Breadth first from b, so that following the parents from a runs a -> b.
  std::array<int, kMaxCellPx * kMaxCellPx> parent;
  parent.fill(-1);
  std::array<int, kMaxCellPx * kMaxCellPx> queue;  // not cleared: written before read
  int head = 0;
  int tail = 0;
  queue[static_cast<std::size_t>(tail++)] = start;
  parent[static_cast<std::size_t>(start)] = start;
  while (head < tail && parent[static_cast<std::size_t>(target)] < 0) {
    const int u = queue[static_cast<std::size_t>(head++)];
    const int ux = u % m_;
    const int uy = u / m_;
    auto visit = [&](int v) {
      if (parent[static_cast<std::size_t>(v)] >= 0 || lab[static_cast<std::size_t>(v)] != l) return;
      parent[static_cast<std::size_t>(v)] = u;
      queue[static_cast<std::size_t>(tail++)] = v;
    };
    if (ux > 0) visit(u - 1);
    if (ux + 1 < m_) visit(u + 1);
    if (uy > 0) visit(u - m_);
    if (uy + 1 < m_) visit(u + m_);
  }
  for (int u = target;; u = parent[static_cast<std::size_t>(u)]) {
    out.emplace_back(c.col + u % m_, c.row + u / m_);
    if (u == start) break;
  }
  return out;
}

}  // namespace p3dx::planning
