#pragma once
/// @file
/// Point-to-point planners over a configuration space. The mission (p3dx/mission/mission.hpp)
/// chains them.

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "p3dx/map/config_space.hpp"
#include "p3dx/planning/planner_kind.hpp"

namespace p3dx::planning {

/// Outcome of one leg (OMPL's PlannerStatus in spirit).
/// kCancelled: the caller's cancel flag was raised during the search.
enum class PlanStatus { kOk, kStartInvalid, kGoalInvalid, kNoPath, kTimeout, kCancelled };

/// One leg: on kOk, `points` runs from exactly `start` to exactly `goal`; `message` says why not.
struct LegResult {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<Eigen::Vector2d> points;
  std::string message;
  /// 0 when the leg was planned on the free leaves at the configured minimum cell; else the
  /// finer cell (px) it passes through: 1 when the quadtree planner's path runs through the
  /// free pixels of partly free minimum cells (pixel_passages: a passage narrower than a cell, a
  /// diagonal corridor, or close along a wall), or the halved cell it had to use.
  int refined_min_cell_px = 0;
};

class Quadtree;

/// A planner bound to one configuration space. Not thread-safe; one per thread.
class PathPlanner {
 public:
  virtual ~PathPlanner() = default;
  virtual LegResult plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal) = 0;
  /// The quadtree planner's tree at the configured minimum cell (for counts and drawing, without
  /// a second decomposition); nullptr for the other planners.
  virtual std::shared_ptr<const Quadtree> quadtree() const { return nullptr; }
};

/// Quadtree decomposition + A* through free-leaf centroids (the original method, with
/// refine_narrow false). With refine_narrow, a leg that finds no path only because a passage is
/// narrower than the minimum cell is retried with the cell halved, down to 1 px (see
/// LegResult::refined_min_cell_px). With refine_narrow and pixel_passages and a minimum cell of
/// 2-16 px instead, the search runs over the free leaves and the 4-connected free pixels inside
/// the partly free minimum cells, any angle (Lazy Theta*): it finds a path exactly when the free
/// mask joins the two points, and the route that is shortest once taut (docs/planning.md,
/// "Mixed minimum cells"); its paths keep the required clearance and no more. Keeps a reference
/// to cspace.
/// @throws std::invalid_argument for min_cell_px < 1.
std::unique_ptr<PathPlanner> makeQuadtreePlanner(const map::ConfigSpace& cspace, int min_cell_px,
                                                 bool refine_narrow = true,
                                                 bool pixel_passages = false);

/// An OMPL geometric planner (RRT*, PRM, BIT*) in the same configuration space, time-limited,
/// seeded. The result is simplified by OMPL and checked against the configuration space.
/// When @p cancel (which must outlive the planner) becomes true, a search in progress ends
/// at once with kCancelled: a time limit of minutes must not outlast a SIGTERM.
/// @throws std::invalid_argument for kQuadtree or a non-positive time limit.
std::unique_ptr<PathPlanner> makeOmplPlanner(const map::ConfigSpace& cspace, PlannerKind kind,
                                             double time_limit_s, unsigned seed,
                                             const std::atomic<bool>* cancel = nullptr);

/// Greedy line-of-sight shortening: keeps the first point, then repeatedly jumps to the
/// farthest later point whose straight segment stays free. Endpoints are kept exactly.
std::vector<Eigen::Vector2d> shortenPath(const map::ConfigSpace& cspace,
                                         const std::vector<Eigen::Vector2d>& path);

}  // namespace p3dx::planning
