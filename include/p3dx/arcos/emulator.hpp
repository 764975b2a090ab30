#pragma once
/// @file
/// The robot side of ARCOS, for tests and for `p3dx-emu`: a P3-DX-SH controller that behaves
/// like the real one (reference §2-§5), not like the forgiving simulator: motors disabled until
/// ENABLE 1, a 2 s watchdog that stops the robot, acceleration limits, a latched STOP button,
/// sonar fired one disc per 40 ms with only the new readings in each SIP. Speaks over a
/// pseudo-terminal (posix_openpt) or one TCP client on 127.0.0.1. Fault injection for tests.
///
/// The physics sits behind EmuWorld (true pose, odometry, sonar ranges) so the project's
/// simulator core can drive it; UnicycleWorld is the built-in stand-in.

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "p3dx/arcos/packet.hpp"
#include "p3dx/arcos/sip.hpp"
#include "p3dx/geometry/pose2.hpp"

namespace p3dx::arcos {

/// The emulator's physical world. Called from the emulator thread only.
class EmuWorld {
 public:
  virtual ~EmuWorld() = default;
  /// Advances the world by dt (s) with the robot driving at forward speed v (m/s) and yaw
  /// rate omega (rad/s), both already limited by the controller.
  virtual void step(double v, double omega, double dt) = 0;
  /// The true pose in the world frame.
  virtual geometry::Pose2 truePose() const = 0;
  /// Wheel odometry as the firmware integrates it (frame: pose at start); theta may be
  /// wrapped or not.
  virtual geometry::Pose2 odometry() const = 0;
  /// Range of front sonar i (0..7) from the current pose, metres; >= 5 m means no echo.
  virtual double sonarRange(int i) const = 0;
  /// True while the robot pushes against an obstacle (sets bumper and stall bits).
  virtual bool inContact() const { return false; }
};

/// Stand-in physics: exact unicycle integration, perfect odometry, sonar against optional
/// wall segments (the rays hit the nearest segment; nothing else in the world).
class UnicycleWorld final : public EmuWorld {
 public:
  /// A wall segment in the world frame, metres.
  struct Segment {
    double x0, y0, x1, y1;
  };
  explicit UnicycleWorld(const geometry::Pose2& start = {}, std::vector<Segment> walls = {});
  void step(double v, double omega, double dt) override;
  geometry::Pose2 truePose() const override { return pose_; }
  geometry::Pose2 odometry() const override { return odom_; }
  double sonarRange(int i) const override;

 private:
  geometry::Pose2 pose_;
  geometry::Pose2 odom_;  ///< theta unwrapped
  std::vector<Segment> walls_;
};

/// Emulator configuration. Units SI unless suffixed.
struct EmulatorParams {
  RobotIdentity identity{"p3dx-emu", "Pioneer", "p3dx-sh"};  ///< SYNC2 reply strings
  double sip_period_s = 0.1;                                 ///< SIP cycle
  double sonar_period_s = 0.040;                             ///< one front disc per period
  double watchdog_s = 2.0;                           ///< no client packet for this long -> stop
  double trans_accel = 0.3;                          ///< m/s^2 (ARCOS TransAccel 300 mm/s^2)
  double trans_decel = 0.3;                          ///< m/s^2
  double rot_accel = 100.0 * geometry::kPi / 180.0;  ///< rad/s^2
  double rot_decel = 100.0 * geometry::kPi / 180.0;  ///< rad/s^2
  double max_v = 1.2;                                ///< m/s (TransVelMax)
  double max_omega = 300.0 * geometry::kPi / 180.0;  ///< rad/s (RotVelMax)
  std::uint8_t autobaud = 2;                         ///< CONFIGpac AUTOBAUD (2: accepts HOSTBAUD)
  double step_s = 0.005;                             ///< physics / poll period
};

/// Fault injection, applied per packet. Randomness from `seed` (deterministic sequence).
struct FaultConfig {
  double corrupt_fraction = 0.0;        ///< outgoing packets with one bit flipped
  double drop_fraction = 0.0;           ///< outgoing packets not sent
  double garbage_fraction = 0.0;        ///< outgoing packets preceded by 1..16 random bytes
  double input_corrupt_fraction = 0.0;  ///< incoming packets discarded as if corrupted
  std::uint32_t seed = 1;
};

/// Session state of the controller (reference §2).
enum class EmuState { kWait, kSync1, kSync2, kSynced, kOpen };

/// What the emulator saw and did (snapshot).
struct EmulatorStatus {
  EmuState state = EmuState::kWait;
  geometry::Pose2 true_pose;
  double v = 0.0, omega = 0.0;  ///< current (limited) velocities
  bool motors_enabled = false;
  bool stop_button = false;
  bool watchdog_tripped = false;
  bool client_connected = false;  ///< TCP: a client; pty: always true
  int syncs_completed = 0;        ///< SYNC2 replies sent
  int opens = 0, closes = 0;
  int enable_commands = 0, last_enable = -1;
  int stop_commands = 0, vel_commands = 0, rvel_commands = 0;
  int last_vel_mm_s = 0, last_rvel_deg_s = 0;
  int watchdog_trips = 0;
  int host_baud_code = -1;  ///< last HOSTBAUD argument
  std::size_t packets_rx = 0, checksum_failures = 0, sips_sent = 0, packets_dropped = 0;
};

/// The emulated controller. One thread (start/stop); all public methods are thread-safe.
class Emulator {
 public:
  /// `world` null -> UnicycleWorld at the origin.
  explicit Emulator(EmulatorParams params = {}, std::unique_ptr<EmuWorld> world = nullptr);
  ~Emulator();
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;

