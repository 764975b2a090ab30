#pragma once
/// @file
/// The Pioneer P3-DX over ARCOS: robot::RobotInterface on a serial port or TCP
/// (docs/arcos.md, "Handshake" to "Watchdog"). An I/O thread owns the link; read()/write() only
/// exchange snapshots under a mutex and never block on the port.
///
/// Construction (the daemon's `driver: serial` / `driver: tcp`):
/// @code
///   p3dx::arcos::DriverParams p;           // defaults: serial /dev/ttyUSB0 @ 9600
///   p.link = p3dx::arcos::LinkKind::kTcp;  // or kSerial with p.serial_port / p.serial_baud
///   p.tcp_host = "127.0.0.1"; p.tcp_port = 8101;
///   p3dx::robot::SteadyClock clock;
///   p3dx::arcos::ArcosRobot robot(p, clock);  // clock must outlive robot
///   robot.configure(); robot.activate(); ... robot.deactivate();
/// @endcode

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "p3dx/arcos/handshake.hpp"
#include "p3dx/arcos/sip.hpp"
#include "p3dx/arcos/transport.hpp"
#include "p3dx/robot/clock.hpp"
#include "p3dx/robot/robot_interface.hpp"
#include "p3dx/robot/sonar_sequence.hpp"

namespace p3dx::arcos {

/// Which byte link the driver uses.
enum class LinkKind { kSerial, kTcp };

/// Driver configuration (daemon keys: serial.port, serial.baud, tcp.host, tcp.port).
struct DriverParams {
  LinkKind link = LinkKind::kSerial;
  std::string serial_port = "/dev/ttyUSB0";  ///< serial.port
  int serial_baud = 9600;                    ///< serial.baud: the robot's start rate
  /// After CONFIGpac, switch to this rate via HOSTBAUD when AUTOBAUD == 2 (serial only,
  /// 0 = never). Reverts when the robot is silent 0.9 s after the switch.
  int switch_baud = 38400;
  std::string tcp_host = "127.0.0.1";  ///< tcp.host
  int tcp_port = 8101;                 ///< tcp.port
  double sync_timeout_s = 1.0;         ///< wait per handshake step (ARIA: 1 s)
  int sync_attempts = 8;               ///< handshake packets before one connect attempt fails
  double config_timeout_s = 1.0;       ///< wait for CONFIGpac (missing CONFIGpac is not fatal)
  double sip_timeout_s = 0.3;          ///< no SIP for this long -> read() returns kError
  /// No SIP for this long -> the link is closed and re-established in the background.
  double link_timeout_s = 1.0;
  double reconnect_delay_s = 0.25;  ///< pause between background connect attempts
  bool auto_reconnect = true;       ///< reconnect in the background after a link loss
  double refresh_period_s = 0.4;    ///< resend VEL+RVEL at least this often (< 2 s watchdog)
  double min_send_period_s = 0.05;  ///< at most one VEL+RVEL pair per this period
  /// The control loop's heartbeat: no write() for this long -> the I/O thread commands zero
  /// velocity itself, and keeps doing so until write() is called again (a hung or dead loop
  /// never leaves the robot on its last command). Three periods of a 10 Hz loop.
  double command_timeout_s = 0.3;
  bool enable_sonar = true;  ///< send SONAR 1 after ENABLE
  /// The front array's firing order (robot.sonar_sequence, 0..7), sent as POLLING (discs 1..8
  /// on the wire) after SONAR 1: a controller keeps the order a previous client set.
  robot::SonarSequence sonar_sequence = robot::defaultSonarSequence();
  double max_v = 1.5;      ///< m/s, commands are clamped to this
  double max_omega = 5.2;  ///< rad/s (~300 deg/s), commands are clamped to this
  /// Optional stop request from outside (e.g. the daemon's SIGTERM flag; it must outlive the
  /// robot): while true, a connect in progress is abandoned within ~20 ms, so activate() and
  /// background reconnects give up at once. A running session is left to deactivate().
  const std::atomic<bool>* stop_request = nullptr;
};

/// Checks the parameters. @throws std::invalid_argument naming the key and the bad value.
void validate(const DriverParams& params);

/// The link's counters since construction, for the daemon's status and run summary.
struct LinkStats {
  int connects = 0;                       ///< successful handshakes (1 after activate)
  std::size_t link_losses = 0;            ///< sessions ended by a failed or silent link
  std::size_t sips = 0;                   ///< SIPs parsed
  std::size_t checksum_failures = 0;      ///< framed packets dropped for a bad checksum
  std::size_t resyncs = 0;                ///< times the receiver lost framing and found it again
  std::size_t bytes_skipped = 0;          ///< bytes dropped while resynchronising
  std::size_t stale_sessions_closed = 0;  ///< SYNC0 answered by a SIP -> CLOSE sent
};

/// Link and protocol counters, identity and errors, for logs and tests.
struct DriverDiagnostics : LinkStats {
  bool connected = false;  ///< handshake done and SIPs flowing
  int baud = 0;            ///< current line speed (serial), 0 for TCP
  RobotIdentity identity;  ///< from SYNC2
  std::optional<ConfigPac> config;
  std::string last_error;  ///< last connect / link failure, "" when none
};

/// The ARCOS driver. Thread model: one internal I/O thread (started by activate, joined by
/// deactivate / the destructor); every public method may be called from any one other thread.
class ArcosRobot final : public robot::RobotInterface {
 public:
  /// Uses the transport DriverParams selects. `clock` stamps the state (the loop's clock) and
  /// must outlive the robot; time-outs use CLOCK_MONOTONIC. @throws std::invalid_argument.
  ArcosRobot(DriverParams params, const robot::Clock& clock);
  /// As above with an explicit transport (tests, exotic links).
  ArcosRobot(DriverParams params, const robot::Clock& clock, std::unique_ptr<Transport> transport);
  ~ArcosRobot() override;
  ArcosRobot(const ArcosRobot&) = delete;
  ArcosRobot& operator=(const ArcosRobot&) = delete;

