#pragma once
/// @file
/// The avoidance step of the control loop: between the tracker's command and the robot. Each
/// cycle it
///
/// 1. feeds the new sonar readings into the local layer (at the localization pose);
/// 2. keeps the latest return of each sonar in the odometry frame, and hands them, moved into
///    the robot frame of now, to the collision monitor (the stop zone), which gets the last word
///    on the command;
/// 3. counts the time the robot is held by the stop zone while the tracker wants to go on, and
///    asks for a new plan after `wait_timeout`;
/// 4. handles a bump: stop, move a little away from it, straight (back off after a front bump,
///    forward after a rear one) when the map and the layer (and ahead the sonar returns) say the
///    way is clear, mark the place in the layer, go on; `max_bumps` bumps within `bump_radius` end
///    the run.
///
/// Real-time safe after construction (no allocation in step()); a cycle costs tens of µs.

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "p3dx/avoidance/local_layer.hpp"
#include "p3dx/control/collision_monitor.hpp"
#include "p3dx/geometry/pose2.hpp"
#include "p3dx/map/config_space.hpp"
#include "p3dx/robot/robot_interface.hpp"

namespace p3dx::avoidance {

/// `avoidance:` in the daemon's configuration.
struct AvoidanceParams {
  bool enabled = true;                      ///< false: the sonar reactions of table 1 alone
  control::CollisionMonitorParams monitor;  ///< stop zone and slowdown
  LocalLayerParams layer;                   ///< the rolling grid
  double sonar_max_age = 0.5;               ///< s: older returns are not in the stop zone
  double detour_after = 2.0;                ///< s held before a local detour is tried
  double detour_max_extra = 5.0;            ///< m a detour may add to the rest of the way
  double wait_timeout = 8.0;                ///< s held by the stop zone before replanning
  int max_replans = 4;                      ///< replans in a run before `blocked`
  double replan_memory = 120.0;    ///< s what was replanned round stays in the map (0: for ever)
  double backoff_distance = 0.15;  ///< m backed off after a front bump (forward after a rear one)
  double backoff_speed = 0.1;      ///< m/s
  int max_bumps = 3;               ///< bumps within bump_radius that end the run
  double bump_radius = 0.5;        ///< m
  /// Giving way (docs/safety.md): held by someone who came towards the robot where no detour
  /// passes them, back off to the nearest pocket off the way, wait there, go on.
  bool give_way = true;
  double give_way_after = 3.0;   ///< s held before giving way (instead of a detour)
  double give_way_wait = 4.0;    ///< s waited in the pocket
  double give_way_range = 8.0;   ///< m at most of way to the pocket
  double give_way_offset = 1.1;  ///< m the pocket keeps from the reference
  /// m/s^2 the robot brakes at, straight, when the stop zone stops it by a return the map does
  /// not explain while it is still faster than the slowdown lets it be there: someone who
  /// stepped into the path from beside it. At most robot::kTransAccTop; at or below the robot's
  /// own deceleration (robot::kTransDecel): never harder than that.
  double stop_decel = 1.0;
  /// The slowdown beside what the local layer holds (Nav2's slowdown polygon; docs/safety.md
  /// "The slowdown beside"): someone standing beside the way may step in when the nose is already
  /// close, and from full speed the next sonar reading comes too late for any braking. A cell the
  /// layer holds ahead of the nose within `beside_ahead` of travel along the commanded arc, in the
  /// swept path grown by `beside_width` each side, slows the robot as the stop zone slows for a
  /// return in its path, by `beside_time` for its slow_time and with `beside_speed` for its creep:
  /// v <= max(beside_speed, (travel - stop_distance) / beside_time) (0: beside_speed all the way),
  /// v and omega scaled together. Not when the stop zone stops for something in the path before
  /// the nose comes abreast of the cell. beside_speed 0: off. The layer, not the raw returns: a
  /// wall or a door the map explains does not slow the robot.
  double beside_speed = 0.15;  ///< m/s (0: off)
  double beside_width = 0.7;   ///< m beyond each side of the swept path
  double beside_ahead = 1.2;   ///< m of travel ahead of the nose looked at
  double beside_time = 1.5;    ///< s
};

/// What the guard is doing.
enum class GuardMode : std::int8_t {
  kClear,       ///< the command passes (maybe slowed)
  kWaiting,     ///< held by the stop zone, waiting for the way to clear
  kReplanDue,   ///< held for wait_timeout: the loop should replan
  kBackingOff,  ///< after a bump
  kBumpFault,   ///< too many bumps at one place
};

/// One cycle's decision.
struct GuardOutput {
  robot::VelocityCommand command;
  GuardMode mode = GuardMode::kClear;
  control::MonitorState monitor = control::MonitorState::kFree;
  double travel_to_contact = 1e9;  ///< m along the commanded arc to the nearest return
  bool bumped = false;             ///< a new bump this cycle
  /// Stopped (or slowed to within stop_distance) by a return the map does not explain (more
  /// than `layer.map_tolerance` from its obstacles): something in the way, not a wall the
  /// reference passes close to.
  bool unmapped_stop = false;
  /// A tight turn was dropped: it would have swung the tail into a wall of the map, or (a turn
  /// on the spot) the footprint into a cell the layer holds.
  bool tail_blocked = false;
  /// Braking at `stop_decel` (the command's decel): a hard stop (straight) or a hard slowdown
  /// (the slowdown's arc).
  bool hard_stop = false;
  /// Slowed to `beside_speed` by what the layer holds beside the way (besideSpeedLimit).
  bool beside_slow = false;
};

/// The slowdown beside what the layer holds: the speed (m/s, >= 0) a forward `command` may have
/// with the layer's `cells` (their centres, robot frame) about. `travel` is the least travel along
/// the command's arc before a cell ahead of the nose (x > footprint.front) enters the footprint
/// grown by the stop zone's side_margin plus `beside_width` each side, within `beside_ahead`; the
/// limit is then max(beside_speed, (travel - stop_distance) / beside_time) (beside_speed when
/// beside_time is 0), unless the stop zone stops before the nose gets there for something in the
/// path (`zone_travel`: the stop zone's travel to its returns; or a cell in the path with
/// side_margin) within stop_distance + travel. Infinity when no cell is in reach, the slowdown is
/// off (beside_speed 0) or the command is not forward. A cell beside the body (the nose past it)
/// does not slow: someone stepping in there meets the robot's side. Pure, allocation-free.
double besideSpeedLimit(const Eigen::Vector2d* cells, std::size_t count,
                        const robot::VelocityCommand& command, const AvoidanceParams& params,
                        double zone_travel = std::numeric_limits<double>::infinity());

/// How far (m, from the axle) besideSpeedLimit looks: the cells it can see lie within this of
/// the robot.
double besideReach(const AvoidanceParams& params);

/// The guard's tail check: a turn on the spot or on a tight arc (faster than 0.2 rad/s, radius
/// under 0.5 m) of `command` at `pose` that brings a point of the footprint's rear half (the
/// outline every 5 cm) within 8 cm of `map` and closer than it is now, over `turn_lookahead`.
bool tailSweepsIntoMap(const map::ConfigSpace& map, const control::CollisionMonitorParams& monitor,
                       const geometry::Pose2& pose, const robot::VelocityCommand& command);

/// The turn margin (m) of the local layer's cells in turnSweepsCells: none. A cell (0.1 m)
/// stands for a surface somewhere in it, its centre up to half its diagonal beyond it or short
/// of it; the stop zone's 3 cm on them cost the bench scenario its time (seeds 16-45: 35.3 ->
/// 37.8 s and 37.3 -> 43.2 s median lost) for nothing the suite touched (docs/safety.md).
inline constexpr double kCellTurnMargin = 0.0;

/// The guard's check of a turn on the spot by `angle` rad (signed) against the local layer's
/// cells near the robot (`cells`, their centres in the robot frame): the stop zone's turn check
/// (control::turnSweepsPoint) on them with kCellTurnMargin for its turn margin. Real-time safe.
bool turnSweepsCells(const Eigen::Vector2d* cells, std::size_t count, double angle,
                     const control::CollisionMonitorParams& monitor);

/// The guard's checks of a turn on the spot are made this often along a whole turn (rad).
inline constexpr double kTurnCheckStep = 0.05;

/// What Guard::step does to a turn on the spot under way: true when turning at `at` by `turn` rad
/// (signed) at `omega` rad/s (slowing to end on the heading) is stopped before its end, by the
/// stop zone's turn check (control::turnSweepsPoint) on `points` (world; they stand still: the
/// stop zone's returns), by its check of the layer's `cells` (world, turnSweepsCells) or by the
/// tail check on `map` (null: none), each made where the guard would make it (every
/// kTurnCheckStep of the way). A plan whose first turn this stops leaves the robot standing in
/// the way (docs/safety.md "Giving way").
bool turnStopped(const control::CollisionMonitorParams& monitor, const map::ConfigSpace* map,
                 const std::vector<Eigen::Vector2d>& points, const geometry::Pose2& at, double turn,
                 double omega, const std::vector<Eigen::Vector2d>& cells = {});

/// The avoidance step. Not thread-safe (the loop thread owns it).
class Guard {
 public:
  /// @param map the static map (explains echoes, tells a clear rear); may be null; must
  /// outlive the guard.
  Guard(const AvoidanceParams& params, const map::ConfigSpace* map);

