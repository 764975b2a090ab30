#pragma once
/// @file
/// Server information packets (docs/arcos.md, "SIP", "CONFIGpac", "Conversion factors"): the
/// standard SIP (0x32/0x33) and the robot state it gives, the SYNC2 reply and its conversion
/// factors, the CONFIGpac (0x20), and odometry from successive SIPs.
/// Parsers are pure, bounds-checked and never throw; encoders are used by the emulator.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "p3dx/arcos/packet.hpp"
#include "p3dx/geometry/pose2.hpp"
#include "p3dx/robot/robot_interface.hpp"

namespace p3dx::arcos {

/// Unit conversions chosen from the SYNC2 subclass (docs/arcos.md, "Conversion factors").
struct ConversionFactors {
  double dist_mm_per_unit = 1.0;         ///< DistConvFactor (XPOS/YPOS)
  double vel_mm_s_per_unit = 1.0;        ///< VelConvFactor (L/R VEL)
  double angle_rad_per_unit = 0.001534;  ///< AngleConvFactor (THPOS, 4096 units/rev)
  double range_mm_per_unit = 1.0;        ///< RangeConvFactor (sonar)
  double diff_rad_s_per_mm_s = 0.0056;   ///< DiffConvFactor (omega from the wheel half-difference)
  double vel2_mm_s_per_unit = 20.0;      ///< Vel2Divisor
};

/// Factors for a SYNC2 subclass, case-insensitive: "p3dx-sh" (1.0 mm/unit) or "p3dx" (0.485).
/// std::nullopt for anything else: the caller must refuse the robot.
std::optional<ConversionFactors> factorsForSubclass(std::string_view subclass);

/// The three strings of the SYNC2 reply.
struct RobotIdentity {
  std::string name;
  std::string robot_class;  ///< "Pioneer"
  std::string subclass;     ///< "p3dx-sh", "p3dx", ...
};

/// Parses a SYNC2 reply (type 0x02, three NUL-terminated strings; a missing last NUL is
/// tolerated). False when the type is wrong or fewer than three strings are present.
bool parseSync2(const Packet& packet, RobotIdentity& out);
/// Builds a SYNC2 reply packet.
Packet makeSync2(const RobotIdentity& identity);

/// One sonar reading of a SIP.
struct SipSonar {
  std::uint8_t number = 0;  ///< 0..31
  std::uint16_t range = 0;  ///< raw units (x RangeConvFactor -> mm)
};

/// The standard SIP, raw fields in wire order (docs/arcos.md, "SIP"). Optional tail fields carry
/// a has_ flag.
struct Sip {
  static constexpr std::size_t kMaxSonar = 32;  ///< more readings than this are ignored

  std::uint8_t type = 0x32;
  std::uint16_t xpos = 0;  ///< low 15 bits meaningful
  std::uint16_t ypos = 0;
  std::int16_t thpos = 0;  ///< 4096 units / revolution
  std::int16_t left_vel = 0;
  std::int16_t right_vel = 0;
  std::uint8_t battery = 0;  ///< 0.1 V
  std::uint16_t stall_bumpers = 0;
  std::int16_t control = 0;
  std::uint16_t flags = 0;
  std::uint8_t compass = 0;
  std::uint8_t sonar_count = 0;  ///< entries used in `sonar`
  std::array<SipSonar, kMaxSonar> sonar{};
  bool has_io = false;  ///< GRIP_STATE .. DIGOUT present
  std::uint8_t grip_state = 0, anport = 0, analog = 0, digin = 0, digout = 0;
  bool has_battery_x10 = false;
  std::uint16_t battery_x10 = 0;
  bool has_charge_state = false;
  std::uint8_t charge_state = 0;
  bool has_rotvel = false;
  std::int16_t rotvel = 0;  ///< 0.1 deg/s

