#include "p3dx/daemon/service.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "p3dx/daemon/loop_stats.hpp"
#include "p3dx/daemon/run_messages.hpp"
#include "p3dx/localization/localization_runner.hpp"
#include "p3dx/mission/mission.hpp"
#include "p3dx/telemetry/log_file.hpp"
#include "p3dx/telemetry/robot_channels.hpp"
#include "p3dx/telemetry/telemetry_worker.hpp"

namespace p3dx::daemon {

// ---- LineSink ----

LineSink::LineSink(std::function<void(const std::string&)> out, std::size_t capacity)
    : out_(std::move(out)), capacity_(capacity < 1 ? 1 : capacity) {
  thread_ = std::thread([this] { run(); });
}

LineSink::~LineSink() {
  close();
}

void LineSink::push(std::string line) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (closing_ || queue_.size() >= capacity_) {
      dropped_.fetch_add(1);
      return;
    }
    line += '\n';
    queue_.push_back(std::move(line));
  }
  cv_.notify_one();
}

void LineSink::close() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (closing_ && !thread_.joinable()) return;
    closing_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void LineSink::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return closing_ || !queue_.empty(); });
    while (!queue_.empty()) {
      std::string line = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      out_(line);
      lock.lock();
    }
    if (closing_) return;
  }
}

// ---- Service ----

namespace {

using SteadyTime = std::chrono::steady_clock;

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// Default spreads of a set_pose that gives none: about what a person pointing at a map knows.
constexpr double kDefaultResetStdXy = 0.3;     // m
constexpr double kDefaultResetStdTheta = 0.2;  // rad

}  // namespace

Service::Service(const DaemonConfig& config, const ServiceWiring& wiring, const LoopOptions& loop)
    : config_(config), w_(wiring), loop_options_(loop) {
  if (w_.robot == nullptr || w_.clock == nullptr || w_.cspace == nullptr) {
    throw std::invalid_argument("Service: robot, clock and configuration space are required");
  }
}

Service::~Service() = default;

void Service::reply(const p3dx::command_t& cmd, std::int8_t result, const std::string& reason) {
  if (result == p3dx::reply_t::REJECTED) {
    rejected_.fetch_add(1);
    const std::lock_guard<std::mutex> lock(mailbox_mutex_);
    last_rejection_ = std::string(telemetry::commandName(cmd.command)) + ": " + reason;
  } else if (result == p3dx::reply_t::ACCEPTED) {
    accepted_.fetch_add(1);
  }
  if (w_.telemetry != nullptr) {
    w_.telemetry->offer(makeReply(config_.robot.name, cmd, result, reason));
  }
}

void Service::line(const std::string& text) {
  if (w_.lines != nullptr) w_.lines->push(text);
}

