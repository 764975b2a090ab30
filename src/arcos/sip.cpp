#include "p3dx/arcos/sip.hpp"

#include <algorithm>
#include <cctype>

#include "p3dx/arcos/commands.hpp"

namespace p3dx::arcos {
namespace {

/// Bounds-checked little-endian reader over a packet's data.
class Reader {
 public:
  explicit Reader(const std::vector<std::uint8_t>& d) : d_(d) {}
  bool u8(std::uint8_t& v) {
    if (pos_ + 1 > d_.size()) return false;
    v = d_[pos_++];
    return true;
  }
  bool u16(std::uint16_t& v) {
    if (pos_ + 2 > d_.size()) return false;
    v = static_cast<std::uint16_t>(d_[pos_] | (d_[pos_ + 1] << 8));
    pos_ += 2;
    return true;
  }
  bool s16(std::int16_t& v) {
    std::uint16_t u = 0;
    if (!u16(u)) return false;
    v = static_cast<std::int16_t>(u);
    return true;
  }
  bool s8(std::int8_t& v) {
    std::uint8_t u = 0;
    if (!u8(u)) return false;
    v = static_cast<std::int8_t>(u);
    return true;
  }
  /// NUL-terminated string; a missing NUL at the very end is accepted.
  bool str(std::string& s) {
    if (pos_ >= d_.size()) return false;
    s.clear();
    while (pos_ < d_.size() && d_[pos_] != 0) s.push_back(static_cast<char>(d_[pos_++]));
    if (pos_ < d_.size()) ++pos_;  // the NUL
    return true;
  }

