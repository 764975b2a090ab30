#pragma once
/// @file
/// Wires a daemon run from a validated configuration: loads the map, plans the mission (or
/// reads a trajectory), builds the robot (simulator or ARCOS driver), the localization, the
/// telemetry thread, and runs the control loop on its own thread until the run ends.
///
/// Threads of a run: the caller's (it builds and joins), the control loop (owns the robot),
/// the telemetry worker (publishes snapshots), the localization worker (real-time MCL only),
/// the ARCOS I/O thread (serial/tcp drivers only), the command listener (P3DX_COMMAND, when
/// telemetry is enabled: see command_listener.hpp). Signals are the caller's business: it sets
/// the `stop` flag (p3dxd does it from a sigwait thread).

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "p3dx/daemon/config.hpp"
#include "p3dx/daemon/run_summary.hpp"
#include "p3dx/trajectory/trajectory.hpp"

namespace lcm {
class LCM;
}
namespace p3dx::telemetry {
class Publisher;
}
namespace p3dx::map {
class OccupancyGrid;
}

namespace p3dx::daemon {

class LineSink;

/// A start-up failure (map, plan, robot); what() names the part and the problem.
class DaemonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How to run, beyond the configuration.
/// Where a run's start-up went (wall time, s), from the map to the loop's start.
struct StartupTimes {
  double map_s = 0.0;           ///< reading the map
  double plan_s = 0.0;          ///< the mission: configuration space and planMission
  double world_s = 0.0;         ///< the robot (the simulator's world)
  double localization_s = 0.0;  ///< the localization (its likelihood field)
  double rest_s = 0.0;          ///< avoidance, telemetry, command channel, the loop
  double total_s = 0.0;         ///< all of the above
  double total_cpu_s = 0.0;     ///< CPU time of the calling thread over all of the above
  /// The process's page faults (minor: fresh memory first touched) over all of the above, and
  /// those of each stage: on this project's virtual machines each costs over a microsecond
  /// (docs/performance.md, "p3dxd start-up").
  long faults = 0;
  long map_faults = 0, plan_faults = 0, world_faults = 0, localization_faults = 0, rest_faults = 0;
};

struct RunOptions {
  /// Simulated time (robot::ManualClock) instead of real time; only with driver: sim.
  bool fast = false;
  /// Also record every telemetry message into this LCM log file (`--record`); empty: no.
  std::string record_path;
  /// Publish here instead of LCM (tests: a MemoryPublisher); not owned; null: from config.
  telemetry::Publisher* publisher = nullptr;
  /// Set by a signal thread: the loop stops the robot and the run ends as kStopped.
  const std::atomic<bool>* stop = nullptr;
  /// Listen for P3DX_COMMAND on this LCM instance (tests: a memq:// one the test publishes on);
  /// not owned; only the daemon handles it during the run. Null: with `publisher` null, an
  /// instance on telemetry.lcm_url; with a `publisher` given, no command listener. Never a
  /// listener when telemetry.enabled is false.
  lcm::LCM* command_lcm = nullptr;
  /// Serve goals (docs/service.md) after the configured mission, if any, until `stop`. A
  /// configuration without a mission always serves.
  bool serve = false;
  /// Progress and mission lines for a person (serve mode); not owned; null: none.
  LineSink* lines = nullptr;
  /// Filled with the start-up's stage times before the loop starts; not owned; null: not
  /// measured.
  StartupTimes* startup = nullptr;
};

/// The mission's reference and its goal.
struct Mission {
  trajectory::Trajectory reference;        ///< world frame
  std::vector<Eigen::Vector2d> waypoints;  ///< empty for a trajectory file (goal only)
  Eigen::Vector2d goal{0.0, 0.0};          ///< the last waypoint (or the last sample)
  geometry::Pose2 initial_pose;            ///< the configured one, or derived from the mission
};

/// Plans (or reads) the mission of a configuration. @throws DaemonError naming the problem.
Mission prepareMission(const DaemonConfig& config);
/// As above, planning on `grid` (the configuration's map, already loaded). When @p stop becomes
/// true during an OMPL search, the search ends at once with PlanningStopped.
Mission prepareMission(const DaemonConfig& config, const map::OccupancyGrid& grid,
                       const std::atomic<bool>* stop = nullptr);

/// prepareMission was stopped (SIGINT / SIGTERM) before the mission was planned.
class PlanningStopped : public DaemonError {
 public:
  PlanningStopped() : DaemonError("planner: stopped while planning, before the robot moved") {}
};

/// What `p3dxd --check` does: loads the map, plans the mission if the configuration has one,
/// and says what it found (a few lines for a person). Never touches a robot.
/// @throws DaemonError naming the problem.
std::string checkConfig(const DaemonConfig& config);

/// Stride of filterSeed: a prime above any sim.seed a sweep uses, so that distinct
/// (localization.seed, sim.seed) pairs give distinct filter seeds while sim.seed < the stride.
inline constexpr std::uint64_t kFilterSeedStride = 1000003;

/// The particle filter's seed of a run: localization.seed * kFilterSeedStride + sim.seed. A
/// sweep over sim.seed (new noise, new people) thus also draws a fresh filter, and a fixed
/// pair always the same one (the runs are reproducible).
std::uint64_t filterSeed(unsigned localization_seed, std::uint64_t sim_seed);

/// Runs the whole thing; blocks until the run ends (serving: until `stop`; the summary is then
/// the last mission's, with the counts of missions). @throws DaemonError for start-up failures
/// (never once the loop runs: then failures are in the summary).
RunSummary runDaemon(const DaemonConfig& config, const RunOptions& options);

}  // namespace p3dx::daemon