void Service::onCommand(const p3dx::command_t& cmd) {
  switch (cmd.command) {
    case p3dx::command_t::CMD_GOTO:
    case p3dx::command_t::CMD_MISSION: {
      std::optional<Request> replaced;
      {
        const std::lock_guard<std::mutex> lock(mailbox_mutex_);
        replaced = std::move(request_);
        request_ = Request{cmd};
      }
      if (replaced) reply(replaced->cmd, p3dx::reply_t::FAILED, "replaced by a newer goal");
      // A running mission gives way to the new goal (as a Nav2 goal preempts the last one).
      if (mission_running_.load()) cancel_.store(3);
      break;
    }
    case p3dx::command_t::CMD_CANCEL: {
      std::optional<Request> dropped;
      {
        const std::lock_guard<std::mutex> lock(mailbox_mutex_);
        dropped = std::move(request_);
        request_.reset();
      }
      if (dropped) reply(dropped->cmd, p3dx::reply_t::FAILED, "canceled before it started");
      if (!mission_running_.load() && !dropped) {
        reply(cmd, p3dx::reply_t::REJECTED, "no mission to cancel");
        return;
      }
      if (mission_running_.load()) cancel_.store(1);
      reply(cmd, p3dx::reply_t::ACCEPTED, "");
      break;
    }
    case p3dx::command_t::CMD_PAUSE:
    case p3dx::command_t::CMD_RESUME: {
      const bool pause = cmd.command == p3dx::command_t::CMD_PAUSE;
      if (!mission_running_.load()) {
        reply(cmd, p3dx::reply_t::REJECTED, "no mission running");
        return;
      }
      paused_.store(pause);
      reply(cmd, p3dx::reply_t::ACCEPTED, "");
      break;
    }
    case p3dx::command_t::CMD_SET_POSE: {
      PoseReset r;
      r.global = cmd.n == 0;
      if (r.global && w_.localization == nullptr) {
        reply(cmd, p3dx::reply_t::REJECTED,
              "global localization needs localization.mode: mcl (give a pose)");
        return;
      }
      if (!r.global) {
        r.pose = {cmd.x[0], cmd.y[0], geometry::wrapAngle(cmd.theta[0])};
        int col = 0, row = 0;
        if (!w_.cspace->grid().worldToCell({r.pose.x, r.pose.y}, col, row)) {
          reply(cmd, p3dx::reply_t::REJECTED, "the pose is outside the map");
          return;
        }
      }
      r.std_xy = cmd.std_xy > 0.0 ? cmd.std_xy : kDefaultResetStdXy;
      r.std_theta = cmd.std_theta > 0.0 ? cmd.std_theta : kDefaultResetStdTheta;
      {
        const std::lock_guard<std::mutex> lock(mailbox_mutex_);
        pose_ = r;
      }
      reply(cmd, p3dx::reply_t::ACCEPTED, "");
      break;
    }
    default:
      reply(cmd, p3dx::reply_t::REJECTED, "not a service command");
      break;
  }
}

void Service::onAnswered(const p3dx::command_t& cmd, const std::string& why) {
  reply(cmd, why.empty() ? p3dx::reply_t::ACCEPTED : p3dx::reply_t::REJECTED, why);
}

void Service::onStop(const std::string& /*reason*/) {
  {
    const std::lock_guard<std::mutex> lock(mailbox_mutex_);
    request_.reset();
  }
  if (mission_running_.load()) cancel_.store(2);
}

bool Service::paused() const {
  return paused_.load(std::memory_order_relaxed);
}

const char* Service::cancelled() const {
  switch (cancel_.load(std::memory_order_relaxed)) {
    case 1:
      return "canceled by command";
    case 2:
      return "stop requested by command";
    case 3:
      return "replaced by a newer goal";
    default:
      return nullptr;
  }
}

std::optional<PoseReset> Service::takePoseReset() {
  std::unique_lock<std::mutex> lock(mailbox_mutex_, std::try_to_lock);
  if (!lock.owns_lock() || !pose_) return std::nullopt;  // taken next cycle
  std::optional<PoseReset> r = std::move(pose_);
  pose_.reset();
  return r;
}

void Service::originMoved(const geometry::Pose2& odom_origin) {
  w_.odom_origin = odom_origin;  // loop thread only, as run()
}

void Service::annotate(p3dx::status_t& status) const {
  status.mission_id = mission_id_.load();
  status.commands_accepted = static_cast<std::int64_t>(accepted_.load());
  status.commands_rejected = static_cast<std::int64_t>(rejected_.load());
  std::unique_lock<std::mutex> lock(mailbox_mutex_, std::try_to_lock);
  if (lock.owns_lock()) status.last_rejection = last_rejection_;
}

Service::Planned Service::plan(const p3dx::command_t& cmd, const geometry::Pose2& from) const {
  Planned p;
  std::vector<Eigen::Vector2d> waypoints{{from.x, from.y}};
  for (std::size_t i = 0; i < cmd.x.size(); ++i) {
    const Eigen::Vector2d w(cmd.x[i], cmd.y[i]);
    // The robot already there: that waypoint is where it starts.
    if ((w - waypoints.back()).norm() < 0.05) continue;
    waypoints.push_back(w);
  }
  if (waypoints.size() < 2) {
    p.error = "the robot is at the goal already";
    return p;
  }
  mission::MissionResult r;
  try {
    r = mission::planMission(*w_.cspace, waypoints, config_.planner);
  } catch (const std::exception& e) {
    p.error = e.what();
    return p;
  }
  if (!r.ok) {
    p.error = r.error;
    return p;
  }
  if (r.trajectory.size() < 2) {
    p.error = "the plan has fewer than 2 samples";
    return p;
  }
  p.mission.reference = std::move(r.trajectory);
  // A goal heading: the posture regulator turns into the last sample's heading.
  const double theta = cmd.theta.empty() ? std::nan("") : cmd.theta.back();
  if (cmd.command == p3dx::command_t::CMD_GOTO && std::isfinite(theta)) {
    p.mission.reference.back().theta = geometry::wrapAngle(theta);
  }
  p.mission.waypoints = std::move(waypoints);
  p.mission.goal = p.mission.waypoints.back();
  p.mission.initial_pose = from;
  p.ok = true;
  return p;
}

