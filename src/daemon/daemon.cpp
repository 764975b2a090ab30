#include "p3dx/daemon/daemon.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <thread>

#include <lcm/lcm-cpp.hpp>

#include "p3dx/arcos/arcos_robot.hpp"
#include "p3dx/daemon/command_listener.hpp"
#include "p3dx/daemon/control_loop.hpp"
#include "p3dx/localization/localization_runner.hpp"
#include "p3dx/localization/particle_filter.hpp"
#include "p3dx/map/config_space.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/mission/mission.hpp"
#include "p3dx/mission/waypoints.hpp"
#include "p3dx/robot/clock.hpp"
#include "p3dx/sim/simulator.hpp"
#include "p3dx/telemetry/fanout_publisher.hpp"
#include "p3dx/telemetry/lcm_publisher.hpp"
#include "p3dx/telemetry/log_file.hpp"
#include "p3dx/telemetry/telemetry_worker.hpp"

namespace p3dx::daemon {

namespace {

// The simulator's truth, seen through the loop's GroundTruth interface.
class SimGroundTruth final : public GroundTruth {
 public:
  explicit SimGroundTruth(const sim::Simulator& sim) : sim_(sim) {}
  geometry::Pose2 truePose() const override { return sim_.truePose(); }
  std::uint64_t collisions() const override {
    return static_cast<std::uint64_t>(sim_.collisions());
  }
  std::uint64_t collisionsMoving() const override {
    return static_cast<std::uint64_t>(sim_.collisionsMoving());
  }
  double minClearance() const override { return sim_.minClearance(); }

 private:
  const sim::Simulator& sim_;
};

// Forwards to a publisher the caller owns (a test's MemoryPublisher) inside a FanoutPublisher.
class BorrowedPublisher final : public telemetry::Publisher {
 public:
  explicit BorrowedPublisher(telemetry::Publisher& target) : target_(target) {}
  bool publish(const std::string& channel, const void* data, std::size_t size) override {
    return target_.publish(channel, data, size);
  }

