// The emulator driven by the project's simulator physics (SimCoreWorld) on the corridor test
// map, with the ARCOS driver on the pty: sonar sees the corridor walls, odometry follows.
#include "p3dx/arcos/sim_world.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "p3dx/arcos/arcos_robot.hpp"
#include "p3dx/arcos/emu_packets.hpp"
#include "p3dx/arcos/emulator.hpp"
#include "p3dx/map/occupancy_grid.hpp"

namespace p3dx::arcos {
namespace {

sim::SimParams corridorStart() {
  sim::SimParams sp;
  sp.initial_pose = {2.0, 2.0, 0.0};  // middle of the 1.8 m corridor, facing along it
  sp.odometry = sim::odometryErrorPreset(sim::OdometryErrorKind::kNone);
  return sp;
}

TEST(SimCoreWorld, SonarSeesTheCorridorWalls) {
  SimCoreWorld world(map::loadMap(P3DX_SOURCE_DIR "/maps/corridor_test.yaml"), corridorStart());
  const double left = world.sonarRange(0);   // +90 deg
  const double right = world.sonarRange(7);  // -90 deg
  EXPECT_GT(left, 0.5);
  EXPECT_LT(left, 1.0);
  EXPECT_GT(right, 0.5);
  EXPECT_LT(right, 1.0);
  EXPECT_GE(world.sonarRange(3), 4.9);  // 18 m of corridor ahead: no echo
  world.step(0.5, 0.0, 1.0);
  EXPECT_NEAR(world.truePose().x, 2.5, 1e-6);
  EXPECT_NEAR(world.odometry().x, 0.5, 1e-6);
  EXPECT_FALSE(world.contact().front || world.contact().rear || world.contact().stalled);
}

// The bumper ring is the one of the half of the body that touches, whatever the sign of v: a
// turn on the spot (v = 0) swings the rear-left corner into a box above the robot's tail.
TEST(SimCoreWorld, ATurnOnTheSpotThatSwingsTheRearIntoABoxPressesTheRearRing) {
  sim::SimParams sp = corridorStart();
  // 0.12 m above the robot's left side, over its rear half only (x 1.6-2.0; the axle at 2.0).
  sp.boxes.push_back({{1.8, 2.42, 0.0}, 0.4, 0.18});
  SimCoreWorld world(map::loadMap(P3DX_SOURCE_DIR "/maps/corridor_test.yaml"), sp);
  EmuContact touched;
  for (int i = 0; i < 100 && !touched.rear && !touched.front; ++i) {
    world.step(0.0, -0.5, 0.01);  // clockwise: the rear-left corner rises
    touched = world.contact();
  }
  EXPECT_TRUE(touched.rear);
  EXPECT_FALSE(touched.front);
  // The SIP says the same.
  EXPECT_EQ(contactStallBumpers(touched) & 0xFE00, 0);
  EXPECT_NE(contactStallBumpers(touched) & 0x00FE, 0);
}

TEST(SimCoreWorld, DriverDrivesTheSimulatedRobotThroughTheEmulator) {
  EmulatorParams ep;
  ep.trans_accel = ep.trans_decel = 2.0;
  Emulator emu(ep, std::make_unique<SimCoreWorld>(
                       map::loadMap(P3DX_SOURCE_DIR "/maps/corridor_test.yaml"), corridorStart()));
  DriverParams dp;
  dp.serial_port = emu.openPty();
  dp.sync_timeout_s = 0.3;
  emu.start();
  robot::SteadyClock clock;
  ArcosRobot driver(dp, clock);
  ASSERT_EQ(driver.configure(), robot::Status::kOk);
  ASSERT_EQ(driver.activate(), robot::Status::kOk) << driver.diagnostics().last_error;
  robot::RobotState s;
  for (int i = 0; i < 30; ++i) {  // 1.5 s at 20 Hz
    driver.read(s);
    driver.write({0.4, 0.0});
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (int i = 0; i < 10; ++i) {
    driver.read(s);
    driver.write({});
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  // At rest the driver's odometry meets the emulator's truth once a fresh SIP is in. On a
  // loaded machine a SIP can come late, so wait for one (bounded) rather than take the first.
  EmulatorStatus st = emu.status();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (;;) {
    const robot::Status read = driver.read(s);
    st = emu.status();
    if (read == robot::Status::kOk && st.v == 0.0 &&
        std::abs(s.odom.x - (st.true_pose.x - 2.0)) < 0.01) {
      break;
    }
    if (std::chrono::steady_clock::now() > deadline) break;
    driver.write({});
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(driver.read(s), robot::Status::kOk);
  EXPECT_GT(st.true_pose.x - 2.0, 0.3);
  EXPECT_NEAR(s.odom.x, st.true_pose.x - 2.0, 0.01);
  EXPECT_NEAR(st.true_pose.y, 2.0, 0.01);
  // The side sonars report the walls through the SIPs.
  EXPECT_LT(s.sonar[0].range_m, 1.0);
  EXPECT_LT(s.sonar[7].range_m, 1.0);
  EXPECT_GT(s.sonar[0].stamp_s, 0.0);
  driver.deactivate();
  EXPECT_EQ(emu.status().closes, 1);
}

}  // namespace
}  // namespace p3dx::arcos
