// The ARCOS driver against the emulator over a pseudo-terminal (and once over TCP), in real
// time. Each test is a few seconds at most.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <thread>

#include "p3dx/arcos/arcos_robot.hpp"
#include "p3dx/arcos/commands.hpp"
#include "p3dx/arcos/emulator.hpp"

namespace p3dx::arcos {
namespace {

using robot::Status;

double monoNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool waitFor(const std::function<bool()>& pred, double timeout_s) {
  const double until = monoNow() + timeout_s;
  while (monoNow() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred();
}

EmulatorParams snappyRobot() {
  EmulatorParams p;
  p.trans_accel = p.trans_decel = 5.0;  // near-instant, so the path is a clean arc
  p.rot_accel = p.rot_decel = 20.0;
  return p;
}

DriverParams testDriver() {
  DriverParams d;
  d.sync_timeout_s = 0.3;
  d.reconnect_delay_s = 0.1;
  d.config_timeout_s = 0.5;
  return d;
}

/// An emulator on a pty and a driver on its slave side.
struct Rig {
  explicit Rig(EmulatorParams ep = snappyRobot(), DriverParams dp = testDriver()) : emu(ep) {
    dp.link = LinkKind::kSerial;
    dp.serial_port = port = emu.openPty();
    emu.start();
    driver = std::make_unique<ArcosRobot>(dp, clock);
  }
  bool up() {
    return driver->configure() == Status::kOk && driver->activate() == Status::kOk &&
           waitFor([&] { return driver->read(state) == Status::kOk; }, 1.0);
  }
  /// Commands `cmd` at 20 Hz for duration_s like the daemon's loop (stop on kError);
  /// returns the number of kError reads.
  int drive(const robot::VelocityCommand& cmd, double duration_s,
            const std::function<bool()>& done = nullptr) {
    int errors = 0;
    const double until = monoNow() + duration_s;
    while (monoNow() < until) {
      if (driver->read(state) == Status::kOk) {
        driver->write(cmd);
      } else {
        ++errors;
        driver->write({});
      }
      if (done && done()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return errors;
  }

  robot::SteadyClock clock;
  Emulator emu;
  std::string port;
  std::unique_ptr<ArcosRobot> driver;
  robot::RobotState state;
};

TEST(ArcosDriver, HandshakeEnablesMotorsAndReadsTheRobot) {
  Rig rig;
  const double t0 = monoNow();
  ASSERT_TRUE(rig.up()) << rig.driver->diagnostics().last_error;
  std::printf("configure + activate + first SIP: %.0f ms\n", (monoNow() - t0) * 1000.0);
  const EmulatorStatus st = rig.emu.status();
  EXPECT_EQ(st.state, EmuState::kOpen);
  EXPECT_EQ(st.syncs_completed, 1);
  EXPECT_EQ(st.opens, 1);
  EXPECT_EQ(st.last_enable, 1);
  EXPECT_TRUE(st.motors_enabled);
  EXPECT_EQ(st.host_baud_code, 2);  // AUTOBAUD 2 -> switched to 38400
  const DriverDiagnostics d = rig.driver->diagnostics();
  EXPECT_TRUE(d.connected);
  EXPECT_EQ(d.identity.robot_class, "Pioneer");
  EXPECT_EQ(d.identity.subclass, "p3dx-sh");
  ASSERT_TRUE(d.config.has_value());
  EXPECT_EQ(d.config->watchdog_ms, 2000);
  EXPECT_EQ(d.baud, 38400);
  EXPECT_TRUE(rig.state.motors_enabled);
  EXPECT_FALSE(rig.state.stop_button);
  EXPECT_NEAR(rig.state.odom.x, 0.0, 1e-9);
  // Sonar: a few discs per SIP, all eight within 0.32 s + a SIP; no walls -> no echo.
  ASSERT_TRUE(waitFor(
      [&] {
        rig.driver->read(rig.state);
        for (const auto& s : rig.state.sonar)
          if (s.stamp_s < 0) return false;
        return true;
      },
      1.0));
  EXPECT_DOUBLE_EQ(rig.state.sonar[3].range_m, robot::kSonarMaxRange);
  // Bumper bits reach the state.
  rig.emu.setStallBumpers(0x0200);
  EXPECT_TRUE(
      waitFor([&] { return rig.driver->read(rig.state) == Status::kOk && rig.state.bumped; }, 0.5));
  EXPECT_FALSE(rig.state.stalled);
  rig.emu.setStallBumpers(0x0001);
  EXPECT_TRUE(waitFor(
      [&] { return rig.driver->read(rig.state) == Status::kOk && rig.state.stalled; }, 0.5));
}

TEST(ArcosDriver, ShortDriveFollowsTheCommandedArcAndShutsDownCleanly) {
  Rig rig;
  ASSERT_TRUE(rig.up());
  const robot::VelocityCommand cmd{0.3, 0.2};
  EXPECT_EQ(rig.drive(cmd, 2.0), 0);
  const robot::RobotState moving = rig.state;
  EXPECT_NEAR(moving.v, 0.3, 0.01);
  EXPECT_NEAR(moving.omega, 11.0 * geometry::kPi / 180.0, 0.01);  // RVEL is whole deg/s
  EXPECT_EQ(rig.emu.status().last_vel_mm_s, 300);
  EXPECT_EQ(rig.emu.status().last_rvel_deg_s, 11);
  rig.drive({}, 0.4);
  ASSERT_TRUE(waitFor([&] { return std::abs(rig.emu.status().v) < 1e-9; }, 1.0));
  rig.drive({}, 0.2);  // the last SIP after the stop

  // The emulator's true pose lies on the arc of radius v / omega through the origin.
  const EmulatorStatus st = rig.emu.status();
  const double w = 11.0 * geometry::kPi / 180.0;
  const double th = st.true_pose.theta;
  EXPECT_NEAR(th / w, 2.0, 0.3);  // about the 2 s commanded
  EXPECT_NEAR(st.true_pose.x, 0.3 / w * std::sin(th), 0.02);
  EXPECT_NEAR(st.true_pose.y, 0.3 / w * (1.0 - std::cos(th)), 0.02);
  // The driver's odometry (from differenced XPOS/YPOS/THPOS) agrees with the truth.
  EXPECT_NEAR(rig.state.odom.x, st.true_pose.x, 0.005);
  EXPECT_NEAR(rig.state.odom.y, st.true_pose.y, 0.005);
  EXPECT_NEAR(rig.state.odom.theta, th, 0.005);

  EXPECT_EQ(rig.driver->deactivate(), Status::kOk);
  const EmulatorStatus end = rig.emu.status();
  EXPECT_EQ(end.state, EmuState::kWait);  // saw CLOSE
  EXPECT_EQ(end.closes, 1);
  EXPECT_GE(end.stop_commands, 1);
  EXPECT_EQ(end.last_enable, 0);
  EXPECT_EQ(end.last_vel_mm_s, 0);
  EXPECT_FALSE(end.motors_enabled);
  EXPECT_EQ(end.watchdog_trips, 0);  // the refresh kept it fed
}

TEST(ArcosDriver, ReadReportsErrorSoonAfterASipStallAndRecovers) {
  Rig rig;
  ASSERT_TRUE(rig.up());
  rig.drive({0.2, 0.0}, 0.5);
  rig.emu.stallSips(1.5);
  const double t0 = monoNow();
  double t_error = -1.0;
  while (monoNow() - t0 < 1.0) {
    if (rig.driver->read(rig.state) == Status::kError) {
      t_error = monoNow() - t0;
      break;
    }
    rig.driver->write({0.2, 0.0});
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_GT(t_error, 0.0) << "no kError during a SIP stall";
  RecordProperty("stall_to_error_ms", static_cast<int>(t_error * 1000.0));
  std::printf("SIP stall -> read() kError after %.0f ms\n", t_error * 1000.0);
  // 300 ms after the last SIP; the last SIP is at most one cycle (100 ms) before the stall.
  EXPECT_LT(t_error, 0.3 + 0.1 + 0.25);
  // The driver zeroes the robot's setpoint itself while the data is stale.
  EXPECT_TRUE(waitFor([&] { return rig.emu.status().last_vel_mm_s == 0; }, 0.5));
  // Recovery: a fresh session (the stale one is closed) and data again.
  EXPECT_TRUE(waitFor([&] { return rig.driver->read(rig.state) == Status::kOk; }, 6.0));
  std::printf("stall of 1.5 s -> data again %.0f ms after the stall began\n",
              (monoNow() - t0) * 1000.0);
  EXPECT_GE(rig.driver->diagnostics().connects, 2);
}

TEST(ArcosDriver, ReconnectsAfterADroppedLinkAndTheWatchdogStopsTheRobot) {
  Rig rig;
  ASSERT_TRUE(rig.up());
  rig.drive({0.2, 0.0}, 0.5);
  rig.emu.dropLink(2.4);  // longer than the 2 s watchdog
  EXPECT_TRUE(waitFor([&] { return rig.driver->read(rig.state) == Status::kError; }, 0.6));
  EXPECT_TRUE(waitFor([&] { return rig.emu.status().watchdog_trips == 1; }, 2.6));
  // Stopped by its own watchdog (decelerating at 5 m/s^2 from 0.2 m/s).
  EXPECT_TRUE(waitFor([&] { return rig.emu.status().v == 0.0; }, 0.2));
  // When the cable is back the robot must not re-accelerate to its old 0.2 m/s setpoint
  // (the driver's STOP precedes its SYNC0, which the open session takes as a PULSE).
  double max_v = 0.0;
  EXPECT_TRUE(waitFor(
      [&] {
        max_v = std::max(max_v, std::abs(rig.emu.status().v));
        return rig.driver->read(rig.state) == Status::kOk;
      },
      6.0));
  EXPECT_LT(max_v, 0.02);
  const DriverDiagnostics d = rig.driver->diagnostics();
  EXPECT_GE(d.connects, 2);
  EXPECT_GE(d.stale_sessions_closed, 1u);  // the cut left the robot's session open
  EXPECT_EQ(rig.emu.status().syncs_completed, 2);
  // Driving works again on the new session.
  rig.drive({0.2, 0.0}, 0.5);
  EXPECT_EQ(rig.emu.status().last_vel_mm_s, 200);
}

TEST(ArcosDriver, ClosesAStaleSessionLeftByACrashedClient) {
  Emulator emu(snappyRobot());
  const std::string path = emu.openPty();
  emu.start();
  {  // A client that opens a session and vanishes without CLOSE.
    SerialTransport raw(path, 9600);
    std::string err;
    ASSERT_TRUE(raw.open(err)) << err;
    for (std::uint8_t c : {cmd::kSync0, cmd::kSync1, cmd::kSync2, cmd::kOpen}) {
      const auto b = encodeCommand(c);
      ASSERT_TRUE(raw.write(b.data(), b.size()));
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  ASSERT_TRUE(waitFor([&] { return emu.status().state == EmuState::kOpen; }, 1.0));
  robot::SteadyClock clock;
  DriverParams dp = testDriver();
  dp.serial_port = path;
  ArcosRobot driver(dp, clock);
  ASSERT_EQ(driver.configure(), Status::kOk);
  ASSERT_EQ(driver.activate(), Status::kOk) << driver.diagnostics().last_error;
  EXPECT_GE(driver.diagnostics().stale_sessions_closed, 1u);
  EXPECT_EQ(emu.status().syncs_completed, 2);
}

TEST(ArcosDriver, DriveCompletesWithTenPercentCorruptedPackets) {
  Rig rig;
  ASSERT_TRUE(rig.up());
  FaultConfig f;
  f.corrupt_fraction = 0.10;
  f.input_corrupt_fraction = 0.10;
  f.garbage_fraction = 0.05;
  f.seed = 7;
  rig.emu.setFaults(f);
  rig.drive({0.3, 0.0}, 6.0, [&] { return rig.state.odom.x >= 0.6; });
  rig.drive({}, 0.5);
  ASSERT_TRUE(waitFor([&] { return std::abs(rig.emu.status().v) < 1e-9; }, 1.0));
  rig.drive({}, 0.3);
  const EmulatorStatus st = rig.emu.status();
  EXPECT_GE(st.true_pose.x, 0.6);
  EXPECT_LT(st.true_pose.x, 0.8);
  EXPECT_NEAR(rig.state.odom.x, st.true_pose.x, 0.01);
  EXPECT_GT(rig.driver->diagnostics().checksum_failures, 0u);
  EXPECT_GT(st.checksum_failures, 0u);
  EXPECT_EQ(rig.driver->read(rig.state), Status::kOk);
}

TEST(ArcosDriver, RefusesAnUnknownSubclass) {
  EmulatorParams ep = snappyRobot();
  ep.identity.subclass = "box";
  Rig rig(ep);
  ASSERT_EQ(rig.driver->configure(), Status::kOk);
  EXPECT_EQ(rig.driver->activate(), Status::kError);
  const std::string err = rig.driver->diagnostics().last_error;
  EXPECT_NE(err.find("'box'"), std::string::npos) << err;
  EXPECT_NE(err.find("refusing"), std::string::npos) << err;
  EXPECT_EQ(rig.emu.status().opens, 0);
}

TEST(ArcosDriver, ReportsALatchedStopButton) {
  Rig rig;
  rig.emu.setStopButton(true);
  ASSERT_TRUE(rig.up());
  EXPECT_TRUE(rig.state.stop_button);
  EXPECT_FALSE(rig.state.motors_enabled);
  rig.drive({0.3, 0.0}, 0.3);
  EXPECT_FALSE(rig.emu.status().motors_enabled);
  EXPECT_DOUBLE_EQ(rig.emu.status().v, 0.0);
}

TEST(ArcosDriver, SpeaksTcpLikeMobileSim) {
  Emulator emu(snappyRobot());
  const int port = emu.listenTcp(0);
  emu.start();
  robot::SteadyClock clock;
  DriverParams dp = testDriver();
  dp.link = LinkKind::kTcp;
  dp.tcp_port = port;
  ArcosRobot driver(dp, clock);
  EXPECT_EQ(driver.name(), "tcp:127.0.0.1:" + std::to_string(port));
  ASSERT_EQ(driver.configure(), Status::kOk);
  ASSERT_EQ(driver.activate(), Status::kOk) << driver.diagnostics().last_error;
  robot::RobotState s;
  EXPECT_TRUE(waitFor([&] { return driver.read(s) == Status::kOk; }, 1.0));
  EXPECT_EQ(driver.diagnostics().baud, 0);
  // A dropped TCP link ends the session; the driver reconnects.
  emu.dropLink(0.3);
  EXPECT_TRUE(waitFor([&] { return driver.read(s) == Status::kError; }, 0.6));
  EXPECT_TRUE(waitFor([&] { return driver.read(s) == Status::kOk; }, 4.0));
  EXPECT_GE(driver.diagnostics().connects, 2);
  driver.deactivate();
  EXPECT_TRUE(waitFor([&] { return emu.status().closes == 1; }, 0.5));
}

/// A quick handshake on the pty of `emu`, which nobody answers (its thread is not started).
DriverParams silentRobotDriver(Emulator& emu) {
  DriverParams dp = testDriver();
  dp.serial_port = emu.openPty();
  dp.sync_timeout_s = 0.05;
  dp.sync_attempts = 3;
  return dp;
}

TEST(ArcosDriver, ActivateFailsWithAMessageWhenTheRobotIsSilent) {
  Emulator emu;
  robot::SteadyClock clock;
  ArcosRobot driver(silentRobotDriver(emu), clock);
  ASSERT_EQ(driver.configure(), Status::kOk);
  EXPECT_EQ(driver.activate(), Status::kError);
  EXPECT_NE(driver.diagnostics().last_error.find("no answer"), std::string::npos)
      << driver.diagnostics().last_error;
  robot::RobotState s;
  EXPECT_NE(driver.read(s), Status::kOk);
  EXPECT_EQ(driver.deactivate(), Status::kOk);
}

TEST(ArcosDriver, RejectsBadParameters) {
  robot::SteadyClock clock;
  DriverParams dp;
  dp.serial_baud = 1234;
  EXPECT_THROW(ArcosRobot(dp, clock), std::invalid_argument);
  dp = DriverParams{};
  dp.refresh_period_s = 3.0;
  EXPECT_THROW(ArcosRobot(dp, clock), std::invalid_argument);
  dp = DriverParams{};
  dp.serial_port = "/nonexistent/tty";
  ArcosRobot r(dp, clock);
  EXPECT_EQ(r.configure(), Status::kError);
  EXPECT_NE(r.diagnostics().last_error.find("/nonexistent/tty"), std::string::npos);
}

// Two daemons on one serial port: the second must be refused at open, before it sends a byte
// (its SYNC0 and CLOSE would knock the first off its link).
TEST(ArcosDriver, ASecondClientOnTheSamePortIsRefusedAtOnce) {
  Rig rig;
  ASSERT_TRUE(rig.up());
  rig.drive({0.2, 0.0}, 0.3);
  DriverParams dp = testDriver();
  dp.serial_port = rig.port;
  ArcosRobot second(dp, rig.clock);
  const double t0 = monoNow();
  EXPECT_EQ(second.configure(), Status::kError);
  const double refused_s = monoNow() - t0;
  std::printf("second client on %s refused after %.1f ms\n", rig.port.c_str(), refused_s * 1e3);
  EXPECT_LT(refused_s, 0.1);
  const std::string err = second.diagnostics().last_error;
  EXPECT_NE(err.find("in use"), std::string::npos) << err;
  EXPECT_NE(err.find(rig.port), std::string::npos) << err;
  EXPECT_EQ(second.activate(), Status::kError);  // not configured: nothing is sent
  // The first session never noticed: no reconnect, no link loss, SIPs still flowing. (Not "no
  // read() error": on a loaded machine a SIP can come later than the 0.3 s sip_timeout_s.)
  const std::size_t sips_before = rig.driver->diagnostics().sips;
  rig.drive({0.2, 0.0}, 0.5);
  const DriverDiagnostics after = rig.driver->diagnostics();
  EXPECT_EQ(after.connects, 1);
  EXPECT_EQ(after.link_losses, 0u);
  EXPECT_GT(after.sips, sips_before);
  const EmulatorStatus st = rig.emu.status();
  EXPECT_EQ(st.syncs_completed, 1);
  EXPECT_EQ(st.closes, 0);
  EXPECT_EQ(st.state, EmuState::kOpen);
  // Once the first lets go, the port is free again.
  rig.driver->deactivate();
  rig.driver.reset();
  EXPECT_EQ(second.configure(), Status::kOk) << second.diagnostics().last_error;
}

// The loop's heartbeat: a control loop that stops calling write() (hung, or its thread died)
// must not leave the robot on its last command; the I/O thread commands zero and keeps the
// robot fed with it.
TEST(ArcosDriver, CommandsZeroItselfWhileTheLoopIsSilent) {
  Rig rig;
  ASSERT_TRUE(rig.up());
  rig.drive({0.3, 0.2}, 0.5);
  ASSERT_EQ(rig.emu.status().last_vel_mm_s, 300);
  const double t0 = monoNow();  // the loop goes silent
  ASSERT_TRUE(waitFor([&] { return rig.emu.status().last_vel_mm_s == 0; }, 1.0));
  const double zero_s = monoNow() - t0;
  std::printf("silent loop -> VEL 0 at the robot after %.0f ms (heartbeat %.0f ms)\n", zero_s * 1e3,
              testDriver().command_timeout_s * 1e3);
  EXPECT_LT(zero_s, testDriver().command_timeout_s + 0.1);
  EXPECT_EQ(rig.emu.status().last_rvel_deg_s, 0);
  const int vel_commands = rig.emu.status().vel_commands;
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));  // longer than the watchdog
  const EmulatorStatus st = rig.emu.status();
  EXPECT_GT(st.vel_commands, vel_commands + 3);  // zero, refreshed
  EXPECT_EQ(st.last_vel_mm_s, 0);
  EXPECT_EQ(st.watchdog_trips, 0);
  EXPECT_TRUE(waitFor([&] { return std::abs(rig.emu.status().v) < 1e-9; }, 0.5));
  // A loop that comes back drives again.
  rig.drive({0.2, 0.0}, 0.3);
  EXPECT_EQ(rig.emu.status().last_vel_mm_s, 200);
}

// A command asking to slow down harder than the robot's own deceleration (the stop zone's hard
// stop) sets it with SETA first, at most the CONFIGpac's TransAccTop; the next command that does
// not ask sets the robot's own (its CONFIGpac's TransDecel) back. Ordinary commands send none.
TEST(ArcosDriver, AHardStopSetsTheDecelerationWithSetaAndTheNextCommandRestoresIt) {
  EmulatorParams ep;  // the P3-DX-SH's own 0.3 m/s^2
  Rig rig(ep);
  ASSERT_TRUE(rig.up());
  rig.drive({0.3, 0.0}, 0.5);
  EXPECT_EQ(rig.emu.status().seta_commands, 0);
  rig.drive({0.0, 0.0, 1.0}, 0.3);
  EXPECT_EQ(rig.emu.status().seta_commands, 1);
  EXPECT_EQ(rig.emu.status().last_seta, -1000);
  EXPECT_EQ(rig.emu.status().last_vel_mm_s, 0);
  rig.drive({0.0, 0.0}, 0.2);
  EXPECT_EQ(rig.emu.status().seta_commands, 2);
  EXPECT_EQ(rig.emu.status().last_seta, -static_cast<int>(ep.trans_decel * 1000.0));
  rig.drive({0.0, 0.0, 50.0}, 0.2);  // more than TransAccTop
  EXPECT_EQ(rig.emu.status().last_seta,
            -static_cast<int>(rig.driver->diagnostics().config->trans_acc_top));
}

TEST(ArcosDriver, SendsTheFiringSequenceAsPollingAndReadsOnlyThoseSonars) {
  DriverParams dp = testDriver();
  dp.sonar_sequence = {3, 4, 3, 4, 6};
  Rig rig(snappyRobot(), dp);
  ASSERT_TRUE(rig.up()) << rig.driver->diagnostics().last_error;
  EXPECT_EQ(rig.emu.status().polling_commands, 1);
  EXPECT_EQ(rig.emu.status().sonar_sequence, dp.sonar_sequence);
  rig.drive({}, 0.3);  // the readings taken before POLLING arrived
  const robot::RobotState before = rig.state;
  rig.drive({}, 0.6);
  for (int i : {3, 4, 6}) EXPECT_GT(rig.state.sonar[i].stamp_s, before.sonar[i].stamp_s) << i;
  for (int i : {0, 1, 2, 5, 7}) {
    EXPECT_EQ(rig.state.sonar[i].stamp_s, before.sonar[i].stamp_s) << i;
  }
}

TEST(ArcosDriver, ABadFiringSequenceIsRefusedNamingTheKey) {
  DriverParams dp = testDriver();
  dp.sonar_sequence = {0, 9};
  try {
    validate(dp);
    FAIL() << "accepted sonar 9";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robot.sonar_sequence"), std::string::npos) << e.what();
  }
}

TEST(ArcosDriver, CountsChecksumFailuresAndResyncsOfTheReceiver) {
  Rig rig;
  ASSERT_TRUE(rig.up());
  const LinkStats before = rig.driver->linkStats();
  EXPECT_EQ(before.connects, 1);
  EXPECT_EQ(before.checksum_failures, 0u);
  for (int i = 0; i < 3; ++i) {  // three episodes of line noise, SIPs in between
    rig.emu.injectGarbage(40);
    rig.drive({}, 0.35);
  }
  FaultConfig f;
  f.corrupt_fraction = 0.3;
  f.seed = 3;
  rig.emu.setFaults(f);
  rig.drive({}, 1.5);
  rig.emu.setFaults({});
  rig.drive({}, 0.3);
  const LinkStats after = rig.driver->linkStats();
  std::printf("link: %zu SIPs, %zu checksum failures, %zu resyncs, %zu bytes skipped\n", after.sips,
              after.checksum_failures, after.resyncs, after.bytes_skipped);
  EXPECT_GE(after.resyncs, 3u + 1u);
  EXPECT_GT(after.checksum_failures, 0u);
  EXPECT_GE(after.bytes_skipped, 3u * 30u);
  EXPECT_GT(after.sips, before.sips);
  EXPECT_EQ(after.link_losses, 0u);
  const DriverDiagnostics d = rig.driver->diagnostics();
  EXPECT_EQ(d.resyncs, after.resyncs);
  EXPECT_EQ(d.checksum_failures, after.checksum_failures);
}

// SIGTERM during the serial handshake: the daemon's stop flag reaches the driver, and
// activate() gives up at once instead of trying every SYNC for 8 x 1 s.
TEST(ArcosDriver, AStopRequestAbandonsTheHandshakeWithinASecond) {
  Emulator emu;  // a pty nobody answers on
  robot::SteadyClock clock;
  std::atomic<bool> stop{false};
  DriverParams dp;  // the daemon's handshake: 8 tries, 1 s each
  dp.serial_port = emu.openPty();
  dp.stop_request = &stop;
  ArcosRobot driver(dp, clock);
  ASSERT_EQ(driver.configure(), Status::kOk);
  std::thread signal([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    stop.store(true);
  });
  const double t0 = monoNow();
  EXPECT_EQ(driver.activate(), Status::kError);
  const double took_s = monoNow() - t0;
  signal.join();
  std::printf("stop request 300 ms into the handshake -> activate returned after %.0f ms\n",
              took_s * 1e3);
  EXPECT_LT(took_s, 0.3 + 1.0);
  EXPECT_NE(driver.diagnostics().last_error.find("stop requested"), std::string::npos)
      << driver.diagnostics().last_error;
  EXPECT_EQ(driver.deactivate(), Status::kOk);
}

// The daemon reads why a robot failed through the interface, without knowing its type.
TEST(ArcosDriver, TheInterfaceSaysWhyActivateFailed) {
  Emulator emu;
  robot::SteadyClock clock;
  ArcosRobot driver(silentRobotDriver(emu), clock);
  robot::RobotInterface& robot = driver;
  EXPECT_EQ(robot.lastError(), "");
  ASSERT_EQ(robot.configure(), Status::kOk);
  EXPECT_EQ(robot.activate(), Status::kError);
  EXPECT_NE(robot.lastError().find("no answer to the SYNC handshake"), std::string::npos)
      << robot.lastError();
  EXPECT_EQ(robot.lastError(), driver.diagnostics().last_error);
}

}  // namespace
}  // namespace p3dx::arcos