  bool motorsEnabled() const { return flags & 0x0001; }
  bool sonarOn() const { return flags & 0x001E; }
  bool stopButton() const { return flags & 0x0020; }       ///< FLAGS bit 5
  bool stalled() const { return stall_bumpers & 0x0101; }  ///< bit 0 left, bit 8 right
  bool bumped() const { return stall_bumpers & 0xFEFE; }   ///< rear bits 1-7, front 9-15
};

/// Parses a standard SIP (types 0x30..0x34) from a packet. False when the type is not a SIP
/// or the packet is shorter than its mandatory part (through the sonar readings it announces).
/// Never reads past packet.data.
bool parseSip(const Packet& packet, Sip& out);
/// Encodes a SIP through ROTVEL (the tail flags are ignored: all tail fields are written).
Packet makeSip(const Sip& sip);

/// The robot state after one SIP, in SI units (docs/arcos.md, "SIP"): `previous` with the
/// stamp, the odometry pose `odom` (SipOdometry integrates it), v from the mean wheel speed,
/// omega from ROTVEL (else from the wheel half-difference), the front sonar readings the SIP
/// carries (each stamped; the others keep their last value; rear discs are dropped), and the
/// motor, STOP button, stall and bumper flags. Pure.
robot::RobotState toRobotState(const Sip& sip, const ConversionFactors& factors, double stamp_s,
                               const geometry::Pose2& odom, const robot::RobotState& previous);

/// CONFIGpac (0x20) fields the driver uses, plus the leading identity strings.
struct ConfigPac {
  std::string robot_type, subtype, serial;
  std::uint8_t four_mots = 0;
  std::uint16_t rot_vel_top = 0, trans_vel_top = 0, rot_acc_top = 0, trans_acc_top = 0, pwm_max = 0;
  std::string name;
  std::uint8_t sip_cycle_ms = 100, host_baud = 0, aux1_baud = 0;
  std::uint16_t gripper = 0, front_sonar = 0;
  std::uint8_t rear_sonar = 0;
  std::uint16_t low_battery = 0, rev_count = 0, watchdog_ms = 2000;
  std::uint8_t normal_mpacs = 0;
  /// STALLVAL .. TransKI in wire order (16 uint16 values).
  std::array<std::uint16_t, 16> motion{};
  std::uint8_t front_bumps = 0, rear_bumps = 0, charger = 0, sonar_cycle_ms = 40, autobaud = 0,
               has_gyro = 0;
  bool has_autobaud = false;  ///< the packet reached AUTOBAUD
  std::int16_t drift_factor = 0;
  std::uint8_t aux2_baud = 0, aux3_baud = 0;
  std::uint16_t ticks_mm = 0, shutdown_volts = 0;
  std::string firmware_version;
  std::uint16_t gyro_cw = 0, gyro_ccw = 0;
  std::uint8_t kinematics_delay = 0;
  std::array<std::uint16_t, 6> lateral{};  ///< LatVelTop .. ChargeThreshold
};

/// Parses a CONFIGpac. True when the packet reached at least WATCHDOG; later fields are
/// filled as far as the packet goes. Never reads past the data.
bool parseConfigPac(const Packet& packet, ConfigPac& out);
/// Encodes a CONFIGpac through ChargeThreshold (as Sim does).
Packet makeConfigPac(const ConfigPac& config);

/// Signed difference of two 15-bit position counters, ARIA's rule: d = now - last; d > 0x1000
/// -> d - 0x8000; d < -0x1000 -> d + 0x8000. Inputs are masked to 15 bits.
int positionDelta(std::uint16_t now, std::uint16_t last);
/// Shortest signed difference of two headings in 4096ths of a revolution, in [-2048, 2047].
int headingDelta(std::int16_t now, std::int16_t last);

/// Odometry from successive SIPs: the first SIP is the origin (0, 0, 0); later SIPs add their
/// differences, rotated into the frame of that first pose. Pure state machine; not thread-safe.
class SipOdometry {
 public:
  /// Forget the origin: the next update() restarts at `continue_from` (default origin).
  void rebase(const geometry::Pose2& continue_from = {});
  /// Integrates one SIP; returns the pose in the odometry frame (m, rad).
  geometry::Pose2 update(const Sip& sip, const ConversionFactors& factors);
  /// The current pose.
  const geometry::Pose2& pose() const { return pose_; }

 private:
  bool have_last_ = false;
  std::uint16_t last_x_ = 0, last_y_ = 0;
  std::int16_t last_th_ = 0;
  geometry::Pose2 encoder_;  ///< firmware frame, unwrapped, since the first SIP (m, rad)
  geometry::Pose2 encoder_origin_;
  geometry::Pose2 base_;  ///< odometry pose the first SIP maps to
  geometry::Pose2 pose_;
};

}  // namespace p3dx::arcos
