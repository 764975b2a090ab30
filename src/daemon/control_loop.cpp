#include "p3dx/daemon/control_loop.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "p3dx/daemon/avoidance_step.hpp"
#include "p3dx/daemon/progress_watchdog.hpp"
#include "p3dx/daemon/robot_fault.hpp"
#include "p3dx/daemon/run_messages.hpp"
#include "p3dx/localization/localization_runner.hpp"
#include "p3dx/telemetry/telemetry_worker.hpp"

namespace p3dx::daemon {

namespace {

using SteadyTime = std::chrono::steady_clock;

// m: the estimate moved this much more than the odometry in one cycle (a sweep or a path check
// re-initialised the belief, or it switched to another hypothesis): the plan from the old pose
// is no plan from the new one. Ordinary corrections are a few centimetres per cycle.
constexpr double kEstimateJump = 0.5;

const trajectory::Trajectory& requireParts(const LoopWiring& w) {
  if (w.robot == nullptr || w.clock == nullptr || w.reference == nullptr) {
    throw std::invalid_argument("ControlLoop: robot, clock and reference are required");
  }
  return *w.reference;
}

// Why the run is asked to stop (the signal thread, or CMD_STOP), or nullptr.
const char* stopRequest(const LoopWiring& w) {
  if (w.stop != nullptr && w.stop->load(std::memory_order_relaxed)) return "stop requested";
  if (w.command_stop != nullptr && w.command_stop->load(std::memory_order_relaxed)) {
    return "stop requested by command";
  }
  return nullptr;
}

double secondsSince(SteadyTime::time_point t0) {
  return std::chrono::duration<double>(SteadyTime::now() - t0).count();
}

// What one run keeps between cycles, and the pieces of a cycle that ControlLoop::run strings
// together: the mode and fault it reports, the pose, the figures, the timing, the watchdog.
class LoopRun {
 public:
  LoopRun(const LoopWiring& w, const LoopOptions& o, control::Tracker& tracker, double start_s)
      : w_(w),
        o_(o),
        tracker_(&tracker),
        reference_(w.reference),
        start_s_(start_s),
        last_ok_s_(start_s),
        stats_(1.0 / o.rate_hz),
        watchdog_(o.no_progress_timeout_s, start_s),
        status_(start_s, o.status_period_s),
        avoidance_schedule_(start_s, o.avoidance_period_s),
        sim_truth_schedule_(start_s, o.sim_truth_period_s),
        figures_(o.convergence_e_y),
        odom_origin_(w.initial_pose),
        relocalization_(o.relocalize) {
    out_.ref = w.reference->front();
    summary_.localization = w.localization != nullptr ? "mcl" : "odometry";
    summary_.driver = w.robot->name();
  }

  double start() const { return start_s_; }
  bool finished() const { return finished_; }
  robot::RobotState& state() { return state_; }
  LoopStats& stats() { return stats_; }

  // Ends the run: the robot commanded to stop, the outcome, the mode and fault reported.
  void end(RunOutcome outcome, std::int8_t mode, const char* fault) {
    safeStop();
    summary_.outcome = outcome;
    mode_ = mode;
    fault_ = fault;
    finished_ = true;
  }

  // A failed read: never leave the robot moving on stale data; wait for the link to come back,
  // up to the link timeout. True when the run ends.
  bool linkDown(robot::Status status, double wake) {
    safeStop();
    mode_ = p3dx::status_t::MODE_FAULT;
    fault_ = readFault(status);
    if (wake - last_ok_s_ > o_.link_timeout_s) {
      summary_.outcome = RunOutcome::kFault;
      finished_ = true;
    }
    return finished_;
  }

  // A good read: back from a link fault if there was one; the odometry counts.
  void linkUp(double wake) {
    if (mode_ == p3dx::status_t::MODE_FAULT) {
      mode_ = p3dx::status_t::MODE_TRACKING;
      fault_ = "";
      watchdog_.rearm(wake);
    }
    last_ok_s_ = wake;
    figures_.addOdometry(state_.odom);
  }

