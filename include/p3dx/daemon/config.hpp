#pragma once
/// @file
/// The daemon's configuration: a YAML file parsed and validated once into plain structs.
/// Unknown keys and bad values (wrong type, out of range, unknown name) are errors whose
/// message names the full key path and the value, e.g.
/// `control.rate_hz: 500 is out of range [1, 100]`.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "p3dx/auth/command_auth.hpp"
#include "p3dx/avoidance/guard.hpp"
#include "p3dx/control/tracker.hpp"
#include "p3dx/daemon/config_error.hpp"
#include "p3dx/daemon/relocalization.hpp"
#include "p3dx/geometry/pose2.hpp"
#include "p3dx/localization/particle_filter.hpp"
#include "p3dx/map/config_space.hpp"
#include "p3dx/mission/mission.hpp"
#include "p3dx/robot/sonar_sequence.hpp"
#include "p3dx/sim/sim_params.hpp"

namespace p3dx::daemon {

/// Which robot the loop drives.
enum class DriverKind { kSim, kSerial, kTcp };
/// Which pose the controller uses.
enum class LocalizationMode { kOdometry, kMcl };
/// `serial`: the ARCOS serial link.
struct SerialConfig {
  std::string port = "/dev/ttyUSB0";
  int baud = 9600;
};

/// `tcp`: the ARCOS byte stream over TCP (MobileSim, p3dx-emu).
struct TcpConfig {
  std::string host = "127.0.0.1";
  int port = 8101;
};

/// `control`: the tracker's parameters (control::TrackerParams: cruise speed, law, search,
/// limits, posture, tolerances, corners) and the loop's own keys.
struct ControlConfig : control::TrackerParams {
  double rate_hz = 10.0;              ///< loop rate, Hz, [1, 100]
  double no_progress_timeout = 30.0;  ///< s without progress = failure
  double link_timeout = 5.0;          ///< s of lost link before the run fails
  /// SCHED_FIFO priority of the control thread in real time (1..99; 0: the normal scheduler).
  /// Best effort: without the privilege the loop runs on the normal scheduler (logged).
  int realtime_priority = 0;
  /// Timer slack of the control thread in real time, ns (PR_SET_TIMERSLACK): how late the
  /// kernel may wake it to merge timers. A normal thread's default, 50 us, is most of its
  /// lateness; SCHED_FIFO threads have none. [1, 50 000 000].
  int timer_slack_ns = 1;
  /// In real time, wake this long before each deadline and spin on the clock up to it, us
  /// (robot::SteadyClock): the cycle then starts on time where the kernel's timer wake-up is
  /// late, for this much CPU a cycle. 0: sleep to the deadline. [0, 2000].
  int wake_spin_us = 0;
  /// In real time, lock the memory mapped at the start (mlockall MCL_CURRENT: the map, the
  /// filter, the plan, the libraries) and pre-fault the control thread's stack, so that no page
  /// fault lands in a cycle. Best effort (RLIMIT_MEMLOCK); unlocked when the loop ends.
  bool lock_memory = true;
  /// Pin the control thread to this CPU in real time; -1: not pinned. A CPU this machine has.
  int cpu = -1;
};

/// `sonar`: the reactions of table 1 (distances in mm as in the original).
using SonarConfig = control::SonarReactionParams;

/// `avoidance`: the stop zone, the local obstacle layer, waiting, replanning and bumps
/// (avoidance::AvoidanceParams). `enabled: false` leaves the sonar reactions of table 1 alone.
using AvoidanceConfig = avoidance::AvoidanceParams;

/// `localization`: the mode and the particle filter's own parameter struct.
struct LocalizationConfig {
  LocalizationMode mode = LocalizationMode::kOdometry;
  localization::McLParams mcl;  ///< `localization.mcl.*` (see particle_filter.hpp)
  unsigned seed = 1;            ///< filter seed (the lap adds sim.seed)
  /// Real time: run the filter on its own thread (fast mode always runs it inline).
  bool threaded = true;
  /// `global_start`: without an initial_pose, start with global localization (the belief
  /// spread over the map's free space) instead of a belief at the first waypoint. Opt-in.
  bool global_start = false;
  /// `cloud_period`: the thinned particle set on P3DX_PARTICLES every this many seconds (of
  /// the filter's input), from the filter's thread; 0: never (MCL only).
  double cloud_period_s = 0.5;
  /// `uncertain_speed_scale`, `lost_speed_scale`: the command's factor while the estimate is
  /// uncertain or lost.
  localization::SpeedScales speed_scales;
  /// `relocalize`: lost, the loop stops and turns on the spot while the filter sweeps
  /// (relocalization.hpp; MCL only).
  RelocalizeOptions relocalize;
};

/// `sim`: the simulator's own parameter struct and how it runs.
struct SimConfig {
  bool realtime = true;  ///< false (or --fast): simulated time, as fast as the CPU goes
  sim::OdometryErrorKind odometry_error = sim::OdometryErrorKind::kNominal;
  /// World-frame offset of the TRUE start pose from initial_pose (what the daemon believes).
  geometry::Pose2 initial_pose_offset;
  /// seed, odometry (from odometry_error), sonar, limits, obstacles, people; initial_pose is
  /// set by the daemon from initial_pose + initial_pose_offset.
  sim::SimParams params;
};

/// `telemetry`.
struct TelemetryConfig {
  bool enabled = true;
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  int queue_size = 256;
};

/// `robot`: which robot this daemon is on the network (telemetry/robot_channels.hpp), and how
/// its front sonars fire.
struct RobotConfig {
  std::string name = "p3dx";  ///< [a-z][a-z0-9_]{0,31}; channels are NAME_STATE, ...
  /// `sonar_sequence`: the front array's firing order, sonar numbers 0..7, 1..16 firings, a
  /// number may repeat (ARCOS POLLING, robot/sonar_sequence.hpp). The simulator fires in it, the
  /// ARCOS driver sends it at connect.
  robot::SonarSequence sonar_sequence = robot::defaultSonarSequence();
};

/// `commands`: who may command the daemon (docs/service.md, "Only those allowed").
struct CommandsConfig {
  std::vector<std::string> key_files;  ///< `keys`: public key files (p3cmd keygen), absolute
  std::vector<auth::PublicKey> keys;   ///< their keys, read at parse time
  /// Accept `stop` unsigned (it cannot move the robot). Motion and pose commands are always
  /// signed; with no keys they are all refused.
  bool unsigned_stop = true;
  double max_clock_skew_s = 30.0;  ///< `max_clock_skew`, s: older or newer commands are stale
};

/// `service`: the daemon between missions.
struct ServiceConfig {
  std::string summary_log;         ///< one JSON line per mission appended here; empty: none
  double progress_period_s = 5.0;  ///< `progress_period`: a progress line this often, s (0: off)
};

/// Everything the daemon is told. Paths are absolute (resolved against the config folder).
struct DaemonConfig {
  std::string map;         ///< map YAML or image
  std::string waypoints;   ///< waypoints file (planned), or empty
  std::string trajectory;  ///< p3plan CSV, or empty (at most one of the two is set)
  std::optional<geometry::Pose2> initial_pose;  ///< world frame; absent: from the waypoints
  DriverKind driver = DriverKind::kSim;
  SerialConfig serial;
  TcpConfig tcp;
  ControlConfig control;
  mission::MissionOptions planner;  ///< `planner` (speed comes from control.v_ref)
  map::ConfigSpaceParams cspace;    ///< `planner.margin`
  SonarConfig sonar;
  AvoidanceConfig avoidance;
  LocalizationConfig localization;
  SimConfig sim;
  TelemetryConfig telemetry;
  RobotConfig robot;
  CommandsConfig commands;
  ServiceConfig service;

  /// A mission in the configuration (waypoints or trajectory): run it and exit. Without one
  /// the daemon starts idle and serves goals.
  bool hasMission() const { return !waypoints.empty() || !trajectory.empty(); }
};

/// Largest configuration accepted, bytes (a real one is a few KB).
inline constexpr std::size_t kMaxConfigBytes = 1u << 20;

/// Parses and validates YAML text (one document, at most kMaxConfigBytes). `base_dir` resolves
/// relative paths; each override is `key.path=value` (value in YAML syntax) applied onto the tree
/// before validation.
/// @throws ConfigError naming the key and the value.
DaemonConfig parseConfig(const std::string& yaml_text, const std::string& base_dir,
                         const std::vector<std::string>& overrides = {});

/// Reads and parses a file (relative paths resolved against its folder). Only a regular file is
/// read: a FIFO or a device (/dev/zero) is refused without blocking.
/// @throws ConfigError for an unreadable file or any parseConfig error.
DaemonConfig loadConfig(const std::string& path, const std::vector<std::string>& overrides = {});

/// The defaults, for documentation and tests.
DaemonConfig defaultConfig();

}  // namespace p3dx::daemon