  /// One cycle: `pose` the world pose the controller trusts, `state` the robot's report (odom,
  /// sonar, bumpers), `now_s` the loop clock, `desired` the tracker's command.
  GuardOutput step(const geometry::Pose2& pose, const robot::RobotState& state, double now_s,
                   const robot::VelocityCommand& desired);

  /// The loop has replanned (or decided not to): the wait starts again.
  void resetWait() { held_since_ = -1.0; }

  /// Backs straight off `distance` m at backoff_speed from the next step() on, then goes on
  /// (no pause): the caller has checked the way behind (the front ring does not see it).
  /// Given up, as after a bump, on a rear bump or when it takes a second longer than it should.
  void backOff(double distance) { moveStraight(-distance); }
  /// Moves straight `distance` m (> 0 forward, < 0 back) at backoff_speed from the next step()
  /// on, then goes on (no pause), as backOff(); forward, the stop zone ends it early (a return
  /// within stop_distance ahead).
  void moveStraight(double distance) {
    asked_backoff_ = std::abs(distance);
    asked_direction_ = distance > 0.0 ? 1 : -1;
  }
  /// Backing off (after a bump, or asked), or about to.
  bool backingOff() const { return backing_off_ || asked_backoff_ > 0.0; }

  /// The sonar returns the last step() handed to the stop zone, in the world frame at `pose`
  /// (appended to `out`). Unlike the layer they include echoes the map explains: a box against
  /// a wall is there up to the wall.
  void recentReturns(const geometry::Pose2& pose, std::vector<Eigen::Vector2d>& out) const;