  // The world pose the controller trusts: the odometry through the initial pose, or the
  // localization's estimate. Returns the localization snapshot (null without localization).
  const localization::LocalizationSnapshot* localize() {
    odom_world_ = geometry::compose(odom_origin_, state_.odom);
    if (w_.localization == nullptr) {
      pose_ = odom_world_;
      return nullptr;
    }
    w_.localization->push({state_.odom, state_.sonar, state_.stamp_s});
    const bool had_estimate = snapshot_.stamp_s >= 0.0;
    const geometry::Pose2 before = geometry::compose(snapshot_.correction, state_.odom);
    snapshot_ = w_.localization->latest();
    pose_ = w_.localization->worldPose(state_.odom);
    if (had_estimate && geometry::distance(pose_, before) > kEstimateJump) jumped_ = true;
    // Towards the confidence's scale at a bounded rate: a smooth change of the command.
    const double target = localization::speedScale(snapshot_.health.confidence, o_.speed_scales);
    const double step = o_.speed_scale_rate / o_.rate_hz;
    speed_scale_ = std::clamp(target, speed_scale_ - step, speed_scale_ + step);
    figures_.addHealth(snapshot_.health, 1.0 / o_.rate_hz);
    return &snapshot_;
  }

  // Lost (relocalization.hpp): the robot stopped and turned on the spot while the filter
  // sweeps; once it answered, the way on from the new estimate (a replan, or the tracker
  // rejoins the reference). True while the behaviour has the robot (the command is written).
  bool relocalizing(double wake) {
    if (w_.localization == nullptr || !o_.relocalize.enabled) return false;
    const RelocalizeOutput& r = relocalization_.step(snapshot_.health, state_, wake);
    if (r.request_sweep) w_.localization->requestSweep();
    summary_.relocalization_sweeps = relocalization_.sweeps();
    if (r.phase == RelocalizePhase::kFailed) {
      end(RunOutcome::kFault, p3dx::status_t::MODE_FAULT, relocalization_.why());
      return true;
    }
    if (r.rejoin) jumped_ = true;
    if (!r.active) return false;
    command_ = r.command;
    out_.command = command_;
    w_.robot->write(command_);
    tracker_->setLastCommand(command_);
    watchdog_.rearm(wake);
    return true;
  }

  // The estimate jumped (kEstimateJump, or a sweep finished): the way on from the new estimate,
  // a replan from there to the waypoints still ahead (the avoidance step), or the tracker
  // rejoins its reference at the nearest sample.
  void goOnIfJumped(double wake) {
    if (!jumped_) return;
    jumped_ = false;
    if (w_.avoidance != nullptr) {
      w_.avoidance->estimateJumped(wake);
    } else {
      tracker_->rejoin(pose_);
    }
    watchdog_.rearm(wake);
  }

  // A paused run: the robot held still, the watchdog rearmed; true while paused.
  bool holding(double wake) {
    if (w_.requests == nullptr || !w_.requests->paused()) {
      if (mode_ == p3dx::status_t::MODE_PAUSED) mode_ = p3dx::status_t::MODE_TRACKING;
      return false;
    }
    safeStop();
    mode_ = p3dx::status_t::MODE_PAUSED;
    watchdog_.rearm(wake);
    return true;
  }

  // A set_pose waiting: MCL re-initialised around it (or spread over the map), or, with
  // odometry alone, the odometry frame moved so that the robot is where it was said to be.
  void resetPoseIfAsked() {
    if (w_.requests == nullptr) return;
    const std::optional<PoseReset> reset = w_.requests->takePoseReset();
    if (!reset) return;
    if (applyPoseReset(*reset, w_.localization, state_.odom, odom_origin_)) {
      w_.requests->originMoved(odom_origin_);
    }
  }

