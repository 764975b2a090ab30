#pragma once
/// @file
/// The mission: waypoints -> legs planned by a point-to-point planner (quadtree A* or an OMPL
/// planner) -> shortened path -> interpolated, time-parameterised reference trajectory that
/// keeps clearance at every sample. Used by p3plan and the daemon.

#include <atomic>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "p3dx/map/config_space.hpp"
#include "p3dx/planning/planner_kind.hpp"
#include "p3dx/planning/quadtree.hpp"
#include "p3dx/trajectory/trajectory.hpp"

namespace p3dx::mission {

using planning::PlannerKind;

enum class InterpKind { kPchip, kSpline };

/// The names users write for each interpolation ("pchip", "spline"): the one table p3plan and
/// the daemon's configuration use.
const std::vector<std::pair<std::string, InterpKind>>& interpNames();

/// Everything a user may choose about a mission plan.
struct MissionOptions {
  PlannerKind planner = PlannerKind::kQuadtree;
  InterpKind interp = InterpKind::kPchip;
  int min_cell_px = 10;  ///< quadtree minimum cell side, pixels
  bool shorten = true;   ///< false = the original centroid path (--raw)
  /// Quadtree: search the free pixels of partly free minimum cells too, any angle
  /// (makeQuadtreePlanner's pixel_passages): paths within about 1 % of the shortest on every
  /// benchmark map, but taut, at the least clearance along walls. Off (the centroid method,
  /// refined by halving) for the daemon: its stop zone holds the robot beside a wall it runs
  /// along at the least clearance (docs/planning.md, "Mixed minimum cells").
  bool pixel_passages = false;
  double ompl_time_limit = 1.0;  ///< s per leg for OMPL planners
  unsigned ompl_seed = 1;
  double speed = 0.3;      ///< cruise speed, m/s
  double max_omega = 0.8;  ///< rad/s; speed is lowered where curvature demands it
  double max_accel = 0.3;  ///< m/s^2; start and end ramps
  double dt = 0.1;         ///< s, sample period
};

/// Result of planMission; on failure `ok` is false and `error` is one line naming the leg or
/// waypoint (e.g. "waypoint 3 (12.00, 4.50) is 0.12 m from free space").
struct MissionResult {
  bool ok = false;
  std::string error;
  std::vector<Eigen::Vector2d> raw_path;  ///< planner output, waypoints included
  std::vector<Eigen::Vector2d> path;      ///< after shortening (== raw_path with shorten=false)
  trajectory::Trajectory trajectory;
  // Diagnostics.
  int quadtree_leaves = 0;
  int quadtree_free_leaves = 0;
  /// The quadtree planner's tree at the configured minimum cell (for drawing); null otherwise.
  std::shared_ptr<const planning::Quadtree> quadtree;
  double plan_time_s = 0.0;
  /// plan_time_s by stage, CPU time of the calling thread, s: planner set-up (the quadtree), leg
  /// searches (finer trees built on need included), shortening, interpolation with timing and
  /// clearance checks.
  double setup_time_s = 0.0;
  double search_time_s = 0.0;
  double shorten_time_s = 0.0;
  double trajectory_time_s = 0.0;
  double path_length_m = 0.0;
  /// Legs (numbered from 1) whose quadtree path runs through cells finer than the configured
  /// minimum (LegResult::refined_min_cell_px: 1 through the free pixels of partly free cells),
  /// with that size, px.
  struct RefinedLeg {
    int leg = 0;
    int min_cell_px = 0;
  };
  std::vector<RefinedLeg> refined_legs;
  bool cancelled = false;  ///< ended by the caller's cancel flag (then ok is false)
};

/// Plans through `waypoints` in order. Never throws for planning failures (returns ok=false);
/// throws std::invalid_argument for invalid options. When @p cancel becomes true an OMPL
/// search in progress ends at once: ok=false, `cancelled` true.
MissionResult planMission(const map::ConfigSpace& cspace,
                          const std::vector<Eigen::Vector2d>& waypoints,
                          const MissionOptions& options, const std::atomic<bool>* cancel = nullptr);

/// Empty when the robot can drive `reference` on `cspace`: every sample, and the straight line
/// between consecutive ones, inside the map with at least the robot radius of clearance (what
/// planMission checks of its own samples). Otherwise one phrase naming the first sample or line
/// that is not and why, e.g. "sample 12 (t = 1.10 s) at (3.00, 0.50) is inside an obstacle:
/// ...". For a trajectory read from a file rather than planned here.
std::string referenceProblem(const map::ConfigSpace& cspace,
                             const trajectory::Trajectory& reference);

}  // namespace p3dx::mission
