#include "p3dx/arcos/emu_packets.hpp"

#include <cmath>

#include "p3dx/arcos/commands.hpp"

namespace p3dx::arcos {
namespace {

constexpr double kRadToDeg = 180.0 / geometry::kPi;

std::uint16_t units(double value, double per_unit) {
  return static_cast<std::uint16_t>(std::lround(value / per_unit));
}

/// A heading in units of `angle_rad_per_unit` folded into one revolution of 4096 units.
std::int16_t headingUnits(double theta, double angle_rad_per_unit) {
  long th = std::lround(theta / angle_rad_per_unit) % 4096;
  if (th < -2048) th += 4096;
  if (th >= 2048) th -= 4096;
  return static_cast<std::int16_t>(th);
}

}  // namespace

std::uint16_t contactStallBumpers(const EmuContact& contact) {
  std::uint16_t bits = 0;
  if (contact.stalled) bits |= 0x0101;
  if (contact.front) bits |= 0x0200;
  if (contact.rear) bits |= 0x0002;
  return bits;
}

Sip encodeSip(const SipInput& in, const ConversionFactors& f) {
  Sip s;
  const bool moving = std::abs(in.v) > 1e-4 || std::abs(in.omega) > 1e-4;
  s.type = moving ? pkt::kSipMoving : pkt::kSipStopped;
  s.xpos =
      static_cast<std::uint16_t>(std::lround(in.odometry.x * 1000.0 / f.dist_mm_per_unit) & 0x7FFF);
  s.ypos =
      static_cast<std::uint16_t>(std::lround(in.odometry.y * 1000.0 / f.dist_mm_per_unit) & 0x7FFF);
  s.thpos = headingUnits(in.theta_unwrapped, f.angle_rad_per_unit);
  s.control = s.thpos;
  const double half_diff_mm_s = in.omega / f.diff_rad_s_per_mm_s;
  const double v_mm_s = in.v * 1000.0;
  s.left_vel =
      static_cast<std::int16_t>(std::lround((v_mm_s - half_diff_mm_s) / f.vel_mm_s_per_unit));
  s.right_vel =
      static_cast<std::int16_t>(std::lround((v_mm_s + half_diff_mm_s) / f.vel_mm_s_per_unit));
  s.battery = 130;
  s.battery_x10 = 130;
  s.stall_bumpers = in.stall_bumpers;
  s.flags = static_cast<std::uint16_t>((in.motors_enabled ? 0x01 : 0) | (in.sonar_on ? 0x02 : 0) |
                                       (in.stop_button ? 0x20 : 0));
  s.digin = 0xFF;
  s.digout = 0xFF;
  s.rotvel = static_cast<std::int16_t>(std::lround(in.omega * kRadToDeg * 10.0));
  for (std::size_t i = 0; i < in.sonar_mm.size(); ++i) {
    if (in.sonar_mm[i] >= 0 && s.sonar_count < Sip::kMaxSonar) {
      s.sonar[s.sonar_count++] = {static_cast<std::uint8_t>(i),
                                  units(in.sonar_mm[i], f.range_mm_per_unit)};
    }
  }
  return s;
}

ConfigPac configPacFor(const EmulatorParams& params) {
  auto u16 = [](double v) { return static_cast<std::uint16_t>(v); };
  ConfigPac c;
  c.robot_type = params.identity.robot_class;
  c.subtype = params.identity.subclass;
  c.serial = "EMU0001";
  c.rot_vel_top = 360;
  c.trans_vel_top = 1500;
  c.rot_acc_top = 300;
  c.trans_acc_top = 2000;
  c.pwm_max = 500;
  c.name = params.identity.name;
  c.sip_cycle_ms = static_cast<std::uint8_t>(std::lround(params.sip_period_s * 1000.0));
  c.low_battery = 110;
  c.rev_count = 16570;
  c.watchdog_ms = static_cast<std::uint16_t>(std::lround(params.watchdog_s * 1000.0));
  // STALLVAL, STALLCOUNT, JOYVEL, JOYRVEL, RotVelMax, TransVelMax, RotAccel, RotDecel, RotKP,
  // RotKV, RotKI, TransAccel, TransDecel, TransKP, TransKV, TransKI.
  c.motion = {0,
              0,
              0,
              0,
              u16(params.max_omega * kRadToDeg),
              u16(params.max_v * 1000.0),
              u16(params.rot_accel * kRadToDeg),
              u16(params.rot_decel * kRadToDeg),
              40,
              20,
              0,
              u16(params.trans_accel * 1000.0),
              u16(params.trans_decel * 1000.0),
              40,
              30,
              0};
  c.front_bumps = 5;
  c.sonar_cycle_ms = static_cast<std::uint8_t>(std::lround(params.sonar_period_s * 1000));
  c.autobaud = params.autobaud;
  c.ticks_mm = 128;
  c.firmware_version = "p3dx-emu ARCOS 2.0 emulation";
  return c;
}

}  // namespace p3dx::arcos