  const control::TrackOutput& track(double wake) {
    out_ = tracker_->step(pose_, state_, wake);
    command_ = out_.command;
    return out_;
  }

  // True when a bump is the avoidance step's business rather than the end of the run.
  bool bumpsHandled() const { return w_.avoidance != nullptr; }

  // The avoidance step's last word on the tracker's command: the stop zone, waiting, bumps,
  // a detour or a new plan, or the end of a blocked run. Time held, backing off or planning is
  // not a lack of progress. Returns the command to write.
  const robot::VelocityCommand& avoid(double wake) {
    if (w_.avoidance == nullptr) return command_;
    const AvoidanceOutput& a = w_.avoidance->step(pose_, state_, wake, out_);
    publishAvoidance(wake);
    command_ = a.command;
    out_.command = command_;  // telemetry and figures show what the robot is sent
    if (a.mode != AvoidanceMode::kGuard || a.guard.mode != avoidance::GuardMode::kClear) {
      watchdog_.rearm(wake);
    }
    if (a.mode == AvoidanceMode::kBumpFault) {
      end(RunOutcome::kFault, p3dx::status_t::MODE_FAULT, "repeated bumps at one place");
    } else if (a.mode == AvoidanceMode::kBlocked) {
      end(RunOutcome::kBlocked, p3dx::status_t::MODE_FAULT, w_.avoidance->blockedReason().c_str());
    } else if (a.mode == AvoidanceMode::kNewPlan) {
      follow(w_.avoidance->newPlan());
    }
    tracker_->setLastCommand(command_);
    return command_;
  }

  // P3DX_AVOIDANCE when due: at a low rate (its arrays are built here), and at once when the
  // step's mode or detour changes (a blocked run's last one goes out before the end).
  void publishAvoidance(double now) {
    if (w_.telemetry == nullptr) return;
    const std::int8_t key = avoidanceKey(*w_.avoidance);
    if (!avoidance_schedule_.due(now, key)) return;
    w_.telemetry->offer(makeAvoidance(now, *w_.avoidance));
    avoidance_schedule_.sent(now, key);
  }

  // A new plan from the avoidance step: its tracker from now on (its progress measured
  // afresh), published on P3DX_PLAN.
  void follow(const AvoidancePlan& plan) {
    tracker_ = plan.tracker.get();
    reference_ = &plan.reference;
    new_plan_ = true;
    if (w_.telemetry != nullptr) w_.telemetry->offer(plan.message);
  }

  // The command slowed while the estimate is not trustworthy (v and omega: the same path,
  // slower). Applied last: the tracker's limits and the avoidance step work on the unscaled
  // command (for the stop zone a faster command is the conservative one), and the tracker's
  // rate limits never see the factor, which changes at a bounded rate itself.
  robot::VelocityCommand slowed(const robot::VelocityCommand& c) const {
    return {c.v * speed_scale_, c.omega * speed_scale_, c.decel};
  }

  // The cycle's figures and its P3DX_STATE / P3DX_SONAR.
  void record(double wake, const localization::LocalizationSnapshot* estimate) {
    geometry::Pose2 truth;
    if (w_.truth != nullptr) truth = w_.truth->truePose();
    const geometry::Pose2* t = w_.truth != nullptr ? &truth : nullptr;
    figures_.addCycle(out_, pose_, t);
    if (w_.telemetry == nullptr) return;
    w_.telemetry->offer(
        makeState(wake, state_, odom_world_, pose_, t, estimate, out_, speed_scale_));
    w_.telemetry->offer(makeSonar(wake, state_, out_));
    offerSimTruth(*w_.telemetry, w_.truth, wake, sim_truth_schedule_);
  }