RunSummary Service::runMission(const Mission& mission, const p3dx::command_t* cmd) {
  const std::int64_t id = mission_id_.fetch_add(1) + 1;
  if (w_.telemetry != nullptr) {
    w_.telemetry->offer(makePlan(mission.reference, mission.waypoints, toUtime(w_.clock->now())));
  }
  line("mission " + std::to_string(id) + ": " +
       (cmd != nullptr ? telemetry::commandName(cmd->command) : "config") + " to (" +
       fixed(mission.goal.x(), 2) + ", " + fixed(mission.goal.y(), 2) + "), " +
       fixed(mission.reference.back().s, 1) + " m planned");
  LoopWiring lw;
  lw.robot = w_.robot;
  lw.clock = w_.clock;
  lw.reference = &mission.reference;
  lw.goal = mission.goal;
  lw.initial_pose = w_.odom_origin;
  lw.localization = w_.localization;
  lw.telemetry = w_.telemetry;
  lw.truth = w_.truth;
  const std::unique_ptr<AvoidanceStep> avoidance =
      w_.make_avoidance ? w_.make_avoidance(mission) : nullptr;
  lw.avoidance = avoidance.get();
  lw.stop = w_.stop;
  lw.requests = this;
  lw.annotate_status = w_.annotate_status;
  paused_.store(false);
  cancel_.store(0);
  mission_running_.store(true);
  RunSummary s;
  {
    ControlLoop loop(lw, config_.control, config_.sonar, loop_options_);
    s = loop.run();
  }
  mission_running_.store(false);
  paused_.store(false);
  cancel_.store(0);
  const bool ok = s.outcome == RunOutcome::kGoalReached;
  std::string how = outcomeName(s.outcome);
  if (!s.fault.empty()) how += ": " + s.fault;
  if (cmd != nullptr) {
    reply(*cmd, ok ? p3dx::reply_t::DONE : p3dx::reply_t::FAILED, how);
  }
  line("mission " + std::to_string(id) + ": " + how + " after " + fixed(s.duration_s, 1) + " s, " +
       fixed(s.distance_m, 1) + " m, goal error " + fixed(s.final_pose_error_m, 2) + " m");
  if (w_.on_summary) w_.on_summary(s);
  return s;
}

