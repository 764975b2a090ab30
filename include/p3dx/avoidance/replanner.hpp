#pragma once
/// @file
/// Replanning around what blocks the way: the obstacles the local layer holds are added to the
/// planning map (they stay there: a closed corridor stays closed for the rest of the run), the
/// waypoints they cover are dropped, and the rest of the mission is planned again from where the
/// robot is with the mission's planner (the quadtree planner by default: the floor's other way
/// round when a corridor is shut). The new reference starts with a turn on the spot from the
/// robot's heading to the new path's, which the tracker handles like any corner.
///
/// plan() blocks for tens to hundreds of milliseconds (the configuration space's distance
/// transform, the planner): never on the control loop's thread in real time.

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "p3dx/control/collision_monitor.hpp"
#include "p3dx/geometry/pose2.hpp"
#include "p3dx/map/config_space.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/mission/mission.hpp"
#include "p3dx/trajectory/trajectory.hpp"

namespace p3dx::avoidance {

/// What stops a turn on the spot under way (avoidance::turnStopped: the guard's stop zone on its
/// returns and the layer's cells, its tail check on the map), for chooseTurn: a way it stops is
/// never taken.
struct TurnStop {
  control::CollisionMonitorParams monitor;
  const map::ConfigSpace* map = nullptr;  ///< the guard's map (null: none); outlives the call
  std::vector<Eigen::Vector2d> points;    ///< the stop zone's returns, world
  std::vector<Eigen::Vector2d> cells;     ///< the layer's cells, world
  double omega = 0.0;                     ///< rad/s of the turn (the tracker's pivot)
};

/// What to plan.
struct ReplanRequest {
  geometry::Pose2 start;                   ///< the robot now, world
  std::vector<Eigen::Vector2d> waypoints;  ///< the rest of the mission in order, goal last
  std::vector<Eigen::Vector2d> obstacles;  ///< points to block (world), e.g. local layer cells
  double obstacle_radius = 0.1;            ///< m blocked around each point
  /// true: the obstacles stay in the planner's map for every later plan (a shut corridor stays
  /// shut); false: they count for this plan only (a detour round what may move).
  bool keep_obstacles = true;
  /// true: the obstacles kept so far are forgotten first. They are world points through the
  /// estimate of their time; once it jumped (a relocalization), they stand where the old belief
  /// put them, not where they are: kept, they shut corridors the robot never saw shut.
  bool forget_kept = false;
  double stamp_s = 0.0;    ///< when (s, the loop clock): kept obstacles expire after `memory_s`
  double min_turn = 0.05;  ///< rad: a smaller turn from start.theta is not prepended
  /// The robot's outline, for the turn on the spot: the shorter way is taken unless its tail or
  /// nose would come within kTurnGap of the map or of `obstacles` and the longer way keeps more.
  control::MonitorFootprint footprint;
  /// Non-null: the turn's way is judged on this map alone (not the obstacles), as the guard's
  /// tail check judges it: someone standing close to the robot (giving way) is in every way
  /// round, and the stop zone's turn check has the last word on them. Must outlive plan().
  const map::ConfigSpace* turn_map = nullptr;
  /// omega > 0: the turn on the spot goes the other way when the guard would stop the way chosen
  /// above under way and not the other (avoidance::turnStopped).
  TurnStop turn_stop;
};

/// A turn on the spot keeps at least this gap (m) from what is known, or goes the way that keeps
/// more.
inline constexpr double kTurnGap = 0.05;

/// The same turn on the spot (signed, rad) the long way round.
inline double otherWay(double turn) {
  return turn - std::copysign(2.0 * geometry::kPi, turn);
}

/// The new plan.
struct ReplanResult {
  bool ok = false;
  std::string error;                       ///< why not (names the place)
  trajectory::Trajectory reference;        ///< from the start, world frame
  std::vector<Eigen::Vector2d> waypoints;  ///< planned through: the start, then those kept
  std::size_t dropped = 0;                 ///< waypoints dropped (covered by an obstacle)
  double plan_time_s = 0.0;
};

/// Index of each waypoint's sample in `reference` (searched forward from the previous one's;
/// the reference passes through its waypoints). A waypoint never met gets reference.size().
std::vector<std::size_t> waypointSamples(const trajectory::Trajectory& reference,
                                         const std::vector<Eigen::Vector2d>& waypoints);

/// Prepends to `reference` a turn on the spot at its first sample from `heading` (rad) to the
/// first sample's heading, sampled every `dt` s at `omega` rad/s, the shorter way or (`long_way`)
/// the other; later samples are shifted in time. Nothing happens for a turn below `min_turn`
/// rad (the tracker drives through a turn smaller than its pivot_min_angle, but would stop on a
/// short run of turn samples).
void prependTurn(trajectory::Trajectory& reference, double heading, double omega, double dt,
                 double min_turn = 0.05, bool long_way = false);

/// The smallest gap (m; 0 or less: touching) between the footprint turning on the spot at `at`
/// by `turn` rad (signed: > 0 counter-clockwise; the pose at `at` itself left out) and the
/// non-free cells of `cspace` (its interpolated clearance) or the `points` (each blocking
/// `radius` m round it), checked every 0.05 rad and 0.05 m of the outline. The P3-DX turns about
/// its axle, its tail 0.3 m behind it: turning beside a wall swings the tail's corners 0.37 m out,
/// where the rear sonars look (the front ring does not).
double turnGap(const map::ConfigSpace& cspace, const std::vector<Eigen::Vector2d>& points,
               double radius, const geometry::Pose2& at, double turn,
               const control::MonitorFootprint& footprint);

/// The way of a give-way's first turn on the spot, or none.
enum class TurnWay { kShort, kLong, kRefused };

/// The way to turn on the spot at `at` by `turn` rad (the shorter way) or the other: the way
/// whose `walls` footprint keeps kTurnGap from the map; of two, the one whose `body` keeps
/// farther from the map and the `points` (the stop zone's returns, the local layer's cells).
/// A way whose `body` comes within `point_gap` of a point is never taken (someone standing beside
/// the tail: docs/safety.md "Giving way"): kRefused when neither way is clear of them, or when
/// the only way clear of them swings into the map the other way keeps off. With `stop`, a way the
/// guard would stop under way counts as not clear of them either.
TurnWay chooseTurn(const map::ConfigSpace& cspace, const std::vector<Eigen::Vector2d>& points,
                   const geometry::Pose2& at, double turn, const control::MonitorFootprint& walls,
                   const control::MonitorFootprint& body, double point_gap,
                   const TurnStop* stop = nullptr);

/// The planner with its own copy of the map.
class Replanner {
 public:
  /// @param memory_s how long kept obstacles stay in the map, s (0: for ever). What blocked the
  /// way once may be gone later (a person who stood in a corridor), a box stays as long as it
  /// is seen again.
  Replanner(map::OccupancyGrid grid, const map::ConfigSpaceParams& cspace,
            const mission::MissionOptions& options, double memory_s = 0.0);
  /// Adds the request's obstacles to the map (points closer to the start than the robot's
  /// inflation plus a cell are left out: the robot is there; for this plan only unless
  /// `keep_obstacles`) and plans. Never throws.
  ReplanResult plan(const ReplanRequest& request);
  /// Forgets the obstacles the plan of `stamp_s` kept (the robot did not take that plan: it
  /// moved first and plans again from there); the map is as if that plan had not been made.
  void unkeep(double stamp_s);
  /// The map with every obstacle kept (and not expired) at the last plan.
  const map::OccupancyGrid& grid() const { return grid_copied_ ? grid_ : base_; }

 private:
  // The map that plans block obstacles in, copied from base_ at the first that does: until
  // then it is base_ (a daemon builds three replanners, most of which never plan).
  map::OccupancyGrid& working();

  struct Kept {
    double stamp_s;
    std::vector<Eigen::Vector2d> points;
    double radius;
    Eigen::Vector2d start;  // the robot then (its own points left out round it)
  };
  void block(map::OccupancyGrid& grid, const std::vector<Eigen::Vector2d>& points, double radius,
             const Eigen::Vector2d& start) const;

  map::OccupancyGrid base_;  // the map as loaded
  double memory_s_;
  std::vector<Kept> kept_;
  map::OccupancyGrid grid_;
  bool grid_copied_ = false;
  map::ConfigSpaceParams cspace_;
  mission::MissionOptions options_;
};

}  // namespace p3dx::avoidance