  // The goal reached, or no progress for too long.
  void checkEnd(double wake) {
    if (out_.phase == control::TrackPhase::kDone) {
      end(RunOutcome::kGoalReached, p3dx::status_t::MODE_DONE, "");
    } else if (new_plan_) {
      // This cycle's output is still the old tracker's: the new plan's progress starts next.
      watchdog_ = ProgressWatchdog(o_.no_progress_timeout_s, wake);
      new_plan_ = false;
    } else if (watchdog_.stalled(progressMetric(out_, reference_->back().s), wake)) {
      end(RunOutcome::kNoProgress, p3dx::status_t::MODE_FAULT, "no progress");
    }
  }

  // P3DX_STATUS when due (or `force`d, at the end).
  void publishStatus(double now, bool force) {
    if (w_.telemetry == nullptr || (!force && !status_.due(now, mode_))) return;
    const StatusFields fields{mode_, fault_, out_.progress, w_.telemetry->dropped(),
                              w_.telemetry->errors()};
    p3dx::status_t status = makeStatus(now, fields, stats_.figures());
    if (w_.requests != nullptr) w_.requests->annotate(status);
    if (w_.annotate_status) w_.annotate_status(status);
    w_.telemetry->offer(std::move(status));
    status_.sent(now, mode_);
  }

  RunSummary finish(double end_s) {
    RunSummary& s = summary_;
    s.fault = fault_;
    s.goal_reached = s.outcome == RunOutcome::kGoalReached;
    s.duration_s = end_s - start_s_;
    s.progress = out_.progress;
    s.final_pose_error_m = (Eigen::Vector2d(pose_.x, pose_.y) - w_.goal).norm();
    figures_.fill(s, w_.truth != nullptr);
    if (w_.truth != nullptr) {
      const geometry::Pose2 truth = w_.truth->truePose();
      s.final_error_m = (Eigen::Vector2d(truth.x, truth.y) - w_.goal).norm();
      s.odometry_drift_m = geometry::distance(truth, odom_world_);
      s.collisions = w_.truth->collisions();
      s.collisions_moving = w_.truth->collisionsMoving();
      if (s.outcome == RunOutcome::kGoalReached && s.collisions_moving > 0) {
        s.outcome = RunOutcome::kGoalReachedWithCollisions;
      }
      s.min_clearance_m = w_.truth->minClearance();
    }
    if (w_.avoidance != nullptr) {
      s.wait_s = w_.avoidance->waitedSeconds();
      s.bumps = w_.avoidance->bumps();
      s.replans = w_.avoidance->replans();
      s.detours = w_.avoidance->detours();
      s.give_ways = w_.avoidance->giveWays();
    }
    s.loop = stats_.figures();
    if (w_.telemetry != nullptr) {
      publishStatus(end_s, true);
      s.telemetry_dropped = w_.telemetry->dropped();
    }
    return s;
  }

 private:
  void safeStop() {
    const robot::VelocityCommand zero{};
    w_.robot->write(zero);
    tracker_->setLastCommand(zero);
  }

