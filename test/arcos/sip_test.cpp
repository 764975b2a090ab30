#include "p3dx/arcos/sip.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "p3dx/arcos/commands.hpp"

namespace p3dx::arcos {
namespace {

TEST(SipOdometry, PositionDeltaWrapsOver0x7FFFBothWays) {
  EXPECT_EQ(positionDelta(0x0005, 0x7FFB), 10);   // forward across the wrap
  EXPECT_EQ(positionDelta(0x7FFB, 0x0005), -10);  // backward across the wrap
  EXPECT_EQ(positionDelta(0x8005, 0xFFFB), 10);   // bit 15 is ignored
  EXPECT_EQ(positionDelta(1000, 900), 100);
  EXPECT_EQ(positionDelta(900, 1000), -100);
}

TEST(SipOdometry, HeadingDeltaIsShortestOf4096) {
  EXPECT_EQ(headingDelta(-2040, 2040), 16);
  EXPECT_EQ(headingDelta(2040, -2040), -16);
  EXPECT_EQ(headingDelta(100, 4000), 196);  // firmware counting 0..4095
  EXPECT_EQ(headingDelta(10, 0), 10);
}

Sip sipAt(std::uint16_t x, std::uint16_t y, std::int16_t th) {
  Sip s;
  s.xpos = x;
  s.ypos = y;
  s.thpos = th;
  return s;
}

TEST(SipOdometry, StartsAtTheFirstSipAndFollowsAcrossTheWrap) {
  const ConversionFactors f = *factorsForSubclass("p3dx-sh");
  SipOdometry odo;
  // The first SIP is the origin even far from the firmware's zero.
  geometry::Pose2 p = odo.update(sipAt(0x7F00, 300, 0), f);
  EXPECT_DOUBLE_EQ(p.x, 0.0);
  EXPECT_DOUBLE_EQ(p.y, 0.0);
  // 0x7F00 + 0x200 wraps to 0x0100: +512 mm in x.
  p = odo.update(sipAt(0x0100, 300, 0), f);
  EXPECT_NEAR(p.x, 0.512, 1e-9);
  // And back again.
  p = odo.update(sipAt(0x7F00, 300, 0), f);
  EXPECT_NEAR(p.x, 0.0, 1e-9);
}

TEST(SipOdometry, DifferencesAreRotatedIntoTheFirstPoseFrame) {
  const ConversionFactors f = *factorsForSubclass("p3dx-sh");
  SipOdometry odo;
  odo.update(sipAt(1000, 1000, 1024), f);                            // firmware heading +90 deg
  const geometry::Pose2 p = odo.update(sipAt(1000, 1500, 1024), f);  // +500 mm firmware y
  EXPECT_NEAR(p.x, 0.5, 1e-4);  // straight ahead in the odometry frame
  EXPECT_NEAR(p.y, 0.0, 1e-4);  // (1024 units x 0.001534 is 90.004 deg)
  EXPECT_NEAR(p.theta, 0.0, 1e-9);
}

TEST(SipOdometry, P3dxSubclassUsesTheOlderDistanceFactor) {
  const ConversionFactors f = *factorsForSubclass("P3DX");
  EXPECT_DOUBLE_EQ(f.dist_mm_per_unit, 0.485);
  SipOdometry odo;
  odo.update(sipAt(0, 0, 0), f);
  EXPECT_NEAR(odo.update(sipAt(1000, 0, 0), f).x, 0.485, 1e-9);
  EXPECT_FALSE(factorsForSubclass("box").has_value());
  EXPECT_FALSE(factorsForSubclass("MobileSim").has_value());
}

TEST(Sip, ParsesFlagsStallBumpersAndVelocities) {
  Sip s;
  s.type = pkt::kSipMoving;
  s.left_vel = -100;
  s.right_vel = 300;
  s.flags = 0x0021;          // motors on, STOP button latched
  s.stall_bumpers = 0x0200;  // a front bumper
  s.rotvel = -125;
  s.sonar_count = 2;
  s.sonar[0] = {7, 5000};
  s.sonar[1] = {12, 321};
  Sip back;
  ASSERT_TRUE(parseSip(makeSip(s), back));
  EXPECT_EQ(back.type, pkt::kSipMoving);
  EXPECT_EQ(back.left_vel, -100);
  EXPECT_EQ(back.right_vel, 300);
  EXPECT_TRUE(back.stopButton());
  EXPECT_TRUE(back.motorsEnabled());
  EXPECT_TRUE(back.bumped());
  EXPECT_FALSE(back.stalled());
  EXPECT_EQ(back.rotvel, -125);
  ASSERT_EQ(back.sonar_count, 2);
  EXPECT_EQ(back.sonar[1].number, 12);
  EXPECT_EQ(back.sonar[1].range, 321);
}

TEST(Sip, ToRobotStateConvertsUnitsAndKeepsTheDiscsTheSipDoesNotCarry) {
  Sip s;
  s.left_vel = 100;
  s.right_vel = 300;
  s.flags = 0x0001;          // motors on
  s.stall_bumpers = 0x0101;  // both wheels stalled
  s.sonar_count = 2;
  s.sonar[0] = {3, 1234};
  s.sonar[1] = {12, 321};  // rear ring: not in RobotState
  ConversionFactors f = factorsForSubclass("p3dx-sh").value();
  robot::RobotState before;
  before.sonar[5] = {2.5, 1.0};
  const geometry::Pose2 odom{1.0, 2.0, 0.5};
  robot::RobotState st = toRobotState(s, f, 7.0, odom, before);
  EXPECT_DOUBLE_EQ(st.stamp_s, 7.0);
  EXPECT_DOUBLE_EQ(st.odom.x, 1.0);
  EXPECT_DOUBLE_EQ(st.v, 0.2);
  EXPECT_DOUBLE_EQ(st.omega, 100.0 * f.diff_rad_s_per_mm_s);  // no ROTVEL: wheel difference
  EXPECT_DOUBLE_EQ(st.sonar[3].range_m, 1.234);
  EXPECT_DOUBLE_EQ(st.sonar[3].stamp_s, 7.0);
  EXPECT_DOUBLE_EQ(st.sonar[5].range_m, 2.5);  // kept with its own stamp
  EXPECT_DOUBLE_EQ(st.sonar[5].stamp_s, 1.0);
  EXPECT_TRUE(st.motors_enabled);
  EXPECT_TRUE(st.stalled);
  EXPECT_FALSE(st.bumped);
  EXPECT_FALSE(st.stop_button);
  s.has_rotvel = true;
  s.rotvel = -125;  // 0.1 deg/s
  f.vel_mm_s_per_unit = 2.0;
  f.range_mm_per_unit = 10.0;
  st = toRobotState(s, f, 8.0, odom, st);
  EXPECT_NEAR(st.omega, -12.5 * geometry::kPi / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(st.v, 0.4);
  EXPECT_DOUBLE_EQ(st.sonar[3].range_m, robot::kSonarMaxRange);  // 12.34 m: capped
}

TEST(Sip, TruncatedPacketsAreRejectedAndTheTailIsOptional) {
  Packet p = makeSip(Sip{});
  // Cut after DIGOUT: still a SIP, without BATTERYX10 / ROTVEL (p2os stops there).
  Packet no_tail = p;
  no_tail.data.resize(19 + 5);
  Sip s;
  ASSERT_TRUE(parseSip(no_tail, s));
  EXPECT_TRUE(s.has_io);
  EXPECT_FALSE(s.has_rotvel);
  // A SIP announcing 3 sonar readings but carrying 2.
  Sip with_sonar;
  with_sonar.sonar_count = 3;
  Packet cut = makeSip(with_sonar);
  cut.data.resize(19 + 6);
  EXPECT_FALSE(parseSip(cut, s));
  Packet wrong_type = p;
  wrong_type.type = 0x20;
  EXPECT_FALSE(parseSip(wrong_type, s));
}

TEST(Sync2, ParsesTheReferenceExample) {
  const std::vector<std::uint8_t> wire{0xFA, 0xFB, 0x1D, 0x02, 'M', 'o', 'b', 'i',  'l',  'e', 'S',
                                       'i',  'm',  0x00, 'P',  'i', 'o', 'n', 'e',  'e',  'r', 0x00,
                                       'p',  '3',  'd',  'x',  '-', 's', 'h', 0x00, 0x06, 0xDA};
  PacketReceiver rx;
  std::vector<Packet> out;
  rx.feed(wire.data(), wire.size(), out);
  ASSERT_EQ(out.size(), 1u);
  RobotIdentity id;
  ASSERT_TRUE(parseSync2(out[0], id));
  EXPECT_EQ(id.name, "MobileSim");
  EXPECT_EQ(id.robot_class, "Pioneer");
  EXPECT_EQ(id.subclass, "p3dx-sh");
  EXPECT_EQ(encodePacket(makeSync2(id)), wire);
}

TEST(ConfigPac, RoundTripsALongPacket) {
  ConfigPac c;
  c.robot_type = "Pioneer";
  c.subtype = "p3dx-sh";
  c.serial = "DX123";
  c.rot_vel_top = 360;
  c.trans_vel_top = 1000;
  c.name = "lab-robot";
  c.sip_cycle_ms = 100;
  c.watchdog_ms = 2000;
  c.autobaud = 2;
  c.firmware_version = "ARCOS 2.0";
  c.lateral[5] = 77;
  const std::vector<std::uint8_t> wire = encodePacket(makeConfigPac(c));
  EXPECT_GT(wire[2], 128);  // a long packet, as the real CONFIGpac (count 0x89)
  PacketReceiver rx;
  std::vector<Packet> out;
  rx.feed(wire.data(), wire.size(), out);
  ASSERT_EQ(out.size(), 1u);
  ConfigPac back;
  ASSERT_TRUE(parseConfigPac(out[0], back));
  EXPECT_EQ(back.subtype, "p3dx-sh");
  EXPECT_EQ(back.trans_vel_top, 1000);
  EXPECT_EQ(back.watchdog_ms, 2000);
  EXPECT_TRUE(back.has_autobaud);
  EXPECT_EQ(back.autobaud, 2);
  EXPECT_EQ(back.firmware_version, "ARCOS 2.0");
  EXPECT_EQ(back.lateral[5], 77);
  // Truncated before WATCHDOG: refused.
  Packet cut = out[0];
  cut.data.resize(40);
  EXPECT_FALSE(parseConfigPac(cut, back));
}

}  // namespace
}  // namespace p3dx::arcos
