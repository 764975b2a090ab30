#include "p3dx/daemon/daemon.hpp"

#include <cmath>

#include "p3dx/daemon/run_messages.hpp"
#include "p3dx/map/config_space.hpp"
#include "p3dx/mission/mission.hpp"
#include "p3dx/mission/waypoints.hpp"
#include "wiring.hpp"

namespace p3dx::daemon {

std::uint64_t filterSeed(unsigned localization_seed, std::uint64_t sim_seed) {
  return static_cast<std::uint64_t>(localization_seed) * kFilterSeedStride + sim_seed;
}

namespace {

// The mission; a planned one on `grid` when given, else on the configuration's map.
Mission prepare(const DaemonConfig& config, const map::OccupancyGrid* grid) {
  Mission m;
  if (!config.waypoints.empty()) {
    try {
      m.waypoints = mission::readWaypoints(config.waypoints);
    } catch (const std::exception& e) {
      throw DaemonError(std::string("waypoints: ") + e.what());
    }
    const map::ConfigSpace cspace(grid != nullptr ? *grid : wiring::loadMap(config), config.cspace);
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

}  // namespace

Mission prepareMission(const DaemonConfig& config) {
  return prepare(config, nullptr);
}

Mission prepareMission(const DaemonConfig& config, const map::OccupancyGrid& grid) {
  return prepare(config, &grid);
}

RunSummary runDaemon(const DaemonConfig& config, const RunOptions& options) {
  const bool simulated = config.driver == DriverKind::kSim;
  if (options.fast && !simulated) throw DaemonError("--fast: simulated time needs driver: sim");
  const bool manual = simulated && (options.fast || !config.sim.realtime);  // simulated time
  const map::OccupancyGrid grid = wiring::loadMap(config);
  const Mission mission = prepareMission(config, grid);
  const std::unique_ptr<robot::Clock> clock = wiring::makeClock(manual);
  const wiring::RobotParts robot =
      wiring::makeRobot(config, grid, mission.initial_pose, *clock, options.stop);
  const auto loc = wiring::makeLocalization(config, grid, mission.initial_pose, manual);
  const std::unique_ptr<AvoidanceStep> avoidance =
      wiring::makeAvoidance(config, grid, mission, manual);
  const wiring::Telemetry telemetry = wiring::makeTelemetry(config, options);
  // The plan as published at start; its stamp is renewed in real time only (a ManualClock
  // belongs to the loop thread, so in fast mode a re-offered plan keeps the start stamp).
  const std::int64_t start_utime = toUtime(clock->now());
  auto offerPlan = [&telemetry, &mission, &clock, manual, start_utime] {
    if (!telemetry.worker) return;
    const std::int64_t utime = manual ? start_utime : toUtime(clock->now());
    telemetry.worker->offer(makePlan(mission.reference, mission.waypoints, utime));
  };
  offerPlan();

  std::atomic<bool> command_stop{false};
  const wiring::CommandChannel commands = wiring::openCommandChannel(config, options);
  LoopWiring w;
  w.robot = robot.robot.get();
  w.clock = clock.get();
  w.reference = &mission.reference;
  w.goal = mission.goal;
  w.initial_pose = mission.initial_pose;
  w.localization = loc.get();
  w.telemetry = telemetry.worker.get();
  w.truth = robot.truth.get();
  w.avoidance = avoidance.get();
  w.stop = options.stop;
  w.command_stop = commands.lcm != nullptr ? &command_stop : nullptr;
  ControlLoop loop(w, config.control, config.sonar, wiring::loopOptions(config.control));
  std::unique_ptr<CommandListener> listener;
  if (commands.lcm != nullptr) {
    listener = wiring::startCommandListener(
        commands, {offerPlan, [&command_stop](const std::string&) { command_stop.store(true); }});
  }

  // The control loop on its own thread: it owns the robot until it returns.
  RunSummary summary =
      wiring::runOnControlThread(loop, manual ? 0 : config.control.realtime_priority);
  robot.robot->deactivate();
  if (loc) loc->stop();
  if (listener) {
    // Publish everything first, so a command sent in reaction to the last messages is still
    // handled (stop() handles what LCM already received), then end the listener.
    if (telemetry.worker) telemetry.worker->flush(2.0);
    listener->stop();
    if (command_stop.load() && summary.outcome == RunOutcome::kStopped &&
        summary.fault == "stop requested by command") {
      const std::string reason = listener->lastStopReason();
      if (!reason.empty()) summary.fault += ": " + reason;
    }
  }
  if (telemetry.worker) {
    telemetry.worker->flush(2.0);
    telemetry.worker->stop();
    summary.telemetry_dropped = telemetry.worker->dropped();
  }
  if (telemetry.record != nullptr && !telemetry.record->close()) {
    summary.record_error = telemetry.record->error();
  }
  return summary;
}

}  // namespace p3dx::daemon
