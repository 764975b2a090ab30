// p3dxd: the P3-DX navigation daemon. Thin main: parses the command line, loads the
// configuration, sets up signal handling, runs the daemon, writes the summary.
#include <malloc.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "common/cli.hpp"

#include "p3dx/daemon/config.hpp"
#include "p3dx/daemon/daemon.hpp"
#include "p3dx/daemon/run_summary.hpp"
#include "p3dx/daemon/service.hpp"
#include "p3dx/io/files.hpp"

namespace {

constexpr int kExitFailure = 1;
constexpr int kExitConfig = 2;

// SIGINT/SIGTERM: blocked in every thread (the mask is inherited by the threads main starts
// afterwards) and taken synchronously by one watcher thread with sigtimedwait, which sets the
// loop's atomic stop flag. No global state and no async-signal handler are needed at all: the
// flag lives in main's frame and the watcher polls a `done` flag to end with the run.
class SignalWatcher {
 public:
  explicit SignalWatcher(std::atomic<bool>& stop) : stop_(stop) {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set_, nullptr);
    thread_ = std::thread([this] { run(); });
  }
  ~SignalWatcher() {
    done_.store(true);
    thread_.join();
  }
  SignalWatcher(const SignalWatcher&) = delete;
  SignalWatcher& operator=(const SignalWatcher&) = delete;
  int signal() const { return signal_.load(); }

 private:
  void run() {
    const timespec timeout{0, 100'000'000};
    while (!done_.load()) {
      const int sig = sigtimedwait(&set_, nullptr, &timeout);
      if (sig == SIGINT || sig == SIGTERM) {
        signal_.store(sig);
        stop_.store(true);
      }
    }
  }

  std::atomic<bool>& stop_;
  sigset_t set_{};
  std::atomic<bool> done_{false};
  std::atomic<int> signal_{0};
  std::thread thread_;
};

// Test hook, for the tests that kill the daemon mid-run (docs/daemon.md, "When the daemon
// dies"): with P3DX_TEST_DIE_ON_SIGUSR1=1 in the environment, SIGUSR1 makes a thread of its
// own throw an exception nobody catches, the way a failing worker would end the process.
// Called first in main, so that every later thread inherits SIGUSR1 blocked.
void armTestDeath() {
  const char* armed = std::getenv("P3DX_TEST_DIE_ON_SIGUSR1");
  if (armed == nullptr || std::string(armed) != "1") return;
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set] {
    int sig = 0;
    sigwait(&set, &sig);
    throw std::runtime_error("P3DX_TEST_DIE_ON_SIGUSR1: the test asked the daemon to die");
  }).detach();
}

std::string absolute(const std::string& path) {
  return std::filesystem::absolute(path).lexically_normal().string();
}

