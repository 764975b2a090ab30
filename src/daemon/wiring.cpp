#include "wiring.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>

#include <algorithm>
#include <thread>

#include <lcm/lcm-cpp.hpp>

#include "p3dx/daemon/run_messages.hpp"
#include "p3dx/localization/particle_filter.hpp"
#include "p3dx/sim/simulator.hpp"
#include "p3dx/sim/world.hpp"
#include "p3dx/telemetry/lcm_publisher.hpp"
#include "p3dx/telemetry/log_file.hpp"
#include "p3dx/telemetry/robot_channels.hpp"

namespace p3dx::daemon::wiring {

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
  bool simTruth(double now_s, p3dx::sim_truth_t& out) const override {
    const sim::World* w = sim_.world();
    if (w == nullptr) return false;
    out = {};
    out.utime = toUtime(now_s);
    const std::vector<sim::PersonState>& crowd = w->peopleState();
    for (std::size_t i = 0; i < crowd.size() && i < w->people().size(); ++i) {
      if (!crowd[i].present) continue;
      out.person_x.push_back(crowd[i].position.x());
      out.person_y.push_back(crowd[i].position.y());
      out.person_radius.push_back(w->people()[i].radius);
    }
    for (const sim::BoxObstacle& b : w->boxes()) {
      out.box_x.push_back(b.pose.x);
      out.box_y.push_back(b.pose.y);
      out.box_yaw.push_back(b.pose.theta);
      out.box_length.push_back(b.length);
      out.box_width.push_back(b.width);
    }
    for (const sim::DiscObstacle& d : w->discs()) {
      out.disc_x.push_back(d.center.x());
      out.disc_y.push_back(d.center.y());
      out.disc_radius.push_back(d.radius);
    }
    out.n_people = static_cast<std::int32_t>(out.person_x.size());
    out.n_boxes = static_cast<std::int32_t>(out.box_x.size());
    out.n_discs = static_cast<std::int32_t>(out.disc_x.size());
    return true;
  }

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

// The simulator, its true start pose offset from the one the daemon believes.
std::unique_ptr<sim::Simulator> makeSimulator(const DaemonConfig& config,
                                              const map::OccupancyGrid& grid,
                                              const geometry::Pose2& initial_pose,
                                              robot::Clock& clock) {
  sim::SimParams sp = config.sim.params;
  sp.sonar.sequence = config.robot.sonar_sequence;
  const geometry::Pose2& o = config.sim.initial_pose_offset;
  sp.initial_pose = {initial_pose.x + o.x, initial_pose.y + o.y,
                     geometry::wrapAngle(initial_pose.theta + o.theta)};
  try {
    return std::make_unique<sim::Simulator>(grid, sp, clock);
  } catch (const std::exception& e) {
    throw DaemonError(std::string("sim: ") + e.what());
  }
}

// The telemetry module's own errors already begin with its name ("telemetry: cannot open LCM
// at ..."); others (LCM's, the log file's) do not.
DaemonError telemetryError(const std::exception& e) {
  const std::string what = e.what();
  return DaemonError(what.rfind("telemetry: ", 0) == 0 ? what : "telemetry: " + what);
}

}  // namespace

map::OccupancyGrid loadMap(const DaemonConfig& config) {
  try {
    return map::loadMap(config.map);
  } catch (const std::exception& e) {
    throw DaemonError(std::string("map: ") + e.what());
  }
}

std::unique_ptr<robot::Clock> makeClock(bool simulated_time, double wake_spin_s) {
  if (simulated_time) return std::make_unique<robot::ManualClock>();
  return std::make_unique<robot::SteadyClock>(wake_spin_s);
}

arcos::DriverParams driverParams(const DaemonConfig& config,
                                 const std::atomic<bool>* stop_request) {
  arcos::DriverParams dp;
  dp.link = config.driver == DriverKind::kSerial ? arcos::LinkKind::kSerial : arcos::LinkKind::kTcp;
  dp.serial_port = config.serial.port;
  dp.serial_baud = config.serial.baud;
  dp.tcp_host = config.tcp.host;
  dp.tcp_port = config.tcp.port;
  dp.max_v = config.control.limits.v_max;
  dp.max_omega = config.control.limits.omega_max;
  dp.command_timeout_s = std::max(0.2, 3.0 / config.control.rate_hz);  // the loop's heartbeat
  dp.stop_request = stop_request;  // SIGTERM during the handshake ends it at once
  dp.sonar_sequence = config.robot.sonar_sequence;
  return dp;
}