  const LocalLayer& layer() const { return layer_; }
  LocalLayer& layer() { return layer_; }
  const AvoidanceParams& params() const { return params_; }
  /// Time held by the stop zone so far (s), bumps handled so far.
  double waitedSeconds() const { return waited_s_; }
  std::uint64_t bumps() const { return bumps_; }

 private:
  // The strip the robot would drive through backing off (-1) or going forward (+1) after a bump.
  bool stripClear(const geometry::Pose2& pose, double now_s, int direction) const;
  bool unmappedStop(const geometry::Pose2& pose, const robot::VelocityCommand& desired) const;
  double unmappedTravel(const geometry::Pose2& pose, const robot::VelocityCommand& desired,
                        double horizon) const;

  AvoidanceParams params_;
  const map::ConfigSpace* map_;
  LocalLayer layer_;
  std::array<double, robot::kNumFrontSonars> last_stamp_{};
  // Latest return points of each sonar (axis and two off-axis points), odometry frame.
  static constexpr int kPointsPerSonar = 3;
  std::array<Eigen::Vector2d, robot::kNumFrontSonars * kPointsPerSonar> odom_points_{};
  std::array<bool, robot::kNumFrontSonars> has_return_{};
  std::array<double, robot::kNumFrontSonars> return_stamp_{};
  std::array<Eigen::Vector2d, robot::kNumFrontSonars * kPointsPerSonar> robot_points_{};
  std::size_t n_points_ = 0;  // of robot_points_, the last step
  // The layer's cells within reach of a turn on the spot (robot frame, the last step): the
  // footprint's farthest corner, the turn margin and half a cell's diagonal.
  double cell_reach_ = 0.0;
  std::vector<Eigen::Vector2d> near_cells_;
  std::size_t n_cells_ = 0;
  // The layer's cells within beside_reach_ (besideReach; robot frame, the last step).
  double beside_reach_ = 0.0;
  std::vector<Eigen::Vector2d> beside_cells_;
  double held_since_ = -1.0;
  double last_now_ = -1.0;
  double waited_s_ = 0.0;
  std::uint64_t bumps_ = 0;
  bool was_bumped_ = false;
  bool backing_off_ = false;
  // Braking at stop_decel until the robot is down to v_creep.
  bool hard_stop_ = false;
  bool hard_slow_ = false;
  int backoff_direction_ = -1;  // -1 back (a front bump), +1 forward (a rear bump)
  double backoff_goal_ = 0.0;   // m to move
  double asked_backoff_ = 0.0;  // m: moveStraight() asked for it, from the next step
  int asked_direction_ = -1;    // ... back (-1) or forward (+1)
  bool backoff_asked_ = false;  // the back-off under way was asked (no pause after it)
  geometry::Pose2 backoff_start_;
  double backoff_until_ = -1.0;  // given up then
  double pause_until_ = -1.0;
  std::vector<Eigen::Vector2d> bump_places_;
};

}  // namespace p3dx::avoidance