  /// Opens the link. kError (message in diagnostics().last_error) when it cannot be opened.
  robot::Status configure() override;
  /// SYNC0/1/2 (closing a stale session), subclass check, OPEN, ENABLE 1, SONAR 1, CONFIG,
  /// optional baud switch; starts the I/O thread. Blocks until connected or failed.
  /// kError for an unknown subclass ("refusing to drive it") or when the robot does not answer.
  robot::Status activate() override;
  /// Latest state. kNotReady before the first SIP, kError when the last SIP is older than
  /// sip_timeout_s or the link is down (the state then holds the last known values).
  /// Non-blocking, real-time safe.
  robot::Status read(robot::RobotState& state) override;
  /// Stores the command for the I/O thread (clamped to max_v / max_omega). kError while the
  /// link is down (the robot is being stopped). Non-blocking, real-time safe.
  robot::Status write(const robot::VelocityCommand& command) override;
  /// VEL 0 + RVEL 0, STOP, ENABLE 0, CLOSE, then closes the link and joins the thread.
  robot::Status deactivate() override;
  /// "serial:/dev/ttyUSB0@9600" or "tcp:127.0.0.1:8101".
  std::string name() const override;
  /// The last connect / link failure (diagnostics().last_error), "" when none.
  std::string lastError() const override;

  /// Counters and identity (copy under the mutex).
  DriverDiagnostics diagnostics() const;
  /// The counters alone (copy under the mutex); cheap enough for every status message.
  LinkStats linkStats() const;

 private:
  enum class ConnectResult { kOk, kRetry, kFatal, kStopped };

  void ioThread();
  ConnectResult connect();
  ConnectResult handshake();
  bool perform(const HandshakeAction& action);
  /// Feeds what arrives to `hs` until its await ends; `next` gets its next actions. A result
  /// only when the handshake cannot go on (link failure, stop request).
  std::optional<ConnectResult> awaitReply(SyncHandshake& hs, double timeout_s,
                                          std::vector<HandshakeAction>& next);
  void closeAtEveryBaud();
  void drain(double seconds);
  void noteStaleSession();
  ConnectResult stoppedDuring(const std::string& phase);
  /// The command to send now: the loop's, or zero on stale data or a silent loop.
  robot::VelocityCommand commandTarget(double now, double& since_sip) const;
  void refreshCommand(double now, const robot::VelocityCommand& target);
  void runSession();
  void shutdownSession();
  void maybeSwitchBaud(const ConfigPac& config);
  bool send(const std::vector<std::uint8_t>& bytes);
  /// One read of up to timeout_s into packets_ (counters updated); false when the link failed.
  bool receive(double timeout_s);
  /// Reads for up to timeout_s, handling every packet (SIPs update the state); returns the
  /// first packet matching `want` (if given) in `match`.
  bool pump(double timeout_s, int want, Packet* match);
  void handlePacket(const Packet& packet);
  void sendCommand(double v, double omega);
  double monotonic() const;
  void setError(const std::string& message);
  bool stopping() const { return stop_.load(); }
  /// stopping() or the external stop request.
  bool connectAborted() const;

  const DriverParams params_;
  const robot::Clock& clock_;
  std::unique_ptr<Transport> transport_;
  const int start_baud_;
  std::string name_;  ///< fixed at construction (name() is called from other threads)

  // I/O thread only.
  PacketReceiver receiver_;
  SipOdometry odometry_;
  ConversionFactors factors_;
  std::vector<Packet> packets_;
  double last_sent_s_ = -1e9;
  double last_any_sent_s_ = -1e9;
  int last_v_mm_s_ = 0, last_rvel_deg_s_ = 0;
  bool sent_once_ = false;
  // The robot's own deceleration and the most SETA may ask (its CONFIGpac's TransDecel and
  // TransAccTop, else the P3-DX-SH's), and the decel the last SETA asked for (-1: none this
  // session, the robot's own), mm/s^2.
  int own_decel_mm_ = static_cast<int>(robot::kTransDecel * 1000.0);
  int decel_top_mm_ = static_cast<int>(robot::kTransAccTop * 1000.0);
  int last_decel_mm_ = -1;

  // Shared, under mutex_.
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  robot::RobotState state_;
  bool have_sip_ = false;
  double last_sip_mono_s_ = 0.0;
  bool link_up_ = false;
  robot::VelocityCommand command_;
  double command_mono_s_ = -1e9;
  DriverDiagnostics diag_;
  enum class Phase { kIdle, kConnecting, kRunning, kFailed };
  Phase phase_ = Phase::kIdle;

  std::atomic<bool> stop_{false};
  std::thread thread_;
  bool configured_ = false;
};

}  // namespace p3dx::arcos
