#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "p3dx/planning/path_planner.hpp"
#include "p3dx/planning/quadtree.hpp"
#include "p3dx/planning/waypoint_check.hpp"

#include "mixed_cells.hpp"

namespace p3dx::planning {
namespace {

// How far (in minimum cells) to look for a free leaf when a free waypoint lies in a blocked
// (mixed, minimum-size) cell.
constexpr int kConnectSearchCells = 2;

// The longest straight step (px) the any-angle search takes between graph nodes: it bounds the
// cost of a line-of-sight check (two samples a pixel), and a path is already taut over such
// stretches; the shortening straightens the rest.
constexpr double kSightPx = 64.0;

// One quadtree at one minimum cell size, with the leg search over it; with `pixels`, over its
// free leaves and the components of its mixed minimum cells (mixed_cells.hpp).
class QuadtreeLevel {
 public:
  QuadtreeLevel(const map::ConfigSpace& cspace, int min_cell_px, bool pixels = false)
      : cspace_(cspace),
        shared_(std::make_shared<const Quadtree>(cspace.freeMask(), cspace.grid().width(),
                                                 cspace.grid().height(), min_cell_px)),
        tree_(*shared_),
        pixels_(pixels) {
    if (pixels) mixed_ = std::make_unique<const MixedCells>(cspace.freeMask(), tree_);
  }

  // True when a leg that finds no path here finds none at any cell size.
  bool exact() const { return pixels_ || tree_.minCellPx() == 1; }

  int minCellPx() const { return tree_.minCellPx(); }
  std::shared_ptr<const Quadtree> tree() const { return shared_; }

  LegResult plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal) const {
    if (pixels_) return planMixed(start, goal);
    LegResult r;
    const int ls = locate(start, "start", r.message);
    if (ls < 0) {
      r.status = PlanStatus::kStartInvalid;
      return r;
    }
    const int lg = locate(goal, "goal", r.message);
    if (lg < 0) {
      r.status = PlanStatus::kGoalInvalid;
      return r;
    }
    if (ls == lg) {
      r.status = PlanStatus::kOk;
      r.points.push_back(start);
      // Inside one (convex) free leaf the direct segment is free, unless a waypoint was
      // connected from outside it.
      if (!cspace_.segmentFree(start, goal)) r.points.push_back(centerWorld(ls));
      r.points.push_back(goal);
      return r;
    }
    const AStarResult a = aStar(tree_.graph(), ls, lg);
    if (!a.found) {
      r.status = PlanStatus::kNoPath;
      r.message = "no path from " + formatPoint(start) + " to " + formatPoint(goal) +
                  " through the quadtree (" + std::to_string(tree_.freeLeafCount()) +
                  " free cells): the free space is disconnected, or a passage is narrower than "
                  "the minimum cell of " +
                  std::to_string(tree_.minCellPx()) + " px";
      return r;
    }
    r.status = PlanStatus::kOk;
    r.points.reserve(a.nodes.size() + 2);
    r.points.push_back(start);
    for (int n : a.nodes) {
      const Eigen::Vector2d c = centerWorld(n);
      if (c != r.points.back()) r.points.push_back(c);
    }
    if (goal != r.points.back()) r.points.push_back(goal);
    if (r.points.size() == 1) r.points.push_back(goal);
    return r;
  }

  // True when the waypoint itself is fine and only this tree's cell size is in the way.
  bool waypointValid(const Eigen::Vector2d& p) const {
    return waypointProblem(cspace_, p, "waypoint").empty();
  }

 private:
  LegResult noPath(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                   const MixedCells* mixed = nullptr) const {
    LegResult r;
    r.status = PlanStatus::kNoPath;
    r.message = "no path from " + formatPoint(start) + " to " + formatPoint(goal) +
                " through the quadtree (" + std::to_string(tree_.freeLeafCount()) + " free cells" +
                (mixed ? " and the free pixels of " + std::to_string(mixed->componentCount()) +
                             " partly free ones"
                       : std::string()) +
                "): the free space is disconnected, or a passage is narrower than the minimum "
                "cell of " +
                std::to_string(tree_.minCellPx()) + " px";
    return r;
  }

