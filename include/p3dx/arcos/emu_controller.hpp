#pragma once
/// @file
/// The emulated P3-DX-SH controller's logic, without I/O or threads: the session state machine
/// (wait / SYNC0-2 / open, where PULSE = SYNC0, OPEN = SYNC1, CLOSE = SYNC2), the commands of an
/// open session, the 2 s watchdog, acceleration limits, sonar firing one front disc per cycle in
/// the POLLING order, and the SIP and CONFIGpac it answers with (docs/arcos.md). Driven by the
/// Emulator's thread with explicit times, so it is testable without a link. Not thread-safe.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "p3dx/arcos/emu_params.hpp"
#include "p3dx/arcos/emu_world.hpp"
#include "p3dx/arcos/packet.hpp"
#include "p3dx/arcos/sip.hpp"

namespace p3dx::arcos {

class EmuController {
 public:
  /// `world` must outlive the controller. Positions and angles in the SIPs use the conversion
  /// factors of `params.identity.subclass` (p3dx-sh's for an unknown one).
  EmuController(EmulatorParams params, EmuWorld& world);

  /// One client packet received at time t (s); the replies are appended to `replies`.
  void onPacket(const Packet& packet, double t, std::vector<Packet>& replies);
  /// Advances to time t by dt: the watchdog, the velocities under the acceleration limits, the
  /// world, and the sonar firing.
  void tick(double t, double dt);
  /// True when a SIP is due at t (the SIP cycle advances); sip() then builds it.
  bool sipDue(double t);
  /// The SIP of the current state; the sonar readings in it are then consumed.
  Packet sip();
  /// Back to the wait state, motors off (CLOSE, or a TCP client that connects or leaves).
  void endSession();

  /// Latches or releases the STOP button (latching disables the motors).
  void setStopButton(bool latched);
  /// Forces the STALL_BUMPERS bits (0 = from the world's contact).
  void setStallBumpers(std::uint16_t bits) { forced_bumpers_ = bits; }
  /// The parameters as the client's SETA / SETV / ... left them.
  const EmulatorParams& params() const { return params_; }
  /// State and counters (the link fields are the Emulator's).
  const EmulatorStatus& status() const { return status_; }

 private:
  void onSyncPacket(std::uint8_t command, double t, std::vector<Packet>& replies);
  void onSessionCommand(const Packet& packet, std::vector<Packet>& replies);
  /// VEL, RVEL, ROTATE, VEL2, STOP, ESTOP; false for another command.
  bool applyMotion(std::uint8_t command, int value);
  /// SETA, SETRA, SETV, SETRV, SETO, SONAR, HOSTBAUD; false for another command.
  bool applySetting(std::uint8_t command, int value);
  void stepMotion(double dt);
  void fireSonar(double t);

  EmulatorParams params_;
  EmuWorld& world_;
  ConversionFactors factors_;
  EmulatorStatus status_;
  double v_set_ = 0.0, omega_set_ = 0.0;
  bool sonar_on_ = true;
  double last_rx_s_ = 0.0, next_sip_s_ = 0.0, next_sonar_s_ = 0.0;
  std::size_t next_sonar_ = 0;             ///< position in status_.sonar_sequence
  std::array<int, 8> pending_sonar_mm_{};  ///< -1: no new reading since the last SIP
  geometry::Pose2 odom_origin_;            ///< SETO
  double odom_theta_unwrapped_ = 0.0, last_odom_theta_ = 0.0;
  std::uint16_t forced_bumpers_ = 0;
};

}  // namespace p3dx::arcos