ServiceResult Service::run(const Mission* first) {
  ServiceResult result;
  result.last.outcome = RunOutcome::kStopped;
  result.last.fault = "no mission";
  auto stopRequested = [this] { return w_.stop != nullptr && w_.stop->load(); };
  auto account = [&result](const RunSummary& s) {
    ++result.missions;
    if (s.outcome == RunOutcome::kGoalReached) ++result.succeeded;
    result.last = s;
  };
  if (first != nullptr && !stopRequested()) account(runMission(*first, nullptr));

  robot::Clock& clock = *w_.clock;
  const double period = 1.0 / loop_options_.rate_hz;
  LoopStats stats(period);
  double deadline = clock.now();
  StatusSchedule status(deadline, loop_options_.status_period_s);
  StatusSchedule sim_truth(deadline, loop_options_.sim_truth_period_s);
  std::future<Planned> planning;
  std::optional<p3dx::command_t> planning_cmd;
  std::optional<Mission> next;
  std::optional<p3dx::command_t> next_cmd;
  robot::RobotState state;
  geometry::Pose2 pose = w_.odom_origin;
  double last_ok = deadline;
  const char* fault = "";
  line(std::string("idle: waiting for goals on ") + telemetry::commandChannel(config_.robot.name));

  while (!stopRequested()) {
    if (next) {
      const Mission m = std::move(*next);
      const p3dx::command_t c = std::move(*next_cmd);
      next.reset();
      next_cmd.reset();
      account(runMission(m, &c));
      deadline = clock.now();
      line("idle");
      continue;
    }
    clock.sleepUntil(deadline);
    const double wake = clock.now();
    const SteadyTime::time_point c0 = SteadyTime::now();
    // Hold still: zero velocities also feed the ARCOS watchdog.
    w_.robot->write(robot::VelocityCommand{});
    const robot::Status read = w_.robot->read(state);
    std::int8_t mode = planning.valid() ? p3dx::status_t::MODE_PLANNING : p3dx::status_t::MODE_IDLE;
    if (read != robot::Status::kOk) {
      fault = "link lost";
      if (wake - last_ok > loop_options_.link_timeout_s) mode = p3dx::status_t::MODE_FAULT;
    } else {
      last_ok = wake;
      fault = "";
      // set_pose between missions.
      if (std::optional<PoseReset> r = takePoseReset()) {
        applyPoseReset(*r, w_.localization, state.odom, w_.odom_origin);
      }
      const geometry::Pose2 odom_world = geometry::compose(w_.odom_origin, state.odom);
      localization::LocalizationSnapshot snapshot;
      if (w_.localization != nullptr) {
        w_.localization->push({state.odom, state.sonar, state.stamp_s});
        snapshot = w_.localization->latest();
        pose = w_.localization->worldPose(state.odom);
      } else {
        pose = odom_world;
      }
      if (w_.telemetry != nullptr) {
        control::TrackOutput out;
        out.ref = {};
        out.ref.x = pose.x;
        out.ref.y = pose.y;
        out.ref.theta = pose.theta;
        geometry::Pose2 truth;
        if (w_.truth != nullptr) truth = w_.truth->truePose();
        w_.telemetry->offer(makeState(wake, state, odom_world, pose,
                                      w_.truth != nullptr ? &truth : nullptr,
                                      w_.localization != nullptr ? &snapshot : nullptr, out, 1.0));
        w_.telemetry->offer(makeSonar(wake, state, out));
        offerSimTruth(*w_.telemetry, w_.truth, wake, sim_truth);
      }
      // A plan finished: go, or say why not.
      if (planning.valid() &&
          planning.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
        Planned p = planning.get();
        if (p.ok) {
          reply(*planning_cmd, p3dx::reply_t::ACCEPTED, "");
          next = std::move(p.mission);
          next_cmd = std::move(planning_cmd);
        } else {
          reply(*planning_cmd, p3dx::reply_t::REJECTED, p.error);
          line(std::string(telemetry::commandName(planning_cmd->command)) +
               " rejected: " + p.error);
        }
        planning_cmd.reset();
      }
      // A goal waiting: plan it from here, off this thread.
      if (!planning.valid() && !next) {
        std::optional<Request> req;
        {
          std::unique_lock<std::mutex> lock(mailbox_mutex_, std::try_to_lock);
          if (lock.owns_lock() && request_) {
            req = std::move(request_);
            request_.reset();
          }
        }
        if (req) {
          planning_cmd = req->cmd;
          const geometry::Pose2 from = pose;
          planning = std::async(std::launch::async,
                                [this, cmd = req->cmd, from] { return plan(cmd, from); });
          mode = p3dx::status_t::MODE_PLANNING;
        }
      }
    }
    if (w_.telemetry != nullptr && status.due(wake, mode)) {
      const StatusFields fields{mode, fault, 0.0, w_.telemetry->dropped(), w_.telemetry->errors()};
      p3dx::status_t st = makeStatus(wake, fields, stats.figures());
      annotate(st);
      if (w_.annotate_status) w_.annotate_status(st);
      w_.telemetry->offer(std::move(st));
      status.sent(wake, mode);
    }
    stats.record(wake, deadline, std::chrono::duration<double>(SteadyTime::now() - c0).count());
    deadline = stats.nextDeadline(deadline, clock.now());
  }
  w_.robot->write(robot::VelocityCommand{});
  if (planning.valid()) planning.wait();  // bounded: one plan
  return result;
}

}  // namespace p3dx::daemon