 private:
  telemetry::Publisher& target_;
};

p3dx::plan_t makePlan(const Mission& m, std::int64_t utime) {
  p3dx::plan_t plan;
  plan.utime = utime;
  plan.n = static_cast<std::int32_t>(m.reference.size());
  for (const auto& s : m.reference) {
    plan.t.push_back(s.t);
    plan.x.push_back(s.x);
    plan.y.push_back(s.y);
    plan.theta.push_back(s.theta);
    plan.v.push_back(s.v);
    plan.omega.push_back(s.omega);
    plan.s.push_back(s.s);
  }
  plan.n_waypoints = static_cast<std::int32_t>(m.waypoints.size());
  for (const auto& w : m.waypoints) {
    plan.waypoint_x.push_back(w.x());
    plan.waypoint_y.push_back(w.y());
  }
  return plan;
}

}  // namespace

Mission prepareMission(const DaemonConfig& config) {
  Mission m;
  if (!config.waypoints.empty()) {
    try {
      m.waypoints = mission::readWaypoints(config.waypoints);
    } catch (const std::exception& e) {
      throw DaemonError(std::string("waypoints: ") + e.what());
    }
    map::OccupancyGrid grid;
    try {
      grid = map::loadMap(config.map);
    } catch (const std::exception& e) {
      throw DaemonError(std::string("map: ") + e.what());
    }
    const map::ConfigSpace cspace(std::move(grid), config.cspace);
    mission::MissionResult plan;
    try {
      plan = mission::planMission(cspace, m.waypoints, config.planner);
    } catch (const std::exception& e) {
      throw DaemonError(std::string("planner: ") + e.what());
    }
    if (!plan.ok) throw DaemonError("planner: " + plan.error);
    m.reference = std::move(plan.trajectory);
    m.goal = m.waypoints.back();
    m.initial_pose = mission::startPose(m.waypoints);
  } else {
    try {
      m.reference = trajectory::readCsv(config.trajectory);
    } catch (const std::exception& e) {
      throw DaemonError(std::string("trajectory: ") + e.what());
    }
    const trajectory::Sample& last = m.reference.back();
    m.goal = {last.x, last.y};
    m.initial_pose = {m.reference.front().x, m.reference.front().y, m.reference.front().theta};
  }
  if (m.reference.size() < 2) throw DaemonError("planner: the reference has fewer than 2 samples");
  if (config.initial_pose) m.initial_pose = *config.initial_pose;
  return m;
}

RunSummary runDaemon(const DaemonConfig& config, const RunOptions& options) {
  const bool simulated = config.driver == DriverKind::kSim;
  if (options.fast && !simulated) {
    throw DaemonError("--fast: simulated time needs driver: sim");
  }
  const Mission mission = prepareMission(config);

  // The clock: simulated time in fast mode, CLOCK_MONOTONIC otherwise.
  const bool manual = simulated && (options.fast || !config.sim.realtime);
  std::unique_ptr<robot::Clock> clock;
  if (manual) {
    clock = std::make_unique<robot::ManualClock>();
  } else {
    clock = std::make_unique<robot::SteadyClock>();
  }

  // The robot.
  map::OccupancyGrid grid;
  try {
    grid = map::loadMap(config.map);
  } catch (const std::exception& e) {
    throw DaemonError(std::string("map: ") + e.what());
  }
  std::unique_ptr<robot::RobotInterface> robot;
  sim::Simulator* simulator = nullptr;
  if (simulated) {
    sim::SimParams sp = config.sim.params;
    const geometry::Pose2& o = config.sim.initial_pose_offset;
    sp.initial_pose = {mission.initial_pose.x + o.x, mission.initial_pose.y + o.y,
                       geometry::wrapAngle(mission.initial_pose.theta + o.theta)};
    try {
      auto s = std::make_unique<sim::Simulator>(grid, sp, *clock);
      simulator = s.get();
      robot = std::move(s);
    } catch (const std::exception& e) {
      throw DaemonError(std::string("sim: ") + e.what());
    }
  } else {
    arcos::DriverParams dp;
    dp.link =
        config.driver == DriverKind::kSerial ? arcos::LinkKind::kSerial : arcos::LinkKind::kTcp;
    dp.serial_port = config.serial.port;
    dp.serial_baud = config.serial.baud;
    dp.tcp_host = config.tcp.host;
    dp.tcp_port = config.tcp.port;
    dp.max_v = config.control.limits.v_max;
    dp.max_omega = config.control.limits.omega_max;
    dp.command_timeout_s = std::max(0.2, 3.0 / config.control.rate_hz);  // the loop's heartbeat
    dp.stop_request = options.stop;  // SIGTERM during the handshake ends it at once
    try {
      robot = std::make_unique<arcos::ArcosRobot>(dp, *clock);
    } catch (const std::exception& e) {
      throw DaemonError(std::string("driver: ") + e.what());
    }
  }
  if (robot->configure() != robot::Status::kOk) {
    throw DaemonError("robot " + robot->name() + ": configure failed: " + robot->lastError());
  }
  if (robot->activate() != robot::Status::kOk) {
    throw DaemonError("robot " + robot->name() + ": activate failed: " + robot->lastError());
  }

  // Localization: MCL against the map, inline when fast, on its own thread in real time.
  std::unique_ptr<localization::LocalizationRunner> loc;
  if (config.localization.mode == LocalizationMode::kMcl) {
    const std::uint64_t seed =
        static_cast<std::uint64_t>(config.localization.seed) * 1000003ull + config.sim.params.seed;
    auto filter = std::make_unique<localization::ParticleFilter>(grid, config.localization.mcl,
                                                                 mission.initial_pose, seed);
    const auto mode = manual || !config.localization.threaded ? localization::RunMode::kSynchronous
                                                              : localization::RunMode::kThreaded;
    loc = std::make_unique<localization::LocalizationRunner>(std::move(filter), mode);
    loc->start();
  }

  // Telemetry: LCM (or the caller's publisher) and the --record log, behind one worker.
  auto fanout = std::make_unique<telemetry::FanoutPublisher>();
  telemetry::LogPublisher* record = nullptr;  // owned by fanout
  try {
    if (options.publisher != nullptr) {
      fanout->add(std::make_unique<BorrowedPublisher>(*options.publisher));
    } else if (config.telemetry.enabled) {
      fanout->add(std::make_unique<telemetry::LcmPublisher>(config.telemetry.lcm_url));
    }
    if (!options.record_path.empty()) {
      auto log = std::make_unique<telemetry::LogPublisher>(options.record_path);
      record = log.get();
      fanout->add(std::move(log));
    }
  } catch (const std::exception& e) {
    throw DaemonError(std::string("telemetry: ") + e.what());
  }
  std::unique_ptr<telemetry::TelemetryWorker> worker;
  if (fanout->size() > 0) {
    telemetry::TelemetryWorkerOptions wo;
    wo.capacity = static_cast<std::size_t>(config.telemetry.queue_size);
    worker = std::make_unique<telemetry::TelemetryWorker>(*fanout, wo);
    worker->offer(makePlan(mission, static_cast<std::int64_t>(std::llround(clock->now() * 1e6))));
  }

  std::optional<SimGroundTruth> truth_adapter;
  if (simulator != nullptr) truth_adapter.emplace(*simulator);
  LoopWiring wiring;
  wiring.robot = robot.get();
  wiring.clock = clock.get();
  wiring.reference = &mission.reference;
  wiring.goal = mission.goal;
  wiring.initial_pose = mission.initial_pose;
  wiring.localization = loc.get();
  wiring.telemetry = worker.get();
  wiring.truth = truth_adapter ? &*truth_adapter : nullptr;
  wiring.stop = options.stop;
  LoopOptions lo;
  lo.link_timeout_s = config.control.link_timeout;
  // Commands (P3DX_COMMAND) on the telemetry's LCM URL; with a caller's publisher only on the
  // caller's LCM instance (tests: memq://), never on the configured URL.
  std::atomic<bool> command_stop{false};
  std::unique_ptr<lcm::LCM> own_command_lcm;
  lcm::LCM* command_lcm = nullptr;
  if (config.telemetry.enabled) {
    command_lcm = options.command_lcm;
    if (command_lcm == nullptr && options.publisher == nullptr) {
      own_command_lcm = std::make_unique<lcm::LCM>(config.telemetry.lcm_url);
      if (!own_command_lcm->good()) {
        throw DaemonError("telemetry: cannot open '" + config.telemetry.lcm_url +
                          "' for P3DX_COMMAND");
      }
      command_lcm = own_command_lcm.get();
    }
  }
  wiring.command_stop = command_lcm != nullptr ? &command_stop : nullptr;
  ControlLoop loop(wiring, config.control, config.sonar, lo);
  std::unique_ptr<CommandListener> listener;
  if (command_lcm != nullptr) {
    CommandHandlers handlers;
    // The plan as published at start; its stamp is renewed in real time only (a ManualClock
    // belongs to the loop thread, so in fast mode the re-offered plan keeps the start stamp).
    const std::int64_t start_utime = static_cast<std::int64_t>(std::llround(clock->now() * 1e6));
    handlers.publish_plan = [&worker, &mission, &clock, manual, start_utime] {
      if (!worker) return;
      std::int64_t utime = start_utime;
      if (!manual) utime = static_cast<std::int64_t>(std::llround(clock->now() * 1e6));
      worker->offer(makePlan(mission, utime));
    };
    handlers.stop = [&command_stop](const std::string&) { command_stop.store(true); };
    try {
      CommandListenerOptions listener_options;
      if (own_command_lcm) listener_options.lcm_url = config.telemetry.lcm_url;
      listener =
          std::make_unique<CommandListener>(*command_lcm, std::move(handlers), listener_options);
    } catch (const std::exception& e) {
      throw DaemonError(std::string("telemetry: ") + e.what());
    }
    // Commands already waiting (a memq:// sender, a late subscriber's backlog) are handled
    // here, before the loop starts, so a CMD_STOP sent before the run stops it at once.
    listener->handlePending();
    listener->start();
  }

  // The control loop on its own thread: it owns the robot until it returns.
  RunSummary summary;
  const int priority = manual ? 0 : config.control.realtime_priority;
  bool rt = false;
  std::thread control_thread([&loop, &summary, priority, &rt] {
    if (priority > 0) {
      // Best effort: EPERM without CAP_SYS_NICE; the loop then runs on the normal scheduler.
      sched_param sp{};
      sp.sched_priority = priority;
      rt = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
    }
    summary = loop.run();
  });
  control_thread.join();
  summary.realtime_scheduling = rt;

  robot->deactivate();
  if (loc) loc->stop();
  if (listener) {
    // Publish everything first, so a command sent in reaction to the last messages is still
    // handled (stop() handles what LCM already received), then end the listener.
    if (worker) worker->flush(2.0);
    listener->stop();
    if (command_stop.load() && summary.outcome == RunOutcome::kStopped &&
        summary.fault == "stop requested by command") {
      const std::string reason = listener->lastStopReason();
      if (!reason.empty()) summary.fault += ": " + reason;
    }
  }
  if (worker) {
    worker->flush(2.0);
    worker->stop();
    summary.telemetry_dropped = worker->dropped();
  }
  if (record != nullptr && !record->close()) summary.record_error = record->error();
  return summary;
}

}  // namespace p3dx::daemon
