#pragma once
/// @file
/// What the emulated controller sends, as pure functions: the SIP from the controller's
/// state, the CONFIGpac from its parameters (docs/arcos.md, "SIP" and "CONFIGpac").

#include <array>
#include <cstdint>

#include "p3dx/arcos/emu_params.hpp"
#include "p3dx/arcos/emu_world.hpp"
#include "p3dx/arcos/sip.hpp"
#include "p3dx/geometry/pose2.hpp"

namespace p3dx::arcos {

/// The controller's state a SIP reports. SI units unless suffixed.
struct SipInput {
  geometry::Pose2 odometry;         ///< firmware odometry since the last SETO, in the SETO frame
  double theta_unwrapped = 0.0;     ///< heading since the last SETO, unwrapped (rad)
  double v = 0.0, omega = 0.0;      ///< current velocities (m/s, rad/s)
  bool motors_enabled = false;      ///< FLAGS bit 0
  bool sonar_on = false;            ///< FLAGS bit 1 (the front array)
  bool stop_button = false;         ///< FLAGS bit 5
  std::uint16_t stall_bumpers = 0;  ///< STALL_BUMPERS as sent: stall bits 0/8, bumper bits
  std::array<int, 8> sonar_mm{-1, -1, -1, -1, -1, -1, -1, -1};  ///< new readings; -1: none
};

/// The STALL_BUMPERS bits of a contact: a segment of the front ring (bit 9) or of the rear
/// ring (bit 1) for the half of the body that touches, both wheel stalls (bits 0 and 8) when a
/// motion was cut (docs/arcos.md; the driver decodes bits 9-15 front, 1-7 rear).
std::uint16_t contactStallBumpers(const EmuContact& contact);

/// The SIP for `in`, positions and velocities in the units of `factors` (type 0x33 when moving,
/// 0x32 when not; XPOS/YPOS in their 15 bits; THPOS in [-2048, 2047]; all tail fields).
Sip encodeSip(const SipInput& in, const ConversionFactors& factors);

/// The CONFIGpac the emulated controller answers CONFIG with (identity, SIP cycle, watchdog,
/// velocity and acceleration limits, AUTOBAUD from `params`).
ConfigPac configPacFor(const EmulatorParams& params);

}  // namespace p3dx::arcos
