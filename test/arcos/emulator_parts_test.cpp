// The emulator's pieces without a link: the SIP encoder (conversion factors, wrapping, flags),
// the controller's session state machine and watchdog, the fault injector's determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string_view>

#include "p3dx/arcos/commands.hpp"
#include "p3dx/arcos/emu_controller.hpp"
#include "p3dx/arcos/emu_faults.hpp"
#include "p3dx/arcos/emu_packets.hpp"

namespace p3dx::arcos {
namespace {

ConversionFactors factorsOf(const char* subclass) {
  return factorsForSubclass(subclass).value();
}

TEST(EmuSipEncoder, PositionsFollowTheDistanceFactorOfTheSubclass) {
  SipInput in;
  in.odometry = {1.0, -0.5, 0.0};
  const Sip sh = encodeSip(in, factorsOf("p3dx-sh"));
  EXPECT_EQ(sh.xpos, 1000);
  EXPECT_EQ(sh.ypos, (-500) & 0x7FFF);  // 15-bit counter
  const Sip old = encodeSip(in, factorsOf("p3dx"));
  EXPECT_EQ(old.xpos, std::lround(1000.0 / 0.485));
  // The driver's odometry reads the same metres back from either.
  EXPECT_NEAR(old.xpos * factorsOf("p3dx").dist_mm_per_unit, 1000.0, 0.5);
}

TEST(EmuSipEncoder, HeadingFollowsTheAngleFactorAndWrapsIntoOneRevolution) {
  SipInput in;
  in.theta_unwrapped = geometry::kPi / 2.0;
  ConversionFactors f = factorsOf("p3dx-sh");
  EXPECT_EQ(encodeSip(in, f).thpos, 1024);  // 4096 units per revolution
  f.angle_rad_per_unit *= 2.0;              // a coarser controller: half the units
  EXPECT_EQ(encodeSip(in, f).thpos, 512);
  in.theta_unwrapped = 2.0 * geometry::kPi + 0.1;  // a full turn later: the same heading
  EXPECT_EQ(encodeSip(in, factorsOf("p3dx-sh")).thpos, std::lround(0.1 / 0.001534));
  in.theta_unwrapped = -geometry::kPi / 2.0 - 2.0 * geometry::kPi;
  EXPECT_EQ(encodeSip(in, factorsOf("p3dx-sh")).thpos, -1024);
}

TEST(EmuSipEncoder, BumperBitsSayWhichRingTouchedAndStallOnlyWhenPushing) {
  EXPECT_EQ(contactStallBumpers({}), 0);
  EXPECT_EQ(contactStallBumpers({true, false, false}), 0x0200);  // a front segment
  EXPECT_EQ(contactStallBumpers({false, true, false}), 0x0002);  // a rear segment
  EXPECT_EQ(contactStallBumpers({false, true, true}), 0x0103);   // and both wheels stalled
  // Decoded by the driver as it decodes a real SIP's word.
  Sip s;
  s.stall_bumpers = contactStallBumpers({false, true, false});
  const robot::RobotState state =
      toRobotState(s, factorsOf("p3dx-sh"), 0.0, {}, robot::RobotState{});
  EXPECT_TRUE(state.bumped);
  EXPECT_TRUE(state.bump_rear);
  EXPECT_FALSE(state.bump_front);
  EXPECT_FALSE(state.stalled);
}

TEST(EmuSipEncoder, WheelSpeedsFlagsAndSonar) {
  SipInput in;
  in.v = 0.3;
  in.omega = 0.2;
  in.motors_enabled = true;
  in.sonar_on = true;
  in.stall_bumpers = contactStallBumpers({true, false, true});
  in.sonar_mm[2] = 1234;
  in.sonar_mm[5] = 400;
  const ConversionFactors f = factorsOf("p3dx-sh");
  const Sip s = encodeSip(in, f);
  EXPECT_EQ(s.type, pkt::kSipMoving);
  EXPECT_EQ(s.left_vel, std::lround(300.0 - 0.2 / f.diff_rad_s_per_mm_s));
  EXPECT_EQ(s.right_vel, std::lround(300.0 + 0.2 / f.diff_rad_s_per_mm_s));
  EXPECT_EQ(s.rotvel, std::lround(0.2 * 180.0 / geometry::kPi * 10.0));
  EXPECT_TRUE(s.motorsEnabled());
  EXPECT_TRUE(s.sonarOn());
  EXPECT_FALSE(s.stopButton());
  EXPECT_TRUE(s.stalled());
  EXPECT_TRUE(s.bumped());
  ASSERT_EQ(s.sonar_count, 2);
  EXPECT_EQ(s.sonar[0].number, 2);
  EXPECT_EQ(s.sonar[0].range, 1234);
  EXPECT_EQ(s.sonar[1].number, 5);
  in.v = in.omega = 0.0;
  EXPECT_EQ(encodeSip(in, f).type, pkt::kSipStopped);
}

/// Feeds one command to the controller at time t; returns its replies.
std::vector<Packet> send(EmuController& c, std::uint8_t command, double t, int value = 0,
                         bool with_value = false) {
  const std::vector<std::uint8_t> bytes =
      with_value ? encodeCommand(command, value) : encodeCommand(command);
  Packet p;
  p.type = bytes[3];
  p.data.assign(bytes.begin() + 4, bytes.end() - 2);
  std::vector<Packet> replies;
  c.onPacket(p, t, replies);
  return replies;
}

TEST(EmuController, HandshakeOpensASessionWithTheMotorsOff) {
  UnicycleWorld world;
  EmuController c({}, world);
  EXPECT_TRUE(send(c, cmd::kSync1, 0.0).empty());  // out of sequence: ignored
  EXPECT_EQ(c.status().state, EmuState::kWait);
  ASSERT_EQ(send(c, cmd::kSync0, 0.0).at(0).type, pkt::kSync0Echo);
  ASSERT_EQ(send(c, cmd::kSync1, 0.0).at(0).type, pkt::kSync1Echo);
  const std::vector<Packet> sync2 = send(c, cmd::kSync2, 0.0);
  RobotIdentity id;
  ASSERT_EQ(sync2.size(), 1u);
  ASSERT_TRUE(parseSync2(sync2[0], id));
  EXPECT_EQ(id.subclass, "p3dx-sh");
  EXPECT_TRUE(send(c, cmd::kOpen, 0.0).empty());
  EXPECT_EQ(c.status().state, EmuState::kOpen);
  EXPECT_FALSE(c.status().motors_enabled);
  EXPECT_FALSE(c.sipDue(0.05));
  EXPECT_TRUE(c.sipDue(0.1));  // one SIP cycle after OPEN
  send(c, cmd::kEnable, 0.1, 1, true);
  EXPECT_TRUE(c.status().motors_enabled);
  send(c, cmd::kClose, 0.2);  // CLOSE = SYNC2 ends the session
  EXPECT_EQ(c.status().state, EmuState::kWait);
  EXPECT_FALSE(c.status().motors_enabled);
  EXPECT_EQ(c.status().closes, 1);
}

// The discs of the SIPs sent between from and to (s), ticking every 5 ms.
std::vector<int> discsReported(EmuController& c, double from, double to) {
  std::vector<int> discs;
  for (double t = from; t < to; t += 0.005) {
    c.tick(t, 0.005);
    if (!c.sipDue(t)) continue;
    Sip s;
    if (!parseSip(c.sip(), s)) ADD_FAILURE() << "a SIP that does not parse";
    for (std::size_t i = 0; i < s.sonar_count; ++i) discs.push_back(s.sonar[i].number);
  }
  return discs;
}

TEST(EmuController, PollingSetsTheFiringSequenceAndAnEmptyOneSilencesTheArray) {
  UnicycleWorld world;
  EmuController c({}, world);
  for (std::uint8_t command : {cmd::kSync0, cmd::kSync1, cmd::kSync2, cmd::kOpen}) {
    send(c, command, 0.0);
  }
  EXPECT_EQ(c.status().sonar_sequence, (robot::SonarSequence{0, 1, 2, 3, 4, 5, 6, 7}));
  const std::vector<int> all = discsReported(c, 0.0, 0.5);
  for (int i = 0; i < 8; ++i) EXPECT_NE(std::find(all.begin(), all.end(), i), all.end()) << i;

  auto polling = [&](std::string_view discs, double t) {
    const std::vector<std::uint8_t> bytes = encodeCommandString(cmd::kPolling, discs);
    Packet p;
    p.type = bytes[3];
    p.data.assign(bytes.begin() + 4, bytes.end() - 2);
    std::vector<Packet> replies;
    c.onPacket(p, t, replies);
  };
  polling("\x04\x05\x07", 0.5);  // discs 4, 5, 7 of the protocol: sonars 3, 4, 6
  EXPECT_EQ(c.status().polling_commands, 1);
  EXPECT_EQ(c.status().sonar_sequence, (robot::SonarSequence{3, 4, 6}));
  const std::vector<int> some = discsReported(c, 0.5, 1.0);
  EXPECT_GE(std::count(some.begin(), some.end(), 3), 3);  // ~12 firings in 0.5 s, one in three
  EXPECT_GE(std::count(some.begin(), some.end(), 6), 3);
  for (int d : some) EXPECT_TRUE(d == 3 || d == 4 || d == 6) << d;

  polling("", 1.0);
  EXPECT_TRUE(c.status().sonar_sequence.empty());
  discsReported(c, 1.0, 1.1);  // what fired before it
  EXPECT_TRUE(discsReported(c, 1.1, 1.6).empty());
}

TEST(EmuController, WatchdogStopsTheRobotAndTheNextPacketRevivesIt) {
  UnicycleWorld world;
  EmulatorParams p;
  p.trans_accel = p.trans_decel = 100.0;  // instant, so the speeds are easy to check
  EmuController c(p, world);
  for (std::uint8_t command : {cmd::kSync0, cmd::kSync1, cmd::kSync2, cmd::kOpen}) {
    send(c, command, 0.0);
  }
  send(c, cmd::kEnable, 0.0, 1, true);
  send(c, cmd::kVel, 0.0, 200, true);
  c.tick(0.1, 0.1);
  EXPECT_DOUBLE_EQ(c.status().v, 0.2);
  c.tick(2.05, 0.1);  // 2.05 s without a client packet
  EXPECT_TRUE(c.status().watchdog_tripped);
  EXPECT_EQ(c.status().watchdog_trips, 1);
  EXPECT_DOUBLE_EQ(c.status().v, 0.0);
  send(c, cmd::kPulse, 2.1);
  c.tick(2.15, 0.05);
  EXPECT_FALSE(c.status().watchdog_tripped);
  EXPECT_DOUBLE_EQ(c.status().v, 0.2);  // the old setpoint again, as the real robot does
}

TEST(EmuController, ConfigPacCarriesTheParameters) {
  EmulatorParams p;
  p.watchdog_s = 1.5;
  const ConfigPac c = configPacFor(p);
  EXPECT_EQ(c.watchdog_ms, 1500);
  EXPECT_EQ(c.sip_cycle_ms, 100);
  EXPECT_EQ(c.autobaud, 2);
  EXPECT_EQ(c.subtype, "p3dx-sh");
}

TEST(FaultInjector, NoFaultsLeaveTheBytesAloneAndASeedRepeatsItsFaults) {
  FaultInjector clean;
  std::vector<std::uint8_t> bytes = encodeCommand(cmd::kVel, 200);
  const std::vector<std::uint8_t> original = bytes;
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(clean.mangleOutgoing(bytes));
    ASSERT_EQ(bytes, original);
    ASSERT_FALSE(clean.discardIncoming());
  }
  FaultConfig f;
  f.corrupt_fraction = f.drop_fraction = f.garbage_fraction = 0.3;
  f.seed = 11;
  FaultInjector a, b;
  a.configure(f);
  b.configure(f);
  int dropped = 0, changed = 0;
  for (int i = 0; i < 200; ++i) {
    std::vector<std::uint8_t> x = original, y = original;
    const bool kept = a.mangleOutgoing(x);
    ASSERT_EQ(kept, b.mangleOutgoing(y));
    ASSERT_EQ(x, y);
    dropped += kept ? 0 : 1;
    changed += kept && x != original ? 1 : 0;
  }
  EXPECT_GT(dropped, 30);
  EXPECT_GT(changed, 30);
}

}  // namespace
}  // namespace p3dx::arcos