RobotParts makeRobot(const DaemonConfig& config, const map::OccupancyGrid& grid,
                     const geometry::Pose2& initial_pose, robot::Clock& clock,
                     const std::atomic<bool>* stop_request) {
  RobotParts parts;
  if (config.driver == DriverKind::kSim) {
    std::unique_ptr<sim::Simulator> sim = makeSimulator(config, grid, initial_pose, clock);
    parts.truth = std::make_unique<SimGroundTruth>(*sim);
    parts.robot = std::move(sim);
  } else {
    try {
      auto driver = std::make_unique<arcos::ArcosRobot>(driverParams(config, stop_request), clock);
      parts.arcos = driver.get();
      parts.robot = std::move(driver);
    } catch (const std::exception& e) {
      throw DaemonError(std::string("driver: ") + e.what());
    }
  }
  robot::RobotInterface& robot = *parts.robot;
  if (robot.configure() != robot::Status::kOk) {
    throw DaemonError("robot " + robot.name() + ": configure failed: " + robot.lastError());
  }
  if (robot.activate() != robot::Status::kOk) {
    throw DaemonError("robot " + robot.name() + ": activate failed: " + robot.lastError());
  }
  return parts;
}

std::unique_ptr<localization::LocalizationRunner> makeLocalization(
    const DaemonConfig& config, const map::OccupancyGrid& grid, const geometry::Pose2& initial_pose,
    bool synchronous) {
  if (config.localization.mode != LocalizationMode::kMcl) return nullptr;
  const std::uint64_t seed = filterSeed(config.localization.seed, config.sim.params.seed);
  auto filter = std::make_unique<localization::ParticleFilter>(grid, config.localization.mcl,
                                                               initial_pose, seed);
  if (config.localization.global_start && !config.initial_pose && !filter->resetGlobal()) {
    throw DaemonError("localization.global_start: the map has no free space to spread over");
  }
  const auto mode = synchronous || !config.localization.threaded
                        ? localization::RunMode::kSynchronous
                        : localization::RunMode::kThreaded;
  auto runner = std::make_unique<localization::LocalizationRunner>(std::move(filter), mode);
  runner->start();
  return runner;
}

ParticleFeed::ParticleFeed(localization::LocalizationRunner* runner,
                           telemetry::TelemetryWorker* worker, double period_s) {
  if (runner == nullptr || worker == nullptr || !(period_s > 0.0)) return;
  runner_ = runner;
  runner_->setCloudSink(
      [worker](const localization::ParticleCloud& cloud) { worker->offer(makeParticles(cloud)); },
      period_s);
}

ParticleFeed::~ParticleFeed() {
  if (runner_ != nullptr) runner_->setCloudSink({}, 0.0);
}

std::unique_ptr<AvoidanceStep> makeAvoidance(const DaemonConfig& config,
                                             const map::OccupancyGrid& grid, const Mission& mission,
                                             bool simulated_time) {
  if (!config.avoidance.enabled) return nullptr;
  AvoidancePlanning p;
  p.waypoints = mission.waypoints;
  p.goal = mission.goal;
  p.planner = config.planner;
  p.cspace = config.cspace;
  p.tracker = config.control;
  p.sonar = config.sonar;
  p.period_s = 1.0 / config.control.rate_hz;
  p.threaded = !simulated_time;
  return std::make_unique<AvoidanceStep>(config.avoidance, grid, std::move(p), mission.reference);
}

Telemetry makeTelemetry(const DaemonConfig& config, const RunOptions& options,
                        std::int64_t utime_offset_us, std::unique_ptr<telemetry::Publisher> extra) {
  Telemetry t;
  t.fanout = std::make_unique<telemetry::FanoutPublisher>();
  try {
    if (extra) t.fanout->add(std::move(extra));
    if (options.publisher != nullptr) {
      t.fanout->add(std::make_unique<BorrowedPublisher>(*options.publisher));
    } else if (config.telemetry.enabled) {
      t.fanout->add(std::make_unique<telemetry::LcmPublisher>(config.telemetry.lcm_url));
    }
    if (!options.record_path.empty()) {
      // In simulated time an event is stamped with its message's own utime (the loop's
      // simulated clock), as lcm-logger would have stamped it had the run been in real time;
      // the wall clock would squeeze a 340 s lap into the second it took.
      const bool simulated_time =
          config.driver == DriverKind::kSim && (options.fast || !config.sim.realtime);
      auto log = std::make_unique<telemetry::LogPublisher>(
          options.record_path,
          simulated_time ? telemetry::LogStamp::kMessageUtime : telemetry::LogStamp::kClock);
      t.record = log.get();
      t.fanout->add(std::move(log));
    }
  } catch (const std::exception& e) {
    throw telemetryError(e);
  }
  if (t.fanout->size() > 0) {
    telemetry::TelemetryWorkerOptions wo;
    wo.capacity = static_cast<std::size_t>(config.telemetry.queue_size);
    wo.channels = telemetry::robotChannels(config.robot.name);
    wo.utime_offset_us = utime_offset_us;
    t.worker = std::make_unique<telemetry::TelemetryWorker>(*t.fanout, wo);
  }
  return t;
}

