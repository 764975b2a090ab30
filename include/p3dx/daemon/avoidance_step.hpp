#pragma once
/// @file
/// The control loop's avoidance step, between the tracker's command and the robot:
///
/// - the avoidance::Guard (the stop zone on the sonar returns, the local obstacle layer,
///   waiting, bumps) over the static map;
/// - something ahead closing in faster than the robot drives (someone coming head-on): a
///   detour through a point 0.45 m to the freer side, where the stop zone holds the robot
///   while they pass;
/// - held for `detour_after` (a hold lasts through short releases: the stop zone lets the robot
///   creep and stops it again): a local detour, planned round what the layer holds (for this
///   plan only, with the robot's radius but not the planner's margin, on quadtree cells of the
///   layer's resolution) back to the rest of the mission, taken when it adds at most
///   `detour_max_extra` m;
/// - held for `wait_timeout`: a replan, the layer's obstacles kept in the planning map (the
///   floor's other way round when a corridor is shut), at most `max_replans` times; planned
///   with the planner's margin and with the robot's half width plus 5 cm, the second taken when
///   it is much shorter (a way narrowed by a bench);
/// - held for `give_way_after` by someone who came towards the robot (the head-on track saw
///   them closing in) where no detour passes them (a yielding person stands facing the robot
///   in a corridor too narrow for both): give way, a plan back to the nearest pocket off the
///   way (avoidance::findPocket: an office door's recess, an alcove, a junction) and on from
///   there to the rest of the mission; the robot waits `give_way_wait` in the pocket, out of
///   their line, while they pass, then goes on;
/// - no way at all: `blocked`, naming where.
///
/// Planning (the configuration space's distance transform, the quadtree planner: tens to
/// hundreds of ms) runs on a worker thread in real time while the robot is held stopped, or
/// inline in simulated time (the clock does not move meanwhile). The new reference and its
/// control::Tracker are built off the loop thread; the loop swaps its tracker for the new one.
/// step() is real-time safe apart from asking for a plan (the request's copy of the layer's
/// cells). Not thread-safe: the loop thread owns it.

#include <array>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "p3dx/avoidance/guard.hpp"
#include "p3dx/avoidance/replanner.hpp"
#include "p3dx/control/tracker.hpp"
#include "p3dx/geometry/pose2.hpp"
#include "p3dx/map/config_space.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/mission/mission.hpp"
#include "p3dx/robot/robot_interface.hpp"
#include "p3dx/telemetry/messages.hpp"
#include "p3dx/trajectory/trajectory.hpp"

namespace p3dx::daemon {

/// What a new plan is made of, for the trackers the step builds.
struct AvoidancePlanning {
  std::vector<Eigen::Vector2d> waypoints;  ///< the mission's, start first, goal last
  Eigen::Vector2d goal{0.0, 0.0};          ///< the goal (the trackers' goal)
  mission::MissionOptions planner;         ///< the mission's planner
  map::ConfigSpaceParams cspace;           ///< robot radius and planner margin
  control::TrackerParams tracker;
  control::SonarReactionParams sonar;
  double period_s = 0.1;  ///< the loop period
  bool threaded = true;   ///< plan on a worker thread (real time); false: inline
};

/// A plan the step made: its reference, the waypoints still ahead, the tracker following it.
struct AvoidancePlan {
  trajectory::Trajectory reference;
  std::vector<Eigen::Vector2d> waypoints;  ///< from the robot's position to the goal
  std::vector<std::size_t> waypoint_samples;
  std::unique_ptr<control::Tracker> tracker;  ///< follows `reference` (never moved)
  p3dx::plan_t message;                       ///< the P3DX_PLAN of it
  bool detour = false;                        ///< a local detour (else a replan)
  bool aside = false;                         ///< stepping aside for someone coming head-on
  bool give_way = false;                      ///< giving way: to a pocket, wait, go on
  Eigen::Vector2d pocket{0.0, 0.0};           ///< give_way: where it waits
  double pocket_s = 0.0;                      ///< give_way: the arc length there on `reference`
  double pocket_out_theta = 0.0;              ///< give_way: heading out of it (after its turn)
  std::vector<Eigen::Vector2d> watch_lane;    ///< give_way: the mission's reference near it
  double pocket_way_theta = 0.0;              ///< give_way: the mission's heading beside it
  /// A detour's path from where it leaves the plan it replaced to where it rejoins it (about
  /// every 0.1 m), and the arc length on `reference` where it rejoins; empty for a replan.
  std::vector<Eigen::Vector2d> detour_path;
  double rejoin_s = 0.0;
};

/// The part of `path` that leaves `old` (from its sample `from` on) and comes back to it:
/// its points about every `spacing` m from the last sample on `old` before it leaves to the
/// first one back on it (within `on` m of `old`), at most `max_length` m of it; `rejoin_s` is
/// the arc length on `path` of that last point. Empty when `path` never leaves `old`.
std::vector<Eigen::Vector2d> detourPart(const trajectory::Trajectory& path,
                                        const trajectory::Trajectory& old, std::size_t from,
                                        double spacing, double on, double max_length,
                                        double& rejoin_s);

/// What the step is doing beyond the guard.
enum class AvoidanceMode : std::int8_t {
  kGuard,      ///< the guard's command (free, slowed, waiting, backing off)
  kPlanning,   ///< held stopped while a detour or a replan is planned
  kNewPlan,    ///< a new plan this cycle: follow newPlan()
  kBlocked,    ///< no way: the run ends `blocked` (why: blockedReason())
  kBumpFault,  ///< too many bumps at one place
  kGivingWay,  ///< waiting in a pocket off the way while someone passes
};

/// One cycle's decision.
struct AvoidanceOutput {
  robot::VelocityCommand command;
  AvoidanceMode mode = AvoidanceMode::kGuard;
  avoidance::GuardOutput guard;
};

/// The guard and the planning over the map of the run.
class AvoidanceStep {
 public:
  /// @param grid the run's map (copied: the step's configuration space and the replanner's).
  /// @param reference the mission's reference (the waypoints' samples are found on it).
  AvoidanceStep(const avoidance::AvoidanceParams& params, const map::OccupancyGrid& grid,
                AvoidancePlanning planning, const trajectory::Trajectory& reference);
  ~AvoidanceStep();
  AvoidanceStep(const AvoidanceStep&) = delete;
  AvoidanceStep& operator=(const AvoidanceStep&) = delete;