// An output file's directory (--summary, --record), created if missing and checked writable, so
// that a file that cannot be written is refused before the robot moves instead of failing the
// run at its start or its end. Empty when it can be written.
std::string outputPathProblem(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) return "is a directory";
  fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) parent = ".";
  fs::create_directories(parent, ec);
  if (!fs::is_directory(parent, ec)) {
    return "cannot create the directory " + parent.string() +
           (ec ? ": " + ec.message() : std::string(": a file is in the way"));
  }
  if (::access(parent.c_str(), W_OK) != 0) {
    return "cannot write in " + parent.string() + ": " + std::strerror(errno);
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  // Blocks of up to 64 MiB from the heap, and freed memory kept for the next: glibc maps each
  // block over 128 KiB afresh and unmaps it when freed, so the start-up's temporaries (the
  // plan's configuration space, search and trajectory) were not reused by the world and the
  // field built after them, whose every 4 KiB page then cost a fault (over a microsecond on this
  // project's virtual machines: docs/performance.md, "p3dxd start-up"). The loop allocates
  // nothing, so nothing later depends on memory being handed back.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  armTestDeath();
  std::atomic<bool> stop{false};
  SignalWatcher signals(stop);  // first: before any other thread starts, and as early as can be

  CLI::App app{"p3dxd: drives a Pioneer P3-DX (or its simulator) along a planned mission"};
  std::string config_path;
  std::vector<std::string> overrides;
  std::string map_path, waypoints_path, summary_path, record_path, log_level = "info";
  bool fast = false, serve = false, once = false, check = false;
  long long seed = -1;
  app.add_option("--config", config_path, "configuration file (YAML)")->required();
  app.add_option("--set", overrides, "override a config key: key.path=value (repeatable)")
      ->take_all();
  app.add_option("--map", map_path, "occupancy map (overrides `map`)");
  app.add_option("--waypoints", waypoints_path, "waypoints file (overrides `waypoints`)");
  app.add_flag("--fast", fast, "simulated time, as fast as the CPU goes (driver: sim only)");
  app.add_option("--seed", seed, "simulation seed (overrides sim.seed)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--summary", summary_path, "write the JSON run summary to FILE");
  app.add_option("--record", record_path, "record the telemetry into an LCM log FILE");
  app.add_flag("--serve", serve,
               "after the configured mission (if any), wait for goals until SIGTERM "
               "(the default without waypoints/trajectory)");
  app.add_flag("--once", once, "run the configured mission and exit (the default with one)");
  app.add_flag("--check", check,
               "validate the config, load the map, plan the mission if any; exit 0, or 2 with "
               "the reason; never touches a robot");
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error|off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  p3dx::apps::addVersion(app, "p3dxd");
  if (const int rc = p3dx::apps::parseCommandLine(app, "p3dxd", argc, argv); rc >= 0) return rc;
  spdlog::set_level(spdlog::level::from_str(log_level));
  // journald and files keep their own time: a timestamp only on a terminal.
  if (isatty(STDERR_FILENO) == 0) spdlog::set_pattern("p3dxd: %l: %v");
  if (serve && once) {
    std::cerr << "p3dxd: --serve and --once exclude each other\n";
    return kExitConfig;
  }

  if (!map_path.empty()) overrides.push_back("map=" + absolute(map_path));
  if (!waypoints_path.empty()) {
    overrides.push_back("waypoints=" + absolute(waypoints_path));
    overrides.push_back("trajectory=~");
  }
  if (seed >= 0) overrides.push_back("sim.seed=" + std::to_string(seed));

  p3dx::daemon::DaemonConfig config;
  const auto t_config = std::chrono::steady_clock::now();
  try {
    config = p3dx::daemon::loadConfig(config_path, overrides);
  } catch (const p3dx::daemon::ConfigError& e) {
    std::cerr << "p3dxd: " << e.what() << "\n";
    return kExitConfig;
  } catch (const std::exception& e) {
    std::cerr << "p3dxd: --config " << config_path << ": " << e.what() << "\n";
    return kExitConfig;
  }

  const double config_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_config).count();
  if (once && !config.hasMission()) {
    std::cerr << "p3dxd: --once: the config has no mission (waypoints or trajectory)\n";
    return kExitConfig;
  }
  if (check) {
    try {
      std::cout << p3dx::daemon::checkConfig(config);
    } catch (const std::exception& e) {
      std::cerr << "p3dxd: --check: " << e.what() << "\n";
      return kExitConfig;
    }
    return 0;
  }

  for (const auto& [option, path] :
       {std::pair<const char*, const std::string&>{"--summary", summary_path},
        {"--record", record_path}}) {
    if (path.empty()) continue;
    if (const std::string why = outputPathProblem(path); !why.empty()) {
      std::cerr << "p3dxd: " << option << " " << path << ": " << why << "\n";
      return kExitConfig;
    }
  }

  // Progress and mission lines on stdout, written by a thread of their own.
  p3dx::daemon::LineSink lines(
      [](const std::string& line) { p3dx::io::writeAll(STDOUT_FILENO, line.data(), line.size()); });
  p3dx::daemon::RunOptions options;
  options.fast = fast;
  options.serve = serve || !config.hasMission();
  options.lines = &lines;
  options.record_path = record_path;
  options.stop = &stop;
  p3dx::daemon::StartupTimes startup;
  options.startup = &startup;
  spdlog::info("p3dxd: robot {}, map {}, {} {}, {}", config.robot.name, config.map,
               !config.hasMission()       ? "mission"
               : config.waypoints.empty() ? "trajectory"
                                          : "waypoints",
               !config.hasMission()       ? "from commands"
               : config.waypoints.empty() ? config.trajectory
                                          : config.waypoints,
               (fast || (config.driver == p3dx::daemon::DriverKind::kSim && !config.sim.realtime))
                   ? "fast (simulated time)"
                   : "real time");
  if (options.serve && config.commands.keys.empty()) {
    spdlog::warn(
        "p3dxd: no commands.keys: goals, missions, pause/resume/cancel and set_pose are refused "
        "(view only; stop is {})",
        config.commands.unsigned_stop ? "accepted unsigned" : "refused too");
  }
  p3dx::daemon::RunSummary summary;
  try {
    summary = p3dx::daemon::runDaemon(config, options);
  } catch (const std::exception& e) {
    std::cerr << "p3dxd: " << e.what() << "\n";
    return kExitFailure;
  }
  spdlog::info(
      "p3dxd: start-up {:.1f} ms ({:.1f} ms CPU from the map on): configuration {:.1f}, map "
      "{:.1f}, plan {:.1f}, world {:.1f}, localization {:.1f}, the rest {:.1f}",
      1e3 * (config_s + startup.total_s), 1e3 * startup.total_cpu_s, 1e3 * config_s,
      1e3 * startup.map_s, 1e3 * startup.plan_s, 1e3 * startup.world_s,
      1e3 * startup.localization_s, 1e3 * startup.rest_s);
  spdlog::debug(
      "p3dxd: start-up page faults {}: map {}, plan {}, world {}, localization {}, the rest {}",
      startup.faults, startup.map_faults, startup.plan_faults, startup.world_faults,
      startup.localization_faults, startup.rest_faults);

  lines.close();
  if (options.serve) {
    // A service ends on SIGTERM/SIGINT: that is its normal end.
    std::cerr << "p3dxd: " << summary.missions << " missions, " << summary.missions_succeeded
              << " reached their goal; " << summary.commands_accepted << " commands accepted, "
              << summary.commands_rejected << " rejected\n";
  }
  bool written = true;
  if (!summary_path.empty()) {
    try {
      p3dx::io::writeFileAtomic(summary_path, p3dx::daemon::toJson(summary));
    } catch (const p3dx::io::FileError& e) {
      std::cerr << "p3dxd: --summary: " << e.what() << "\n";
      written = false;
    }
  }
  std::cerr << p3dx::daemon::toHuman(summary);
  if (!summary.record_error.empty()) {
    std::cerr << "p3dxd: --record: " << summary.record_error << "\n";
    written = false;
  }
  if (options.serve) return written ? 0 : kExitFailure;
  return p3dx::daemon::isSuccess(summary.outcome) && written ? 0 : kExitFailure;
}
