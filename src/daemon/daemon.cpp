#include "p3dx/daemon/daemon.hpp"

#include <sys/resource.h>
#include <time.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <sstream>

#include "p3dx/arcos/arcos_robot.hpp"
#include "p3dx/daemon/progress_lines.hpp"
#include "p3dx/daemon/run_messages.hpp"
#include "p3dx/daemon/service.hpp"
#include "p3dx/map/config_space.hpp"
#include "p3dx/mission/mission.hpp"
#include "p3dx/mission/waypoints.hpp"
#include "p3dx/planning/waypoint_check.hpp"
#include "p3dx/telemetry/robot_channels.hpp"
#include "wiring.hpp"

namespace p3dx::daemon {

std::uint64_t filterSeed(unsigned localization_seed, std::uint64_t sim_seed) {
  return static_cast<std::uint64_t>(localization_seed) * kFilterSeedStride + sim_seed;
}

namespace {

// A start pose the robot does not fit at (outside the map, in a wall) is refused: driving
// from there would only collide.
void checkStartPose(const map::ConfigSpace& cspace, const geometry::Pose2& pose) {
  const std::string problem =
      planning::footprintProblem(cspace, {pose.x, pose.y}, "the initial pose");
  if (!problem.empty()) throw DaemonError(problem + "; refusing to start there");
}

// The mission; a planned one on `grid` when given, else on the configuration's map.
Mission prepare(const DaemonConfig& config, const map::OccupancyGrid* grid,
                const std::atomic<bool>* stop) {
  Mission m;
  const map::ConfigSpace cspace(grid != nullptr ? *grid : wiring::loadMap(config), config.cspace);
  if (!config.waypoints.empty()) {
    try {
      m.waypoints = mission::readWaypoints(config.waypoints);
    } catch (const std::exception& e) {
      throw DaemonError(std::string("waypoints: ") + e.what());
    }
    mission::MissionResult plan;
    try {
      plan = mission::planMission(cspace, m.waypoints, config.planner, stop);
    } catch (const std::exception& e) {
      throw DaemonError(std::string("planner: ") + e.what());
    }
    if (plan.cancelled) throw PlanningStopped();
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
    // A CSV was planned elsewhere, or by hand: the clearance check planMission makes of its
    // own samples, before the robot moves.
    const std::string problem = mission::referenceProblem(cspace, m.reference);
    if (!problem.empty()) {
      throw DaemonError("trajectory: " + config.trajectory + ": " + problem +
                        "; refusing to drive it");
    }
    const trajectory::Sample& last = m.reference.back();
    m.goal = {last.x, last.y};
    m.initial_pose = {m.reference.front().x, m.reference.front().y, m.reference.front().theta};
  }
  if (m.reference.size() < 2) throw DaemonError("planner: the reference has fewer than 2 samples");
  if (config.initial_pose) m.initial_pose = *config.initial_pose;
  checkStartPose(cspace, m.initial_pose);
  return m;
}

}  // namespace

Mission prepareMission(const DaemonConfig& config) {
  return prepare(config, nullptr, nullptr);
}

Mission prepareMission(const DaemonConfig& config, const map::OccupancyGrid& grid,
                       const std::atomic<bool>* stop) {
  return prepare(config, &grid, stop);
}

std::string checkConfig(const DaemonConfig& config) {
  const map::OccupancyGrid grid = wiring::loadMap(config);
  std::ostringstream o;
  o << "map: " << config.map << " (" << grid.width() << " x " << grid.height() << " cells, "
    << grid.resolution() << " m/cell)\n";
  o << "robot: " << config.robot.name << ", driver "
    << (config.driver == DriverKind::kSim      ? "sim"
        : config.driver == DriverKind::kSerial ? "serial"
                                               : "tcp")
    << ", " << config.commands.keys.size() << " command keys\n";
  if (config.hasMission()) {
    const Mission m = prepareMission(config, grid);
    o << "mission: " << m.reference.size() << " samples, " << m.reference.back().s << " m, "
      << m.reference.back().t << " s\n";
  } else {
    checkStartPose(map::ConfigSpace(grid, config.cspace), *config.initial_pose);
    o << "mission: none (serves goals from " << config.initial_pose->x << ", "
      << config.initial_pose->y << ")\n";
  }
  o << "ok\n";
  return o.str();
}

namespace {

// The summary log: one JSON line per mission, appended (and flushed) on the sink's thread.
std::unique_ptr<LineSink> openSummaryLog(const std::string& path) {
  if (path.empty()) return nullptr;
  std::FILE* f = std::fopen(path.c_str(), "a");
  if (f == nullptr) {
    throw DaemonError("service.summary_log: " + path + ": " + std::strerror(errno));
  }
  std::shared_ptr<std::FILE> file(f, [](std::FILE* p) { std::fclose(p); });
  return std::make_unique<LineSink>([file](const std::string& line) {
    std::fwrite(line.data(), 1, line.size(), file.get());
    std::fflush(file.get());
  });
}

}  // namespace

RunSummary runDaemon(const DaemonConfig& config, const RunOptions& options) {
  const bool simulated = config.driver == DriverKind::kSim;
  if (options.fast && !simulated) throw DaemonError("--fast: simulated time needs driver: sim");
  const bool serve = options.serve || !config.hasMission();
  const bool manual = simulated && (options.fast || !config.sim.realtime);  // simulated time
  if (serve && manual) {
    // Simulated time runs as fast as the CPU goes: an idle service would spin, and commands
    // come in real time.
    throw DaemonError(
        "a service waits for goals in real time: no --fast, and sim.realtime: true "
        "(run a configured mission with --once for simulated time)");
  }
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t_start = Clock::now();
  Clock::time_point t_stage = t_start;
  auto lap = [&t_stage] {
    const Clock::time_point t = Clock::now();
    const double s = std::chrono::duration<double>(t - t_stage).count();
    t_stage = t;
    return s;
  };
  StartupTimes startup;
  auto threadCpu = [] {
    timespec ts{};
    ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  auto faults = [] {
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    return static_cast<long>(u.ru_minflt);
  };
  const long faults_start = faults();
  long faults_stage = faults_start;
  auto faultsLap = [&faults, &faults_stage] {
    const long f = faults();
    const long n = f - faults_stage;
    faults_stage = f;
    return n;
  };
  const double cpu_start = threadCpu();
  const map::OccupancyGrid grid = wiring::loadMap(config);
  startup.map_s = lap();
  startup.map_faults = faultsLap();
  std::optional<Mission> mission;
  if (config.hasMission()) {
    try {
      mission = prepareMission(config, grid, options.stop);
    } catch (const PlanningStopped& e) {
      // A signal while planning (an OMPL search may be given minutes): nothing has moved yet.
      RunSummary stopped;
      stopped.outcome = RunOutcome::kStopped;
      stopped.fault = e.what();
      return stopped;
    }
  }
  startup.plan_s = lap();
  startup.plan_faults = faultsLap();
  const geometry::Pose2 start = mission ? mission->initial_pose : *config.initial_pose;
  std::unique_ptr<map::ConfigSpace> cspace;
  if (serve) {
    cspace = std::make_unique<map::ConfigSpace>(grid, config.cspace);
    if (!mission) checkStartPose(*cspace, start);
  }
  const std::unique_ptr<robot::Clock> clock =
      wiring::makeClock(manual, 1e-6 * config.control.wake_spin_us);
  const wiring::RobotParts robot = wiring::makeRobot(config, grid, start, *clock, options.stop);
  startup.world_s = lap();
  startup.world_faults = faultsLap();
  const auto loc = wiring::makeLocalization(config, grid, start, manual);
  startup.localization_s = lap();
  startup.localization_faults = faultsLap();
  // Per mission: its plan is what detours rejoin and replans continue.
  const std::unique_ptr<AvoidanceStep> avoidance =
      mission ? wiring::makeAvoidance(config, grid, *mission, manual) : nullptr;
  // Serving, a person (or journald) sees progress lines while a mission is tracked.
  std::unique_ptr<telemetry::Publisher> progress;
  if (serve && options.lines != nullptr && config.service.progress_period_s > 0.0) {
    progress = std::make_unique<ProgressLines>(telemetry::robotChannels(config.robot.name),
                                               config.service.progress_period_s, *options.lines);
  }
  // utime is the Unix time (LCM's convention): the wall clock at the start plus the loop
  // clock's time since, so that it never jumps within a run (docs/telemetry.md, "Time").
  const std::int64_t utime_offset_us = telemetry::wallClockUs() - toUtime(clock->now());
  const wiring::Telemetry telemetry =
      wiring::makeTelemetry(config, options, utime_offset_us, std::move(progress));
  // The belief for viewers, from the filter's thread (the loop never builds it).
  const wiring::ParticleFeed particles(loc.get(), telemetry.worker.get(),
                                       config.localization.cloud_period_s);
  // The plan as published at start; its stamp is renewed in real time only (a ManualClock
  // belongs to the loop thread, so in fast mode a re-offered plan keeps the start stamp).
  const std::int64_t start_utime = toUtime(clock->now());
  auto offerPlan = [&telemetry, &mission, &clock, manual, start_utime] {
    if (!telemetry.worker || !mission) return;
    const std::int64_t utime = manual ? start_utime : toUtime(clock->now());
    telemetry.worker->offer(makePlan(mission->reference, mission->waypoints, utime));
  };
  auto answer = [&telemetry, &config](const p3dx::command_t& cmd, const std::string& why) {
    if (!telemetry.worker) return;
    telemetry.worker->offer(
        makeReply(config.robot.name, cmd,
                  why.empty() ? p3dx::reply_t::ACCEPTED : p3dx::reply_t::REJECTED, why));
  };
  if (!serve) offerPlan();

  std::atomic<bool> command_stop{false};
  const wiring::CommandChannel commands = wiring::openCommandChannel(config, options);
  std::unique_ptr<Service> service;
  std::unique_ptr<LineSink> summary_log;
  std::unique_ptr<ControlLoop> loop;
  // Started below, after the loop it may stop; the loop thread starts after both.
  std::unique_ptr<CommandListener> listener;
  // What the loop cannot see: the link's receiver and the listener's malformed datagrams.
  arcos::ArcosRobot* const arcos = robot.arcos;
  auto annotate_status = [arcos, &listener](p3dx::status_t& status) {
    if (listener)
      status.commands_malformed = static_cast<std::int64_t>(listener->stats().malformed);
    if (arcos != nullptr) {
      const arcos::LinkStats l = arcos->linkStats();  // a copy under the driver's short lock
      status.link_checksum_errors = static_cast<std::int64_t>(l.checksum_failures);
      status.link_resyncs = static_cast<std::int64_t>(l.resyncs);
      status.link_bytes_skipped = static_cast<std::int64_t>(l.bytes_skipped);
      status.link_losses = static_cast<std::int64_t>(l.link_losses);
    }
  };
  if (serve) {
    summary_log = openSummaryLog(config.service.summary_log);
    ServiceWiring sw;
    sw.robot = robot.robot.get();
    sw.clock = clock.get();
    sw.localization = loc.get();
    sw.telemetry = telemetry.worker.get();
    sw.truth = robot.truth.get();
    sw.stop = options.stop;
    sw.cspace = cspace.get();
    sw.make_avoidance = [&config, &grid, manual](const Mission& m) {
      return wiring::makeAvoidance(config, grid, m, manual);
    };
    sw.odom_origin = start;
    sw.lines = options.lines;
    sw.annotate_status = annotate_status;
    if (summary_log) {
      LineSink* sink = summary_log.get();
      sw.on_summary = [sink](const RunSummary& s) {
        std::string json = toJson(s);
        while (!json.empty() && (json.back() == '\n' || json.back() == ' ')) json.pop_back();
        // One line: the pretty-printed summary's newlines folded.
        for (char& c : json) {
          if (c == '\n') c = ' ';
        }
        sink->push(std::move(json));
      };
    }
    service = std::make_unique<Service>(config, sw,
                                        wiring::loopOptions(config.control, config.localization));
  } else {
    LoopWiring w;
    w.robot = robot.robot.get();
    w.clock = clock.get();
    w.reference = &mission->reference;
    w.goal = mission->goal;
    w.initial_pose = mission->initial_pose;
    w.localization = loc.get();
    w.telemetry = telemetry.worker.get();
    w.truth = robot.truth.get();
    w.avoidance = avoidance.get();
    w.stop = options.stop;
    w.command_stop = commands.lcm != nullptr ? &command_stop : nullptr;
    w.annotate_status = annotate_status;
    loop = std::make_unique<ControlLoop>(w, config.control, config.sonar,
                                         wiring::loopOptions(config.control, config.localization));
  }
  if (commands.lcm != nullptr) {
    CommandHandlers h;
    h.publish_plan = offerPlan;
    h.answered = answer;
    if (service) {
      Service* sv = service.get();
      h.stop = [sv](const std::string& reason) { sv->onStop(reason); };
      h.command = [sv](const p3dx::command_t& cmd) { sv->onCommand(cmd); };
      h.answered = [sv](const p3dx::command_t& cmd, const std::string& why) {
        sv->onAnswered(cmd, why);
      };
    } else {
      h.stop = [&command_stop](const std::string&) { command_stop.store(true); };
    }
    listener = wiring::startCommandListener(config, commands, std::move(h));
  }

  startup.rest_s = lap();
  startup.rest_faults = faultsLap();
  startup.faults = faults_stage - faults_start;
  startup.total_s = std::chrono::duration<double>(t_stage - t_start).count();
  startup.total_cpu_s = threadCpu() - cpu_start;
  if (options.startup != nullptr) *options.startup = startup;

  // The control loop (or the service) on its own thread: it owns the robot until it returns.
  RunSummary summary;
  ServiceResult served;
  // In real time only: simulated time has no deadlines to keep.
  wiring::ControlThreadSetup setup;
  if (!manual) {
    setup.priority = config.control.realtime_priority;
    setup.timer_slack_ns = config.control.timer_slack_ns;
    setup.lock_memory = config.control.lock_memory;
    setup.cpu = config.control.cpu;
  }
  const wiring::ControlThreadFigures thread = wiring::runOnControlThread(
      [&] {
        if (service) {
          served = service->run(mission ? &*mission : nullptr);
        } else {
          summary = loop->run();
        }
      },
      setup);
  if (service) {
    summary = served.last;
    summary.missions = served.missions;
    summary.missions_succeeded = served.succeeded;
    if (summary.missions == 0) {
      summary.outcome = RunOutcome::kStopped;
      summary.fault = "stop requested";
    }
  }
  summary.realtime_scheduling = thread.fifo;
  summary.sonar_sequence = robot::formatSonarSequence(config.robot.sonar_sequence);
  summary.timer_slack_ns = thread.timer_slack_ns;
  if (!manual) summary.wake_spin_us = config.control.wake_spin_us;
  summary.memory_locked = thread.memory_locked;
  summary.cpu = thread.cpu;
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
    const CommandStats cs = listener->stats();
    summary.commands_accepted = service ? service->accepted() : cs.accepted;
    summary.commands_rejected = service ? service->rejected() : cs.rejected;
    summary.commands_malformed = cs.malformed;
  }
  if (arcos != nullptr) {
    const arcos::LinkStats l = arcos->linkStats();
    summary.link_checksum_errors = l.checksum_failures;
    summary.link_resyncs = l.resyncs;
    summary.link_bytes_skipped = l.bytes_skipped;
    summary.link_losses = l.link_losses;
  }
  if (summary_log) summary_log->close();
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
