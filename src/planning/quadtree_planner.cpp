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

namespace p3dx::planning {
namespace {

// How far (in minimum cells) to look for a free leaf when a free waypoint lies in a blocked
// (mixed, minimum-size) cell.
constexpr int kConnectSearchCells = 2;

// One quadtree at one minimum cell size, with the leg search over it.
class QuadtreeLevel {
 public:
  QuadtreeLevel(const map::ConfigSpace& cspace, int min_cell_px)
      : cspace_(cspace),
        shared_(std::make_shared<const Quadtree>(cspace.freeMask(), cspace.grid().width(),
                                                 cspace.grid().height(), min_cell_px)),
        tree_(*shared_) {}

  int minCellPx() const { return tree_.minCellPx(); }
  std::shared_ptr<const Quadtree> tree() const { return shared_; }

  LegResult plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal) const {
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
};

// The original method at the configured minimum cell; when a leg fails only because a passage
// (a 0.8-0.9 m door leaves 5-8 px of free configuration space) is narrower than that cell, the
// leg is retried on quadtrees with the cell halved, down to 1 px. Finer trees are built on
// first need and kept.
class QuadtreePlanner final : public PathPlanner {
 public:
  QuadtreePlanner(const map::ConfigSpace& cspace, int min_cell_px, bool refine)
      : cspace_(cspace), refine_(refine) {
    levels_.push_back(std::make_unique<QuadtreeLevel>(cspace, min_cell_px));
  }

  LegResult plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal) override {
    LegResult first = levels_.front()->plan(start, goal);
    if (first.status == PlanStatus::kOk || !refine_) return first;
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
                                                 bool refine_narrow) {
  if (min_cell_px < 1) {
    throw std::invalid_argument("makeQuadtreePlanner: min_cell_px must be >= 1, got " +
                                std::to_string(min_cell_px));
  }
  return std::make_unique<QuadtreePlanner>(cspace, min_cell_px, refine_narrow);
}

}  // namespace p3dx::planning