  /// One cycle: the tracker's output `track` (its command, nearest sample) on the reference it
  /// follows, at the controller's world `pose`, the robot's report `state` (odometry, sonar,
  /// bumpers) at the loop clock `now_s`.
  const AvoidanceOutput& step(const geometry::Pose2& pose, const robot::RobotState& state,
                              double now_s, const control::TrackOutput& track);

  /// Asks for a replan from the robot's pose at the next step() (the localization found the
  /// robot elsewhere: the way on to the waypoints still ahead is planned from where it is).
  void requestReplan() { replan_requested_ = true; }
  /// The estimate jumped (a relocalization): what the layer and the replanners keep was put in
  /// the world through the old estimate and is forgotten; then a replan as requestReplan(). A
  /// replan that finds no way within kJumpSettle s of a jump does not end the run: the robot
  /// stands and it is tried again every kJumpRetryWait s, kJumpRetries times (the filter's next
  /// check may correct the belief, the layer sees what is really there), then `blocked`.
  void estimateJumped(double now_s);

  static constexpr double kJumpSettle = 10.0;    // s
  static constexpr double kJumpRetryWait = 3.0;  // s
  static constexpr int kJumpRetries = 3;

  /// The plan of a kNewPlan cycle (owned by the step for the rest of the run).
  const AvoidancePlan& newPlan() const { return *plans_.back(); }
  /// Why the run is blocked (kBlocked).
  const std::string& blockedReason() const { return blocked_; }

  double waitedSeconds() const { return guard_.waitedSeconds(); }
  std::uint64_t bumps() const { return guard_.bumps(); }
  std::uint64_t replans() const { return replans_; }
  std::uint64_t detours() const { return detours_; }
  /// Times the robot gave way (backed off to a pocket; counted in detours() too).
  std::uint64_t giveWays() const { return give_ways_; }
  /// Wall time of the longest plan so far, s.
  double maxPlanSeconds() const { return max_plan_s_; }
  const avoidance::Guard& guard() const { return guard_; }

  // What the last step() saw and did, for its telemetry (run_messages.hpp, makeAvoidance).
  /// The last step's output.
  const AvoidanceOutput& output() const { return out_; }
  /// The pose and the tracker's command of the last step.
  const geometry::Pose2& lastPose() const { return pose_; }
  const robot::VelocityCommand& lastInput() const { return input_; }
  /// Time held by the stop zone in the current hold at the last step, s (0: not held).
  double heldSeconds() const { return held_since_ < 0.0 ? 0.0 : last_now_ - held_since_; }
  /// The detour followed at the last step (null: none, or rejoined already).
  const AvoidancePlan* activeDetour() const { return active_detour_; }