  const LoopWiring& w_;
  const LoopOptions& o_;
  control::Tracker* tracker_;                // the mission's, or the avoidance step's last plan's
  const trajectory::Trajectory* reference_;  // the one it follows
  double start_s_;
  double last_ok_s_;  // the last good read
  LoopStats stats_;
  ProgressWatchdog watchdog_;
  StatusSchedule status_;
  StatusSchedule avoidance_schedule_;
  StatusSchedule sim_truth_schedule_;
  RunFigures figures_;
  RunSummary summary_;
  robot::RobotState state_;
  localization::LocalizationSnapshot snapshot_;
  control::TrackOutput out_;
  robot::VelocityCommand command_;  // what this cycle writes
  geometry::Pose2 odom_origin_;     // world pose of the odometry frame (set_pose moves it)
  geometry::Pose2 pose_, odom_world_;
  double speed_scale_ = 1.0;
  Relocalization relocalization_;
  std::int8_t mode_ = p3dx::status_t::MODE_TRACKING;
  const char* fault_ = "";
  bool finished_ = false;
  bool new_plan_ = false;  // followed since the last checkEnd
  bool jumped_ = false;    // the estimate jumped: goOnIfJumped() at the next tracking cycle
};

}  // namespace

bool applyPoseReset(const PoseReset& reset, localization::LocalizationRunner* localization,
                    const geometry::Pose2& odom, geometry::Pose2& odom_origin) {
  if (localization != nullptr) {
    if (reset.global) {
      localization->requestResetGlobal();
    } else {
      localization->requestResetTo(reset.pose, reset.std_xy, reset.std_xy, reset.std_theta);
    }
    return false;
  }
  if (reset.global) return false;  // nothing to spread without a filter
  odom_origin = geometry::compose(reset.pose, geometry::inverse(odom));
  return true;
}

ControlLoop::ControlLoop(const LoopWiring& wiring, const control::TrackerParams& tracker,
                         const control::SonarReactionParams& sonar, const LoopOptions& options)
    : w_(wiring),
      options_(options),
      tracker_(requireParts(wiring), wiring.goal, tracker, sonar, 1.0 / options.rate_hz) {}

RunSummary ControlLoop::run() {
  robot::Clock& clock = *w_.clock;
  LoopRun r(w_, options_, tracker_, clock.now());
  double deadline = r.start();
  while (!r.finished()) {
    clock.sleepUntil(deadline);
    const double wake = clock.now();
    const SteadyTime::time_point c0 = SteadyTime::now();
    if (const char* why = stopRequest(w_)) {
      r.end(RunOutcome::kStopped, p3dx::status_t::MODE_STOPPED, why);
      break;
    }
    if (const char* why = w_.requests != nullptr ? w_.requests->cancelled() : nullptr) {
      r.end(RunOutcome::kStopped, p3dx::status_t::MODE_STOPPED, why);
      break;
    }
    // Read the odometry (with the sonar and the robot's own faults).
    const robot::Status status = w_.robot->read(r.state());
    if (status != robot::Status::kOk) {
      if (r.linkDown(status, wake)) break;
    } else if (const char* fault = robotFault(r.state(), r.bumpsHandled())) {
      r.end(RunOutcome::kFault, p3dx::status_t::MODE_FAULT, fault);
      break;
    } else {
      r.linkUp(wake);
      r.resetPoseIfAsked();
      // Localize: the world pose the controller trusts.
      const localization::LocalizationSnapshot* estimate = r.localize();
      if (r.holding(wake)) {
        r.publishStatus(wake, false);
        r.stats().record(wake, deadline, secondsSince(c0));
        deadline = r.stats().nextDeadline(deadline, clock.now());
        continue;
      }
      if (r.relocalizing(wake)) {
        if (r.finished()) break;
        r.record(wake, estimate);
        r.publishStatus(wake, false);
        r.stats().record(wake, deadline, secondsSince(c0));
        deadline = r.stats().nextDeadline(deadline, clock.now());
        continue;
      }
      r.goOnIfJumped(wake);
      // Nearest point -> tracking law -> sonar reactions -> limits (the tracker's step).
      r.track(wake);
      // Stop zone, waiting, bumps (the avoidance step), slower while the estimate is not
      // trustworthy, then write the command.
      w_.robot->write(r.slowed(r.avoid(wake)));
      if (r.finished()) break;
      r.record(wake, estimate);
      r.checkEnd(wake);
    }
    r.publishStatus(wake, false);
    r.stats().record(wake, deadline, secondsSince(c0));
    if (wake - r.start() > options_.max_duration_s) {
      r.end(RunOutcome::kNoProgress, p3dx::status_t::MODE_FAULT, "time limit");
      break;
    }
    deadline = r.stats().nextDeadline(deadline, clock.now());
  }
  return r.finish(clock.now());
}

}  // namespace p3dx::daemon