 private:
  const std::vector<std::uint8_t>& d_;
  std::size_t pos_ = 0;
};

class Writer {
 public:
  void u8(std::uint8_t v) { d.push_back(v); }
  void u16(std::uint16_t v) {
    d.push_back(static_cast<std::uint8_t>(v & 0xFF));
    d.push_back(static_cast<std::uint8_t>(v >> 8));
  }
  void s16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void str(const std::string& s) {
    d.insert(d.end(), s.begin(), s.end());
    d.push_back(0);
  }
  std::vector<std::uint8_t> d;
};

}  // namespace

std::optional<ConversionFactors> factorsForSubclass(std::string_view subclass) {
  std::string lower(subclass);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  ConversionFactors f;
  if (lower == "p3dx-sh") {
    f.dist_mm_per_unit = 1.0;
    return f;
  }
  if (lower == "p3dx") {
    f.dist_mm_per_unit = 0.485;
    return f;
  }
  return std::nullopt;
}

bool parseSync2(const Packet& packet, RobotIdentity& out) {
  if (packet.type != pkt::kSync2Reply) return false;
  Reader r(packet.data);
  RobotIdentity id;
  if (!r.str(id.name) || !r.str(id.robot_class) || !r.str(id.subclass)) return false;
  out = std::move(id);
  return true;
}

Packet makeSync2(const RobotIdentity& identity) {
  Writer w;
  w.str(identity.name);
  w.str(identity.robot_class);
  w.str(identity.subclass);
  return Packet{pkt::kSync2Reply, std::move(w.d)};
}

bool parseSip(const Packet& packet, Sip& out) {
  if (!pkt::isSip(packet.type)) return false;
  Reader r(packet.data);
  Sip s;
  s.type = packet.type;
  if (!r.u16(s.xpos) || !r.u16(s.ypos) || !r.s16(s.thpos) || !r.s16(s.left_vel) ||
      !r.s16(s.right_vel) || !r.u8(s.battery) || !r.u16(s.stall_bumpers) || !r.s16(s.control) ||
      !r.u16(s.flags) || !r.u8(s.compass) || !r.u8(s.sonar_count)) {
    return false;
  }
  const std::size_t n = s.sonar_count;
  for (std::size_t i = 0; i < n; ++i) {
    SipSonar reading;
    if (!r.u8(reading.number) || !r.u16(reading.range)) return false;
    if (i < Sip::kMaxSonar) s.sonar[i] = reading;
  }
  s.sonar_count = static_cast<std::uint8_t>(std::min(n, Sip::kMaxSonar));
  s.has_io =
      r.u8(s.grip_state) && r.u8(s.anport) && r.u8(s.analog) && r.u8(s.digin) && r.u8(s.digout);
  s.has_battery_x10 = s.has_io && r.u16(s.battery_x10);
  s.has_charge_state = s.has_battery_x10 && r.u8(s.charge_state);
  s.has_rotvel = s.has_charge_state && r.s16(s.rotvel);
  out = s;
  return true;
}

Packet makeSip(const Sip& s) {
  Writer w;
  w.u16(s.xpos);
  w.u16(s.ypos);
  w.s16(s.thpos);
  w.s16(s.left_vel);
  w.s16(s.right_vel);
  w.u8(s.battery);
  w.u16(s.stall_bumpers);
  w.s16(s.control);
  w.u16(s.flags);
  w.u8(s.compass);
  const std::size_t n = std::min<std::size_t>(s.sonar_count, Sip::kMaxSonar);
  w.u8(static_cast<std::uint8_t>(n));
  for (std::size_t i = 0; i < n; ++i) {
    w.u8(s.sonar[i].number);
    w.u16(s.sonar[i].range);
  }
  w.u8(s.grip_state);
  w.u8(s.anport);
  w.u8(s.analog);
  w.u8(s.digin);
  w.u8(s.digout);
  w.u16(s.battery_x10);
  w.u8(s.charge_state);
  w.s16(s.rotvel);
  return Packet{s.type, std::move(w.d)};
}

robot::RobotState toRobotState(const Sip& sip, const ConversionFactors& f, double stamp_s,
                               const geometry::Pose2& odom, const robot::RobotState& previous) {
  constexpr double kRadToDeg = 180.0 / geometry::kPi;
  robot::RobotState state = previous;
  state.stamp_s = stamp_s;
  state.odom = odom;
  state.v = 0.5 * (sip.left_vel + sip.right_vel) * f.vel_mm_s_per_unit * 1e-3;
  state.omega = sip.has_rotvel ? sip.rotvel * 0.1 / kRadToDeg
                               : 0.5 * (sip.right_vel - sip.left_vel) * f.vel_mm_s_per_unit *
                                     f.diff_rad_s_per_mm_s;
  for (std::size_t i = 0; i < sip.sonar_count; ++i) {
    const SipSonar& s = sip.sonar[i];
    if (s.number >= robot::kNumFrontSonars) continue;  // rear ring: not in RobotState
    const double range_m = s.range * f.range_mm_per_unit * 1e-3;
    state.sonar[s.number].range_m = std::min(range_m, robot::kSonarMaxRange);
    state.sonar[s.number].stamp_s = stamp_s;
  }
  state.motors_enabled = sip.motorsEnabled();
  state.stop_button = sip.stopButton();
  state.stalled = sip.stalled();
  state.bumped = sip.bumped();
  state.bump_front = (sip.stall_bumpers & 0xFE00) != 0;  // bits 9-15: front bumper segments
  state.bump_rear = (sip.stall_bumpers & 0x00FE) != 0;   // bits 1-7: rear bumper segments
  return state;
}

bool parseConfigPac(const Packet& packet, ConfigPac& out) {
  if (packet.type != pkt::kConfigPac) return false;
  Reader r(packet.data);
  ConfigPac c;
  bool ok = r.str(c.robot_type) && r.str(c.subtype) && r.str(c.serial) && r.u8(c.four_mots) &&
            r.u16(c.rot_vel_top) && r.u16(c.trans_vel_top) && r.u16(c.rot_acc_top) &&
            r.u16(c.trans_acc_top) && r.u16(c.pwm_max) && r.str(c.name) && r.u8(c.sip_cycle_ms) &&
            r.u8(c.host_baud) && r.u8(c.aux1_baud) && r.u16(c.gripper) && r.u16(c.front_sonar) &&
            r.u8(c.rear_sonar) && r.u16(c.low_battery) && r.u16(c.rev_count) &&
            r.u16(c.watchdog_ms);
  if (!ok) return false;
  // Optional remainder, as far as the packet goes.
  bool more = r.u8(c.normal_mpacs);
  for (auto& v : c.motion) more = more && r.u16(v);
  more = more && r.u8(c.front_bumps) && r.u8(c.rear_bumps) && r.u8(c.charger) &&
         r.u8(c.sonar_cycle_ms) && r.u8(c.autobaud);
  c.has_autobaud = more;
  more = more && r.u8(c.has_gyro) && r.s16(c.drift_factor) && r.u8(c.aux2_baud) &&
         r.u8(c.aux3_baud) && r.u16(c.ticks_mm) && r.u16(c.shutdown_volts) &&
         r.str(c.firmware_version) && r.u16(c.gyro_cw) && r.u16(c.gyro_ccw) &&
         r.u8(c.kinematics_delay);
  for (auto& v : c.lateral) more = more && r.u16(v);
  out = std::move(c);
  return true;
}

Packet makeConfigPac(const ConfigPac& c) {
  Writer w;
  w.str(c.robot_type);
  w.str(c.subtype);
  w.str(c.serial);
  w.u8(c.four_mots);
  w.u16(c.rot_vel_top);
  w.u16(c.trans_vel_top);
  w.u16(c.rot_acc_top);
  w.u16(c.trans_acc_top);
  w.u16(c.pwm_max);
  w.str(c.name);
  w.u8(c.sip_cycle_ms);
  w.u8(c.host_baud);
  w.u8(c.aux1_baud);
  w.u16(c.gripper);
  w.u16(c.front_sonar);
  w.u8(c.rear_sonar);
  w.u16(c.low_battery);
  w.u16(c.rev_count);
  w.u16(c.watchdog_ms);
  w.u8(c.normal_mpacs);
  for (auto v : c.motion) w.u16(v);
  w.u8(c.front_bumps);
  w.u8(c.rear_bumps);
  w.u8(c.charger);
  w.u8(c.sonar_cycle_ms);
  w.u8(c.autobaud);
  w.u8(c.has_gyro);
  w.s16(c.drift_factor);
  w.u8(c.aux2_baud);
  w.u8(c.aux3_baud);
  w.u16(c.ticks_mm);
  w.u16(c.shutdown_volts);
  w.str(c.firmware_version);
  w.u16(c.gyro_cw);
  w.u16(c.gyro_ccw);
  w.u8(c.kinematics_delay);
  for (auto v : c.lateral) w.u16(v);
  return Packet{pkt::kConfigPac, std::move(w.d)};
}

int positionDelta(std::uint16_t now, std::uint16_t last) {
  int d = static_cast<int>(now & 0x7FFF) - static_cast<int>(last & 0x7FFF);
  if (d > 0x1000) d -= 0x8000;
  if (d < -0x1000) d += 0x8000;
  return d;
}

int headingDelta(std::int16_t now, std::int16_t last) {
  int d = (static_cast<int>(now) - static_cast<int>(last)) % 4096;
  if (d < 0) d += 4096;
  if (d >= 2048) d -= 4096;
  return d;
}

void SipOdometry::rebase(const geometry::Pose2& continue_from) {
  have_last_ = false;
  base_ = continue_from;
  pose_ = continue_from;
}

geometry::Pose2 SipOdometry::update(const Sip& sip, const ConversionFactors& f) {
  if (!have_last_) {
    encoder_ = {(sip.xpos & 0x7FFF) * f.dist_mm_per_unit * 1e-3,
                (sip.ypos & 0x7FFF) * f.dist_mm_per_unit * 1e-3,
                geometry::wrapAngle(sip.thpos * f.angle_rad_per_unit)};
    encoder_origin_ = encoder_;
    have_last_ = true;
  } else {
    encoder_.x += positionDelta(sip.xpos, last_x_) * f.dist_mm_per_unit * 1e-3;
    encoder_.y += positionDelta(sip.ypos, last_y_) * f.dist_mm_per_unit * 1e-3;
    encoder_.theta += headingDelta(sip.thpos, last_th_) * f.angle_rad_per_unit;
  }
  last_x_ = sip.xpos;
  last_y_ = sip.ypos;
  last_th_ = sip.thpos;
  pose_ = geometry::compose(base_, geometry::between(encoder_origin_, encoder_));
  pose_.theta = geometry::wrapAngle(pose_.theta);
  return pose_;
}

}  // namespace p3dx::arcos