 private:
  struct Job {
    avoidance::ReplanRequest request;
    bool detour = false;
    bool aside = false;                   // stepping aside for someone coming head-on
    bool give_way = false;                // to a pocket, then on (AvoidanceStep::giveWay)
    std::vector<Eigen::Vector2d> lane;    // give_way: the reference round the robot
    trajectory::Trajectory entry_from;    // give_way: the mission's reference round it
    double ahead = 0.3;                   // give_way: the pocket's way at most this far ahead (m)
    double behind = 1e9;                  // give_way: the pocket at most this far behind (m)
    double range = 1e9;                   // give_way: the way there at most this long (m)
    std::shared_ptr<Job> fallback;        // give_way: planned instead when there is no pocket
    std::vector<Eigen::Vector2d> driven;  // give_way: where the axle went lately (world)
    double max_length = 0.0;              // m: a longer detour is refused
    double may_move = 0.0;                // m the robot may still move before its turn
    std::int64_t utime = 0;
    const trajectory::Trajectory* old = nullptr;  // the plan followed when it was asked
    std::size_t old_index = 0;                    // the nearest sample on it then
  };
  struct Result {
    avoidance::ReplanResult result;
    std::unique_ptr<AvoidancePlan> plan;  // null when refused or failed
    bool detour = false;
    Eigen::Vector2d pocket{0.0, 0.0};  // a give-way's
    double pocket_s = 0.0;
    double pocket_out_theta = 0.0;
    double pocket_way_theta = 0.0;
    bool turn_refused = false;  // a give-way whose first turn would sweep someone beside
    double backoff_m = 0.0;     // ... and backing straight off this far lets it turn
    // A replan's or a detour's first turn the guard stops both ways: moving straight this far
    // (m; > 0 forward, < 0 back) lets it turn; planned again from there (0: `plan` is taken).
    double move_m = 0.0;
  };
  void submit(Job job);
  Result work(const Job& job);
  bool poll(Result& out);
  void workerLoop();
  void adopt(std::unique_ptr<AvoidancePlan> plan);
  Job makeStepAside(const geometry::Pose2& pose, const control::TrackOutput& track, double now_s);
  Job makeGiveWay(const geometry::Pose2& pose, const control::TrackOutput& track, double now_s);
  // Plans a give-way (makeGiveWay) on the worker, tried in this hold.
  void startGiveWay(const geometry::Pose2& pose, const control::TrackOutput& track, double now_s);
  Result giveWay(const Job& job);
  bool turnAway(trajectory::Trajectory& reference, const avoidance::ReplanRequest& request,
                const control::MonitorFootprint& body, const avoidance::TurnStop& stop) const;
  double backOffToTurn(const Job& job, const avoidance::ReplanRequest& request, double turn,
                       const avoidance::TurnStop& stop) const;
  // The least straight move (m; < 0 back along the way the robot came, > 0 forward within what
  // the stop zone sees) after which `turnable` holds at the pose there; 0: none.
  template <typename Turnable>
  double moveToTurn(const Job& job, const avoidance::ReplanRequest& request, bool forward,
                    const Turnable& turnable) const;
  bool givingWay(const geometry::Pose2& pose, const control::TrackOutput& track, double now_s);
  bool closingIn(const geometry::Pose2& pose, const robot::RobotState& state, double now_s);
  bool staticAhead(const geometry::Pose2& pose, double now_s, double range) const;
  /// The free width (m) beside whoever the head-on track follows, across the robot's heading,
  /// on the side with more: from where their body can be (the tracking sonar's arc at its
  /// range, less where other cones saw farther) out to the map's walls; 0 when the cones
  /// disagree.
  double roomBeside(const geometry::Pose2& pose) const;
  Job makeJob(const geometry::Pose2& pose, const control::TrackOutput& track, double now_s,
              bool detour);