  // The leg over leaves and mixed-cell components: A* over both, then through each component
  // pixel by pixel, from the pixel next to the node before to the one next to the node after
  // (every step between 4-adjacent free pixels, or from a leaf's centre to a pixel across its
  // side, stays free).
  LegResult planMixed(const Eigen::Vector2d& start, const Eigen::Vector2d& goal) const {
    LegResult r;
    std::string problem = waypointProblem(cspace_, start, "start");
    if (!problem.empty()) {
      r.status = PlanStatus::kStartInvalid;
      r.message = problem;
      return r;
    }
    problem = waypointProblem(cspace_, goal, "goal");
    if (!problem.empty()) {
      r.status = PlanStatus::kGoalInvalid;
      r.message = problem;
      return r;
    }
    const map::OccupancyGrid& grid = cspace_.grid();
    auto pixelOf = [&](const Eigen::Vector2d& p) {
      const Eigen::Vector2d uv = grid.worldToGrid(p);
      return Eigen::Vector2i(static_cast<int>(std::floor(uv.x())),
                             static_cast<int>(std::floor(uv.y())));
    };
    const Eigen::Vector2i ps = pixelOf(start);
    const Eigen::Vector2i pg = pixelOf(goal);
    const MixedCells* mixed = mixed_.get();
    const int ns = mixed->nodeAt(ps.x(), ps.y());
    const int ng = mixed->nodeAt(pg.x(), pg.y());
    if (ns < 0 || ng < 0) return noPath(start, goal, mixed);  // free waypoints are in a node
    const GeometricGraph& g = mixed->graph();
    std::vector<int> nodes{ns};
    std::vector<char> in_sight;
    // A waypoint in a component left out of the search goes by its free leaf.
    const int ss = mixed->anchor(ns) >= 0 && ns != ng ? mixed->anchor(ns) : ns;
    const int sg = mixed->anchor(ng) >= 0 && ns != ng ? mixed->anchor(ng) : ng;
    if (ss != sg) {
      auto visible = [&](int a, int b) {
        return cspace_.segmentFree(grid.gridToWorld(g.position[static_cast<std::size_t>(a)]),
                                   grid.gridToWorld(g.position[static_cast<std::size_t>(b)]));
      };

      AStarResult a = lazyThetaStar(g, ss, sg, visible, kSightPx);
      if (!a.found) return noPath(start, goal, mixed);
      nodes = std::move(a.nodes);
      in_sight = std::move(a.in_sight);
    } else if (ss != ns || sg != ng) {
      nodes = {ss};
    }
    if (ss != ns) {
      nodes.insert(nodes.begin(), ns);
      in_sight.insert(in_sight.begin(), 0);
    }
    if (sg != ng) {
      nodes.push_back(ng);
      in_sight.push_back(0);
    }
    auto push = [&](const Eigen::Vector2d& p) {
      if (r.points.empty() || p != r.points.back()) r.points.push_back(p);
    };
    auto pixelCentre = [&](const Eigen::Vector2i& c) { return grid.cellCenter(c.x(), c.y()); };
    push(start);
    Eigen::Vector2i exit_before(-1, -1);  // the last pixel of the component before, if any
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const int n = nodes[i];
      if (!mixed->isComponent(n)) {
        // Inside one (convex) free leaf the direct segment is free.
        if (nodes.size() > 1) push(centerWorld(n));
        continue;
      }
      r.refined_min_cell_px = 1;
      Eigen::Vector2i in = ps;
      if (i > 0 && in_sight[i - 1]) {
        in = mixed->pixelOf(n);
      } else if (i > 0) {
        const int before = nodes[i - 1];
        if (mixed->isComponent(before)) {
          // The pixel of this component beside the last one of the component before.
          const Eigen::Vector2i e = exit_before;
          for (const Eigen::Vector2i& q :
               {Eigen::Vector2i(e.x() - 1, e.y()), Eigen::Vector2i(e.x() + 1, e.y()),
                Eigen::Vector2i(e.x(), e.y() - 1), Eigen::Vector2i(e.x(), e.y() + 1)}) {
            if (mixed->nodeAt(q.x(), q.y()) == n) in = q;
          }
        } else {
          mixed->pixelNextTo(n, before, g.position[static_cast<std::size_t>(before)], in);
        }
      }
      Eigen::Vector2i out = pg;
      if (i + 1 < nodes.size() && in_sight[i]) {
        out = mixed->pixelOf(n);
      } else if (i + 1 < nodes.size()) {
        const int after = nodes[i + 1];
        mixed->pixelNextTo(n, after, g.position[static_cast<std::size_t>(after)], out);
      }
      for (const Eigen::Vector2i& c : mixed->chain(n, in, out)) push(pixelCentre(c));
      exit_before = out;
    }
    push(goal);
    if (r.points.size() == 1) r.points.push_back(goal);
    r.status = PlanStatus::kOk;
    return r;
  }

  Eigen::Vector2d centerWorld(int leaf) const {
    return cspace_.grid().gridToWorld(tree_.centerGrid(leaf));
  }