  /// Creates a pseudo-terminal (raw); returns the slave path for the client (e.g. /dev/pts/5).
  /// Call before start(). @throws std::runtime_error.
  std::string openPty();
  /// Listens on 127.0.0.1:port (0 = any free port), one client at a time; returns the port.
  /// Call before start(). @throws std::runtime_error.
  int listenTcp(int port);
  /// Starts the controller thread. @throws std::logic_error without an endpoint.
  void start();
  /// Stops the thread and closes the endpoint (idempotent).
  void stop();

  /// Replaces the fault configuration (reseeds the fault generator).
  void setFaults(const FaultConfig& faults);
  /// No SIPs for duration_s (commands are still obeyed).
  void stallSips(double duration_s);
  /// Link cut for duration_s: pty: nothing passes either way, the session stays open (as a
  /// pulled cable); TCP: the client is disconnected, the session ends, no accept meanwhile.
  void dropLink(double duration_s);
  /// Sends n random bytes now (outside any packet).
  void injectGarbage(std::size_t n);
  /// Latches (true) or releases the red STOP button; latching disables the motors, which stay
  /// disabled after release until ENABLE 1.
  void setStopButton(bool latched);
  /// Forces STALL_BUMPERS bits in the SIPs (0 = from the world).
  void setStallBumpers(std::uint16_t bits);
  /// Snapshot of the state and counters.
  EmulatorStatus status() const;

 private:
  void run();
  void stepPhysics(double dt);
  void handle(const Packet& packet, double now);
  void handleOpen(const Packet& packet, double now);
  void sendPacket(const Packet& packet);
  void sendRaw(const std::vector<std::uint8_t>& bytes);
  void sendSip(double now);
  void serviceEndpoint(double now);
  void endSession();
  double now() const;

  EmulatorParams params_;
  std::unique_ptr<EmuWorld> world_;
  mutable std::mutex mutex_;
  std::thread thread_;
  std::atomic<bool> running_{false};

  // Endpoint.
  int master_fd_ = -1, slave_keep_fd_ = -1;  // pty
  int listen_fd_ = -1, client_fd_ = -1;      // TCP
  std::string pty_path_;

  // Controller state (under mutex_).
  PacketReceiver receiver_;
  EmulatorStatus status_;
  double v_set_ = 0.0, omega_set_ = 0.0;
  bool sonar_on_ = true;
  double last_rx_s_ = 0.0, next_sip_s_ = 0.0, next_sonar_s_ = 0.0, last_step_s_ = 0.0;
  double sip_stall_until_ = 0.0, link_down_until_ = 0.0;
  int next_sonar_ = 0;
  std::array<int, 8> pending_sonar_mm_{};  ///< -1: no new reading since the last SIP
  geometry::Pose2 odom_origin_;            ///< SETO
  double odom_theta_unwrapped_ = 0.0, last_odom_theta_ = 0.0;
  std::uint16_t forced_bumpers_ = 0;
  bool drop_client_ = false;  ///< dropLink() on TCP: close the client in the thread
  FaultConfig faults_;
  std::mt19937 rng_{1};
};

}  // namespace p3dx::arcos