  avoidance::AvoidanceParams params_;
  AvoidancePlanning planning_;
  map::ConfigSpace map_;
  avoidance::Guard guard_;
  // The worker's (or the loop's, inline) only. Detours keep the robot's radius from what the
  // layer holds but not the planner's margin (the stop zone still has the last word).
  avoidance::Replanner replanner_;
  avoidance::Replanner narrow_planner_;  // the same with a narrower margin (avoidance_step.cpp)
  avoidance::Replanner detour_planner_;
  AvoidanceOutput out_;
  // The plan followed now: the mission's, or the last of plans_.
  const trajectory::Trajectory* reference_;
  const trajectory::Trajectory* mission_reference_;  // the mission's (the corridors' middles)
  std::vector<Eigen::Vector2d> waypoints_;
  std::vector<std::size_t> waypoint_samples_;
  std::vector<std::unique_ptr<AvoidancePlan>> plans_;
  std::vector<Eigen::Vector2d> cells_;  // scratch: the layer's marked cells
  double held_since_ = -1.0;            // the hold (through short releases), AvoidanceStep::step
  double last_held_ = -1.0;
  Eigen::Vector2d hold_at_{0.0, 0.0};
  bool hold_unmapped_ = false;  // the hold met a return the map does not explain
  // Each front sonar's last readings with an unmapped return in the lane ahead, and the
  // distance driven then (AvoidanceStep::closingIn).
  struct ClosingSample {
    double t = 0.0, travel = 0.0, driven = 0.0;
  };
  struct SonarTrack {
    std::array<ClosingSample, 4> samples{};
    std::size_t n = 0;
    double stamp_s = -1.0;
    bool closing = false;
    double range_m = 0.0;       // the sonar's last reading, whatever it saw
    double prev_range_m = 0.0;  // the one before
  };
  std::array<SonarTrack, robot::kNumFrontSonars> tracks_{};
  double approach_lateral_ = 0.0;  // m, robot frame: where the one closing in was last seen
  double approach_range_ = 0.0;    // m: the sonar's range to them then
  int approach_sonar_ = 0;         // the front sonar that saw them
  double last_closing_s_ = -1.0;
  double driven_ = 0.0;
  double next_early_detour_ = -1.0;
  Eigen::Vector2d last_detour_at_{1e9, 1e9};  // where the last detour started
  bool detour_tried_ = false;                 // in this hold
  bool give_way_tried_ = false;               // in this hold
  double turn_refused_s_ = -1.0;  // a give-way's turn refused then (s): standing, retried
  // Moving straight to where a first turn on the spot is free, to plan from there: a give-way
  // (its turn refused where the robot stands: backing along the way it came), a replan or a
  // detour (their turn stopped both ways); and how far it moved since the last plan (m).
  enum class AfterMove : std::int8_t { kNone, kGiveWay, kReplan, kDetour };
  AfterMove after_move_ = AfterMove::kNone;
  double turn_stopped_since_ = -1.0;  // the tracker's turn on the spot stopped by the guard since
  double backed_m_ = 0.0;
  // Where the axle went lately (world, about every kDrivenSpacing m; a ring, newest at
  // trail_head_): the way behind the robot that is known free.
  static constexpr std::size_t kDrivenCap = 64;
  std::array<Eigen::Vector2d, kDrivenCap> trail_{};
  std::size_t trail_n_ = 0;
  std::size_t trail_head_ = 0;
  double last_approach_s_ = -1.0;              // someone was last seen closing in then
  const AvoidancePlan* giving_way_ = nullptr;  // the give-way plan followed now
  enum class GiveWayPhase : std::int8_t { kGoing, kTurning, kWatching };
  GiveWayPhase give_way_phase_ = GiveWayPhase::kGoing;
  double give_way_since_ = -1.0;        // watching the way out since
  double give_way_seen_ = -1.0;         // someone last seen there
  int give_way_side_ = 0;               // ... ahead of the pocket (+1) or behind it (-1); 0: nobody
  std::vector<Eigen::Vector2d> watch_;  // scratch: the stop zone's returns
  bool planning_now_ = false;
  bool replan_requested_ = false;
  bool forget_kept_ = false;  // the next replan forgets the replanners' kept obstacles
  double jumped_at_ = -1e9;   // the estimate last jumped then (s)
  int jump_retries_ = 0;      // replans retried since then
  double retry_at_ = -1.0;    // a failed replan after a jump is tried again then (s; < 0: none)
  std::uint64_t replans_ = 0;
  std::uint64_t detours_ = 0;
  std::uint64_t give_ways_ = 0;
  double max_plan_s_ = 0.0;
  std::string blocked_;
  geometry::Pose2 pose_;  // the last step's
  robot::VelocityCommand input_;
  double last_now_ = 0.0;
  const AvoidancePlan* active_detour_ = nullptr;
  // The worker (real time): one job and one result slot.
  std::mutex mutex_;
  std::condition_variable wake_;
  std::unique_ptr<Job> job_;
  std::unique_ptr<Result> result_;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace p3dx::daemon