  // The free leaf a waypoint is connected to, or -1 with a message saying why there is none.
  int locate(const Eigen::Vector2d& p, const char* what, std::string& message) const {
    const std::string problem = waypointProblem(cspace_, p, what);
    if (!problem.empty()) {
      message = problem;
      return -1;
    }
    const map::OccupancyGrid& grid = cspace_.grid();
    const Eigen::Vector2d uv = grid.worldToGrid(p);
    const int col = static_cast<int>(std::floor(uv.x()));
    const int row = static_cast<int>(std::floor(uv.y()));
    const int leaf = tree_.leafAt(col, row);
    if (tree_.leaves()[static_cast<std::size_t>(leaf)].free) return leaf;
    // Free, but in a mixed minimum cell (blocked leaf): connect to the nearest free leaf whose
    // centre is in line of sight.
    const int m = tree_.minCellPx();
    const int reach = kConnectSearchCells * m;
    std::vector<std::pair<double, int>> candidates;
    for (int y = std::max(0, row - reach); y <= std::min(grid.height() - 1, row + reach); y += m) {
      for (int x = std::max(0, col - reach); x <= std::min(grid.width() - 1, col + reach); x += m) {
        const int j = tree_.leafAt(x, y);
        if (!tree_.leaves()[static_cast<std::size_t>(j)].free) continue;
        candidates.emplace_back((centerWorld(j) - p).squaredNorm(), j);
      }
    }
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    for (const auto& [d2, j] : candidates) {
      if (cspace_.segmentFree(p, centerWorld(j))) return j;
    }
    message = std::string(what) + " " + formatPoint(p) +
              " is in free space but in a blocked minimum quadtree cell (" + std::to_string(m) +
              " px) with no free cell in line of sight; use a smaller "
              "minimum cell";
    return -1;
  }

  const map::ConfigSpace& cspace_;
  std::shared_ptr<const Quadtree> shared_;
  const Quadtree& tree_;
  bool pixels_ = false;
  std::unique_ptr<const MixedCells> mixed_;
};

// The original method at the configured minimum cell. With refinement, a passage narrower than
// that cell (a 0.8-0.9 m door leaves 5-8 px of free configuration space) is passed through the
// free pixels of the mixed minimum cells (up to MixedCells::kMaxCellPx); above that size a leg
// that fails only because of such a passage is retried on quadtrees with the cell halved, down
// to 1 px, built on first need and kept.
class QuadtreePlanner final : public PathPlanner {
 public:
  QuadtreePlanner(const map::ConfigSpace& cspace, int min_cell_px, bool refine, bool pixels)
      : cspace_(cspace), refine_(refine) {
    levels_.push_back(std::make_unique<QuadtreeLevel>(
        cspace, min_cell_px,
        refine && pixels && min_cell_px > 1 && min_cell_px <= MixedCells::kMaxCellPx));
  }

  LegResult plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal) override {
    LegResult first = levels_.front()->plan(start, goal);
    if (first.status == PlanStatus::kOk || !refine_) return first;
    if (levels_.front()->exact()) {
      if (first.status == PlanStatus::kNoPath) first.message += " (also through its free pixels)";
      return first;
    }
    // A waypoint that is itself invalid stays invalid at any cell size.
    if (!levels_.front()->waypointValid(start) || !levels_.front()->waypointValid(goal)) {
      return first;
    }
    for (std::size_t i = 1;; ++i) {
      if (i == levels_.size()) {
        const int m = levels_.back()->minCellPx();
        if (m <= 1) break;
        levels_.push_back(std::make_unique<QuadtreeLevel>(cspace_, m / 2));
      }
      LegResult r = levels_[i]->plan(start, goal);
      if (r.status == PlanStatus::kOk) {
        r.refined_min_cell_px = levels_[i]->minCellPx();
        return r;
      }
    }
    first.message += " (also with finer cells down to 1 px)";
    return first;
  }

  std::shared_ptr<const Quadtree> quadtree() const override { return levels_.front()->tree(); }

 private:
  const map::ConfigSpace& cspace_;
  bool refine_;
  std::vector<std::unique_ptr<QuadtreeLevel>> levels_;
};

}  // namespace

std::unique_ptr<PathPlanner> makeQuadtreePlanner(const map::ConfigSpace& cspace, int min_cell_px,
                                                 bool refine_narrow, bool pixel_passages) {
  if (min_cell_px < 1) {
    throw std::invalid_argument("makeQuadtreePlanner: min_cell_px must be >= 1, got " +
                                std::to_string(min_cell_px));
  }
  return std::make_unique<QuadtreePlanner>(cspace, min_cell_px, refine_narrow, pixel_passages);
}

}  // namespace p3dx::planning
