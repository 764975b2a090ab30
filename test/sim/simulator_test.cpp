#include "p3dx/sim/simulator.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "test_worlds.hpp"

namespace p3dx::sim {
namespace {

using testing::fillRect;
using testing::freeGrid;

SimParams params() {
  SimParams p;
  p.initial_pose = {3.0, 3.0, 0.0};
  p.odometry = odometryErrorPreset(OdometryErrorKind::kNone);
  return p;
}

map::OccupancyGrid room() {
  map::OccupancyGrid g = freeGrid(12, 6);
  fillRect(g, 10.0, 0.0, 12.0, 6.0);  // a wall face at x = 10
  return g;
}

TEST(Simulator, LifecycleAndNotReadyBeforeActivate) {
  robot::ManualClock clock;
  Simulator sim(room(), params(), clock);
  robot::RobotState state;
  EXPECT_EQ(sim.read(state), robot::Status::kNotReady);
  EXPECT_EQ(sim.write({0.1, 0.0}), robot::Status::kNotReady);
  EXPECT_EQ(sim.configure(), robot::Status::kOk);
  EXPECT_EQ(sim.activate(), robot::Status::kOk);
  EXPECT_EQ(sim.read(state), robot::Status::kOk);
  EXPECT_EQ(sim.name(), "sim");
  EXPECT_EQ(sim.write({NAN, 0.0}), robot::Status::kError);
  EXPECT_EQ(sim.deactivate(), robot::Status::kOk);
}

TEST(Simulator, ManualClockDrivesThePhysicsAndStampsTheData) {
  robot::ManualClock clock;
  clock.sleepUntil(50.0);  // power-up at t = 50 s
  Simulator sim(room(), params(), clock);
  ASSERT_EQ(sim.configure(), robot::Status::kOk);
  ASSERT_EQ(sim.activate(), robot::Status::kOk);
  robot::RobotState state;
  ASSERT_EQ(sim.read(state), robot::Status::kOk);
  EXPECT_DOUBLE_EQ(state.stamp_s, 50.0);
  EXPECT_DOUBLE_EQ(state.odom.x, 0.0);
  // A 10 Hz loop driving at 0.5 m/s for 10 s.
  for (int k = 1; k <= 100; ++k) {
    ASSERT_EQ(sim.write({0.5, 0.0}), robot::Status::kOk);
    clock.sleepUntil(50.0 + 0.1 * k + 0.004);  // a little late, as a real loop is
    ASSERT_EQ(sim.read(state), robot::Status::kOk);
    EXPECT_NEAR(state.stamp_s, 50.0 + 0.1 * k, 1e-9);
  }
  // Acceleration 0.3 m/s^2: 5/3 s ramp, then 0.5 m/s.
  const double ramp = 0.5 / 0.3;
  const double expect = 0.5 * 0.5 * ramp + 0.5 * (10.0 - ramp);
  EXPECT_NEAR(sim.truePose().x - 3.0, expect, 0.02);
  EXPECT_NEAR(state.odom.x, sim.truePose().x - 3.0, 1e-6);
  EXPECT_NEAR(state.v, 0.5, 1e-9);
  // The sonars' stamps are their firing times, within the last 8 x 40 ms.
  for (const auto& s : state.sonar) {
    EXPECT_LE(s.stamp_s, clock.now());
    EXPECT_GT(s.stamp_s, clock.now() - 0.33);
  }
  // Front sonar 3 saw the wall at x = 10 ahead from where the robot was when it fired.
  const double age = clock.now() - state.sonar[3].stamp_s;
  const double ahead = 10.0 - (sim.truePose().x - 0.5 * age) - robot::kFrontSonarMounts[3].x;
  EXPECT_NEAR(state.sonar[3].range_m, ahead, 0.06);
  const SimTruth truth = sim.truth();
  EXPECT_EQ(truth.collisions, 0);
  EXPECT_LT(truth.odometry_drift_m, 1e-6);
  EXPECT_NEAR(truth.time_s, clock.now(), 0.01);
}

TEST(Simulator, DeactivateStopsAtOnce) {
  robot::ManualClock clock;
  Simulator sim(room(), params(), clock);
  ASSERT_EQ(sim.activate(), robot::Status::kOk);  // configures on demand
  sim.write({0.4, 0.0});
  clock.sleepUntil(3.0);
  sim.deactivate();
  const double x = sim.truePose().x;
  clock.sleepUntil(6.0);
  sim.update();
  EXPECT_DOUBLE_EQ(sim.truePose().x, x);
}

TEST(Simulator, InvalidParamsThrowAtConstruction) {
  robot::ManualClock clock;
  SimParams p = params();
  p.sonar.period = 0.045;
  EXPECT_THROW(Simulator(room(), p, clock), std::invalid_argument);
}

}  // namespace
}  // namespace p3dx::sim
