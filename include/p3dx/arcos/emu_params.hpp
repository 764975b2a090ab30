#pragma once
/// @file
/// The emulated controller's parameters, session states and status counters (emulator.hpp).

#include <cstddef>
#include <cstdint>

#include "p3dx/arcos/sip.hpp"
#include "p3dx/geometry/pose2.hpp"
#include "p3dx/robot/sonar_sequence.hpp"

namespace p3dx::arcos {

/// Emulator configuration. Units SI unless suffixed.
struct EmulatorParams {
  RobotIdentity identity{"p3dx-emu", "Pioneer", "p3dx-sh"};  ///< SYNC2 reply strings
  double sip_period_s = 0.1;                                 ///< SIP cycle
  double sonar_period_s = 0.040;                             ///< one front disc per period
  /// The front array's firing order until a client's POLLING sets another (the FLASH default
  /// fires 0..7 in turn).
  robot::SonarSequence sonar_sequence = robot::defaultSonarSequence();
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

/// Session state of the controller (docs/arcos.md, "Handshake").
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
  int seta_commands = 0, last_seta = 0;  ///< SETA received, its last argument (mm/s^2, - decel)
  int watchdog_trips = 0;
  int host_baud_code = -1;   ///< last HOSTBAUD argument
  int polling_commands = 0;  ///< POLLING received
  /// The front array's firing order now (params, else the last POLLING's); empty: none fires.
  robot::SonarSequence sonar_sequence;
  std::size_t packets_rx = 0, checksum_failures = 0, sips_sent = 0, packets_dropped = 0;
};

}  // namespace p3dx::arcos
