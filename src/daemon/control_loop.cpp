#include "p3dx/daemon/control_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "p3dx/localization/localization_runner.hpp"
#include "p3dx/telemetry/telemetry_worker.hpp"

namespace p3dx::daemon {

namespace {

std::int64_t toUtime(double t_s) {
  return static_cast<std::int64_t>(std::llround(t_s * 1e6));
}

const trajectory::Trajectory& requireParts(const LoopWiring& w) {
  if (w.robot == nullptr || w.clock == nullptr || w.reference == nullptr) {
    throw std::invalid_argument("ControlLoop: robot, clock and reference are required");
  }
  return *w.reference;
}

// Telemetry snapshot of one cycle.
p3dx::state_t makeState(double now, const robot::RobotState& rs, const geometry::Pose2& odom_world,
                        const geometry::Pose2& pose, const GroundTruth* truth,
                        const localization::LocalizationSnapshot* est,
                        const control::TrackOutput& out) {
  p3dx::state_t m{};
  m.utime = toUtime(now);
  m.odom_x = odom_world.x;
  m.odom_y = odom_world.y;
  m.odom_theta = odom_world.theta;
  m.pose_x = pose.x;
  m.pose_y = pose.y;
  m.pose_theta = pose.theta;
  m.has_truth = truth != nullptr;
  if (truth != nullptr) {
    const geometry::Pose2 t = truth->truePose();
    m.true_x = t.x;
    m.true_y = t.y;
    m.true_theta = t.theta;
  }
  m.has_estimate = est != nullptr;
  if (est != nullptr) {
    m.est_std_x = est->spread.std_x;
    m.est_std_y = est->spread.std_y;
    m.est_std_theta = est->spread.std_theta;
  }
  m.ref_x = out.ref.x;
  m.ref_y = out.ref.y;
  m.ref_theta = out.ref.theta;
  m.ref_index = static_cast<std::int32_t>(out.ref_index);
  m.ref_s = out.ref.s;
  m.ref_t = out.ref.t;
  m.e_x = out.e_x;
  m.e_y = out.e_y;
  m.e_theta = out.e_theta;
  m.v_ref = out.v_ref;
  m.omega_ref = out.omega_ref;
  m.v_cmd = out.command.v;
  m.omega_cmd = out.command.omega;
  m.v_meas = rs.v;
  m.omega_meas = rs.omega;
  m.danger_level = static_cast<std::int8_t>(out.danger_level);
  m.sonar_adjust = out.sonar_adjust;
  return m;
}

p3dx::sonar_t makeSonar(double now, const robot::RobotState& rs, const control::TrackOutput& out) {
  p3dx::sonar_t m{};
  m.utime = toUtime(now);
  for (int i = 0; i < robot::kNumFrontSonars; ++i) {
    m.range[i] = rs.sonar[i].range_m;
    m.range_utime[i] = rs.sonar[i].stamp_s < 0.0 ? -1 : toUtime(rs.sonar[i].stamp_s);
    m.angle[i] = robot::kFrontSonarMounts[i].theta;
    m.danger[i] = out.danger[i];
  }
  m.danger_level = static_cast<std::int8_t>(out.danger_level);
  return m;
}

}  // namespace

ControlLoop::ControlLoop(const LoopWiring& wiring, const ControlConfig& control,
                         const SonarConfig& sonar, const LoopOptions& options)
    : w_(wiring),
      control_(control),
      sonar_(sonar),
      options_(options),
      tracker_(requireParts(wiring), wiring.goal, control, sonar, 1.0 / control.rate_hz) {}

RunSummary ControlLoop::run() {
  using SteadyTime = std::chrono::steady_clock;
  RunSummary sum;
  sum.localization = w_.localization != nullptr ? "mcl" : "odometry";
  sum.driver = w_.robot->name();
  const double period = 1.0 / control_.rate_hz;
  LoopStats stats(period);
  robot::Clock& clock = *w_.clock;
  robot::RobotInterface& robot = *w_.robot;

  robot::RobotState state;
  control::TrackOutput out;
  out.ref = w_.reference->front();
  const double start = clock.now();
  double deadline = start;
  double last_ok = start;
  double next_status = start;
  double best_progress = -1e300;
  double last_progress_time = start;
  std::int8_t mode = p3dx::status_t::MODE_TRACKING;
  std::int8_t published_mode = -1;
  const char* fault = "";
  bool finished = false;
  bool have_odom = false;
  geometry::Pose2 last_odom;

  // Figures.
  bool converged = false;
  double ct_sq = 0.0, ct_max = 0.0;
  std::uint64_t ct_n = 0;
  double est_sq = 0.0, est_max = 0.0;
  std::uint64_t est_n = 0;
  geometry::Pose2 pose, odom_world;

  auto sendStatus = [&](double now, bool force) {
    if (w_.telemetry == nullptr) return;
    if (!force && mode == published_mode && now < next_status - 1e-6) return;
    p3dx::status_t m{};
    m.utime = toUtime(now);
    m.mode = mode;
    m.fault = fault;
    m.progress = out.progress;
    const LoopFigures f = stats.figures();
    m.period = period;
    m.lateness_p50 = f.lateness_p50_s;
    m.lateness_p99 = f.lateness_p99_s;
    m.lateness_max = f.lateness_max_s;
    m.compute_p99 = f.compute_p99_s;
    m.overruns = static_cast<std::int64_t>(f.overruns);
    m.telemetry_dropped = static_cast<std::int64_t>(w_.telemetry->dropped());
    m.telemetry_errors = static_cast<std::int64_t>(w_.telemetry->errors());
    m.cycles = static_cast<std::int64_t>(f.cycles);
    w_.telemetry->offer(std::move(m));
    published_mode = mode;
    next_status += options_.status_period_s;  // on a fixed schedule, re-based when behind
    if (next_status <= now) next_status = now + options_.status_period_s;
  };

  auto safeStop = [&]() {
    const robot::VelocityCommand zero{};
    robot.write(zero);
    tracker_.setLastCommand(zero);
  };

  while (!finished) {
    clock.sleepUntil(deadline);
    const double wake = clock.now();
    const SteadyTime::time_point c0 = SteadyTime::now();

    const bool signal_stop = w_.stop != nullptr && w_.stop->load(std::memory_order_relaxed);
    const bool command_stop =
        w_.command_stop != nullptr && w_.command_stop->load(std::memory_order_relaxed);
    if (signal_stop || command_stop) {
      safeStop();
      sum.outcome = RunOutcome::kStopped;
      mode = p3dx::status_t::MODE_STOPPED;
      fault = signal_stop ? "stop requested" : "stop requested by command";
      break;
    }

    const robot::Status st = robot.read(state);
    if (st != robot::Status::kOk) {
      // Never leave the robot moving on stale data; wait for the link to come back.
      safeStop();
      mode = p3dx::status_t::MODE_FAULT;
      fault = st == robot::Status::kError ? "link" : "no data";
      if (wake - last_ok > options_.link_timeout_s) {
        sum.outcome = RunOutcome::kFault;
        break;
      }
      sendStatus(wake, false);
    } else if (state.stop_button || state.bumped || state.stalled || !state.motors_enabled) {
      safeStop();
      mode = p3dx::status_t::MODE_FAULT;
      fault = state.stop_button ? "stop button"
              : state.bumped    ? "bumper"
              : state.stalled   ? "stall"
                                : "motors disabled";
      sum.outcome = RunOutcome::kFault;
      break;
    } else {
      if (mode == p3dx::status_t::MODE_FAULT) {
        mode = p3dx::status_t::MODE_TRACKING;  // link back
        fault = "";
        last_progress_time = wake;
      }
      last_ok = wake;
      if (have_odom) sum.distance_m += geometry::distance(last_odom, state.odom);
      last_odom = state.odom;
      have_odom = true;

      odom_world = geometry::compose(w_.initial_pose, state.odom);
      localization::LocalizationSnapshot snap;
      if (w_.localization != nullptr) {
        w_.localization->push({state.odom, state.sonar, state.stamp_s});
        snap = w_.localization->latest();
        pose = w_.localization->worldPose(state.odom);
      } else {
        pose = odom_world;
      }

      out = tracker_.step(pose, state, wake);
      robot.write(out.command);
      if (out.danger_level >= 1) ++sum.sonar_level1_cycles;
      if (out.danger_level >= 2) ++sum.sonar_level2_cycles;

      // Figures after the first convergence (|e_y| below the threshold).
      if (!converged && std::fabs(out.e_y) < options_.convergence_e_y) converged = true;
      double cross_track = out.e_y;
      if (w_.truth != nullptr) {
        const geometry::Pose2 truth = w_.truth->truePose();
        const double err = geometry::distance(truth, pose);
        est_sq += err * err;
        est_max = std::max(est_max, err);
        ++est_n;
        // Lateral offset of the true pose from the reference sample's line.
        cross_track = -std::sin(out.ref.theta) * (truth.x - out.ref.x) +
                      std::cos(out.ref.theta) * (truth.y - out.ref.y);
      }
      if (converged && out.phase == control::TrackPhase::kTracking) {
        ct_sq += cross_track * cross_track;
        ct_max = std::max(ct_max, std::fabs(cross_track));
        ++ct_n;
      }

      if (w_.telemetry != nullptr) {
        w_.telemetry->offer(makeState(wake, state, odom_world, pose, w_.truth,
                                      w_.localization != nullptr ? &snap : nullptr, out));
        w_.telemetry->offer(makeSonar(wake, state, out));
      }

      if (out.phase == control::TrackPhase::kDone) {
        safeStop();
        sum.outcome = RunOutcome::kGoalReached;
        mode = p3dx::status_t::MODE_DONE;
        finished = true;
      } else {
        // Progress: arc length along the reference, then (regulating) the distance to the goal
        // shrinking. A turn on the spot is short; it is not progress, nor a failure.
        const double total = w_.reference->back().s;
        const double metric = out.phase == control::TrackPhase::kRegulating
                                  ? total + 10.0 - out.goal_distance
                                  : out.progress * total;
        if (metric > best_progress + 0.05) {
          best_progress = metric;
          last_progress_time = wake;
        } else if (wake - last_progress_time > control_.no_progress_timeout) {
          safeStop();
          sum.outcome = RunOutcome::kNoProgress;
          mode = p3dx::status_t::MODE_FAULT;
          fault = "no progress";
          finished = true;
        }
      }
      sendStatus(wake, false);
    }

    const double compute = std::chrono::duration<double>(SteadyTime::now() - c0).count();
    stats.record(wake, deadline, compute);
    if (wake - start > options_.max_duration_s) {
      safeStop();
      sum.outcome = RunOutcome::kNoProgress;
      mode = p3dx::status_t::MODE_FAULT;
      fault = "time limit";
      break;
    }
    // Absolute deadlines; an overrun skips the missed slots (re-based, never accumulated).
    deadline += period;
    const double now = clock.now();
    if (now > deadline) {
      stats.addOverrun();
      deadline += std::ceil((now - deadline) / period) * period;
    }
  }

  const double end = clock.now();
  sum.fault = fault;
  sum.goal_reached = sum.outcome == RunOutcome::kGoalReached;
  sum.duration_s = end - start;
  sum.progress = out.progress;
  sum.final_pose_error_m = (Eigen::Vector2d(pose.x, pose.y) - w_.goal).norm();
  sum.rms_cross_track_m = ct_n > 0 ? std::sqrt(ct_sq / static_cast<double>(ct_n)) : 0.0;
  sum.max_cross_track_m = ct_max;
  if (w_.truth != nullptr) {
    const geometry::Pose2 truth = w_.truth->truePose();
    sum.final_error_m = (Eigen::Vector2d(truth.x, truth.y) - w_.goal).norm();
    sum.odometry_drift_m = geometry::distance(truth, odom_world);
    sum.estimate_rms_m = est_n > 0 ? std::sqrt(est_sq / static_cast<double>(est_n)) : 0.0;
    sum.estimate_max_m = est_max;
    sum.collisions = w_.truth->collisions();
    sum.collisions_moving = w_.truth->collisionsMoving();
    if (sum.outcome == RunOutcome::kGoalReached && sum.collisions_moving > 0) {
      sum.outcome = RunOutcome::kGoalReachedWithCollisions;
    }
    sum.min_clearance_m = w_.truth->minClearance();
  }
  sum.loop = stats.figures();
  if (w_.telemetry != nullptr) {
    sendStatus(end, true);
    sum.telemetry_dropped = w_.telemetry->dropped();
  }
  return sum;
}

}  // namespace p3dx::daemon