CommandChannel openCommandChannel(const DaemonConfig& config, const RunOptions& options) {
  // With a caller's publisher, commands come only on the caller's LCM instance (tests:
  // memq://), never on the configured URL.
  CommandChannel c;
  if (!config.telemetry.enabled) return c;
  c.lcm = options.command_lcm;
  if (c.lcm == nullptr && options.publisher == nullptr) {
    c.own = std::make_unique<lcm::LCM>(config.telemetry.lcm_url);
    if (!c.own->good()) {
      throw DaemonError("telemetry: cannot open '" + config.telemetry.lcm_url + "' for " +
                        telemetry::commandChannel(config.robot.name));
    }
    c.lcm = c.own.get();
    c.own_url = config.telemetry.lcm_url;
  }
  return c;
}

std::unique_ptr<CommandListener> startCommandListener(const DaemonConfig& config,
                                                      const CommandChannel& channel,
                                                      CommandHandlers handlers) {
  std::unique_ptr<CommandListener> listener;
  try {
    CommandListenerOptions options;
    options.lcm_url = channel.own_url;
    options.channel = telemetry::commandChannel(config.robot.name);
    options.robot = config.robot.name;
    options.keys = config.commands.keys;
    options.unsigned_stop = config.commands.unsigned_stop;
    options.verifier.max_clock_skew_s = config.commands.max_clock_skew_s;
    listener = std::make_unique<CommandListener>(*channel.lcm, std::move(handlers), options);
  } catch (const std::exception& e) {
    throw telemetryError(e);
  }
  // Commands already waiting (a memq:// sender, a late subscriber's backlog) are handled here,
  // before the loop starts, so a CMD_STOP sent before the run stops it at once.
  listener->handlePending();
  listener->start();
  return listener;
}

LoopOptions loopOptions(const ControlConfig& control, const LocalizationConfig& localization) {
  LoopOptions o;
  o.speed_scales = localization.speed_scales;
  o.relocalize = localization.relocalize;
  o.rate_hz = control.rate_hz;
  o.no_progress_timeout_s = control.no_progress_timeout;
  o.link_timeout_s = control.link_timeout;
  return o;
}

namespace {

// Touches the 256 KiB of stack below the caller, so that the pages a deep cycle may reach are
// mapped (and, with mlockall, locked) before the first cycle rather than faulted in during one.
__attribute__((noinline)) void prefaultStack() {
  constexpr std::size_t kBytes = 256 * 1024;
  volatile unsigned char stack[kBytes];
  for (std::size_t i = 0; i < kBytes; i += 4096) stack[i] = 0;
  asm volatile("" : : "r"(&stack[0]) : "memory");  // the array is used: keep the stores
}

// mlockall under AddressSanitizer would try to fault in its terabytes of shadow memory.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kCanLockMemory = false;
#else
constexpr bool kCanLockMemory = true;
#endif

}  // namespace

ControlThreadFigures runOnControlThread(const std::function<void()>& body,
                                        const ControlThreadSetup& setup) {
  ControlThreadFigures f;
  std::thread control_thread([&body, &setup, &f] {
    if (setup.cpu >= 0) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(setup.cpu, &set);
      if (pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0) f.cpu = setup.cpu;
    }
    if (setup.timer_slack_ns > 0) {
      prctl(PR_SET_TIMERSLACK, static_cast<unsigned long>(setup.timer_slack_ns), 0, 0, 0);
    }
    f.timer_slack_ns = prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0);
    if (setup.lock_memory) {
      prefaultStack();
      f.memory_locked = kCanLockMemory && mlockall(MCL_CURRENT) == 0;
    }
    if (setup.priority > 0) {
      // Best effort: EPERM without CAP_SYS_NICE; the loop then runs on the normal scheduler.
      sched_param sp{};
      sp.sched_priority = setup.priority;
      f.fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
    }
    body();
    if (f.memory_locked) munlockall();
  });
  control_thread.join();
  return f;
}

}  // namespace p3dx::daemon::wiring
