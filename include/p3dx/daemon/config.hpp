#pragma once
/// @file
/// The daemon's configuration: a YAML file parsed and validated once into plain structs.
/// Unknown keys and bad values (wrong type, out of range, unknown name) are errors whose
/// message names the full key path and the value, e.g.
/// `control.rate_hz: 500 is out of range [1, 100]`.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "p3dx/geometry/pose2.hpp"
#include "p3dx/localization/particle_filter.hpp"
#include "p3dx/map/config_space.hpp"
#include "p3dx/planning/mission.hpp"

namespace p3dx::daemon {

/// A configuration problem; what() is one line naming the key path and the value.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Which robot the loop drives.
enum class DriverKind { kSim, kSerial, kTcp };
/// Which pose the controller uses.
enum class LocalizationMode { kOdometry, kMcl };
/// Tracking law form.
enum class LawKind { kLinear, kNonlinear };
/// Simulated odometry error profile.
enum class OdometryError { kNone, kNominal, kField };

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

/// `control.limits`: what the loop may command.
struct LimitsConfig {
  double v_max = 0.6;       ///< m/s
  double omega_max = 1.2;   ///< rad/s
  double accel_max = 0.5;   ///< m/s^2
  double alpha_max = 2.5;   ///< rad/s^2
};

/// `control`: the tracking loop.
struct ControlConfig {
  double rate_hz = 10.0;               ///< loop rate, Hz, [1, 100]
  double v_ref = 0.3;                  ///< cruise speed, m/s
  double b = 8.0;                      ///< law gain b, 1/m^2
  double xi = 0.7;                     ///< law damping
  LawKind law = LawKind::kLinear;
  bool use_k1 = false;                 ///< the along-track K1 term (off in the original)
  double max_e_x = 0.5;                ///< m, cap of the along-track error fed to the law
  double max_e_y = 0.5;                ///< m, cap of the cross-track error
  double max_e_theta = 0.8;            ///< rad, cap of the heading error
  double turn_slowdown_omega = 0.5;    ///< rad/s of |omega_ref| above which v slows down
  double turn_min_scale = 0.5;         ///< lowest speed factor in turns
  double omega_compensation = 0.0;     ///< extra fraction of omega_ref added in turns
  int search_window = 40;              ///< samples searched ahead of the last nearest point
  double goal_tolerance = 0.15;        ///< m
  bool posture_regulation = true;      ///< regulate into the goal after the last sample
  double no_progress_timeout = 30.0;   ///< s without progress = failure
  LimitsConfig limits;
};

/// `sonar`: the reactions of table 1 (distances in mm as in the original).
struct SonarConfig {
  bool enabled = true;
  double level1_mm = 450.0;       ///< every front sonar
  double level2_side_mm = 250.0;  ///< the +-90 deg sonars
  double level2_front_mm = 350.0; ///< the others
  double gain = 2.0e-5;           ///< rad/s per (deg * mm) of averaged sonar_adjust
};

/// `localization`: the mode and the particle filter's own parameter struct.
struct LocalizationConfig {
  LocalizationMode mode = LocalizationMode::kOdometry;
  localization::McLParams mcl;  ///< `localization.mcl.*` (see particle_filter.hpp)
  unsigned seed = 1;            ///< filter seed (the lap adds sim.seed)
  /// Real time: run the filter on its own thread (fast mode always runs it inline).
  bool threaded = true;
};

/// A static obstacle the planner does not know: an oriented box or a disc (radius > 0).
struct ObstacleConfig {
  double x = 0.0, y = 0.0;        ///< centre, m
  double width = 0.0, depth = 0.0;  ///< box sides, m (along / across yaw)
  double yaw = 0.0;               ///< rad
  double radius = 0.0;            ///< m; > 0: a disc
};

/// A person: a disc walking back and forth along a polyline.
struct PersonConfig {
  std::vector<geometry::Pose2> path;  ///< waypoints (theta unused), m
  double speed = 1.0;                 ///< m/s
  double radius = 0.25;               ///< m
  double start_time = 0.0;            ///< s before which the person waits at the first point
  bool loop = true;                   ///< back and forth (else stop at the end)
};

/// `sim`.
struct SimConfig {
  bool realtime = true;
  unsigned seed = 1;
  OdometryError odometry_error = OdometryError::kNominal;
  std::vector<ObstacleConfig> obstacles;
  std::vector<PersonConfig> people;
  bool sonar_noise = true;
};

/// `telemetry`.
struct TelemetryConfig {
  bool enabled = true;
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  int queue_size = 256;
};

/// Everything the daemon is told. Paths are absolute (resolved against the config folder).
struct DaemonConfig {
  std::string map;         ///< map YAML or image
  std::string waypoints;   ///< waypoints file (planned), or empty
  std::string trajectory;  ///< p3plan CSV, or empty (exactly one of the two is set)
  std::optional<geometry::Pose2> initial_pose;  ///< world frame; absent: from the waypoints
  DriverKind driver = DriverKind::kSim;
  SerialConfig serial;
  TcpConfig tcp;
  ControlConfig control;
  planning::MissionOptions planner;   ///< `planner` (speed comes from control.v_ref)
  map::ConfigSpaceParams cspace;      ///< `planner.margin`
  SonarConfig sonar;
  LocalizationConfig localization;
  SimConfig sim;
  TelemetryConfig telemetry;
};

/// Parses and validates YAML text. `base_dir` resolves relative paths; each override is
/// `key.path=value` (value in YAML syntax) applied onto the tree before validation.
/// @throws ConfigError naming the key and the value.
DaemonConfig parseConfig(const std::string& yaml_text, const std::string& base_dir,
                         const std::vector<std::string>& overrides = {});

/// Reads and parses a file (relative paths resolved against its folder).
/// @throws ConfigError for an unreadable file or any parseConfig error.
DaemonConfig loadConfig(const std::string& path, const std::vector<std::string>& overrides = {});

/// The defaults, for documentation and tests.
DaemonConfig defaultConfig();

}  // namespace p3dx::daemon
