#include "p3dx/sim/kinematics.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "p3dx/sim/sim_robot.hpp"
#include "test_worlds.hpp"

namespace p3dx::sim {
namespace {

using geometry::kPi;
using geometry::Pose2;

TEST(Kinematics, StraightLineIsExact) {
  const Pose2 p = integrateTwist({1.0, 2.0, kPi / 4}, 0.5, 0.0, 4.0);
  EXPECT_NEAR(p.x, 1.0 + 2.0 * std::cos(kPi / 4), 1e-12);
  EXPECT_NEAR(p.y, 2.0 + 2.0 * std::sin(kPi / 4), 1e-12);
  EXPECT_NEAR(p.theta, kPi / 4, 1e-12);
}

TEST(Kinematics, ArcMatchesTheCircleOfRadiusVOverOmega) {
  const double v = 0.4, w = 0.5, r = v / w;  // centre at (0, r) from the origin heading +x
  for (double t : {0.3, 1.0, 2.5, 6.0}) {
    const Pose2 p = integrateTwist({0, 0, 0}, v, w, t);
    EXPECT_NEAR(p.x, r * std::sin(w * t), 1e-12) << t;
    EXPECT_NEAR(p.y, r * (1.0 - std::cos(w * t)), 1e-12) << t;
    EXPECT_NEAR(p.theta, geometry::wrapAngle(w * t), 1e-12) << t;
  }
  // Many small steps compose to the single big one (exact integration, no drift).
  Pose2 q{0, 0, 0};
  for (int i = 0; i < 1000; ++i) q = integrateTwist(q, v, w, 0.01);
  const Pose2 big = integrateTwist({0, 0, 0}, v, w, 10.0);
  EXPECT_NEAR(q.x, big.x, 1e-9);
  EXPECT_NEAR(q.y, big.y, 1e-9);
}

TEST(Kinematics, TurnInPlaceDoesNotMove) {
  const Pose2 p = integrateTwist({3, 4, 0}, 0.0, 1.0, 2.0);
  EXPECT_DOUBLE_EQ(p.x, 3.0);
  EXPECT_DOUBLE_EQ(p.y, 4.0);
  EXPECT_NEAR(p.theta, 2.0, 1e-12);
}

TEST(Kinematics, LimitsRampAndClamp) {
  VelocityLimits lim;
  lim.max_v = 1.0;
  lim.accel = 0.5;
  lim.decel = 1.0;
  robot::VelocityCommand cur{0.0, 0.0};
  cur = limitVelocity(cur, {2.0, 0.0}, lim, 0.1);
  EXPECT_NEAR(cur.v, 0.05, 1e-12);  // accel 0.5 m/s^2 for 0.1 s
  for (int i = 0; i < 100; ++i) cur = limitVelocity(cur, {2.0, 0.0}, lim, 0.1);
  EXPECT_NEAR(cur.v, 1.0, 1e-12);  // clamped at max_v
  cur = limitVelocity(cur, {0.0, 0.0}, lim, 0.1);
  EXPECT_NEAR(cur.v, 0.9, 1e-12);  // decel 1.0 m/s^2
  const robot::VelocityCommand inst = limitVelocity({0, 0}, {0.7, -2.0}, unlimited(), 0.01);
  EXPECT_DOUBLE_EQ(inst.v, 0.7);
  EXPECT_DOUBLE_EQ(inst.omega, -2.0);
}

TEST(Kinematics, ACommandsDecelSlowsHarderUpToTheTopNeverSofter) {
  const VelocityLimits lim;  // the P3-DX-SH's: decel 0.3, top 2.0 m/s^2
  const robot::VelocityCommand moving{0.3, 0.0};
  EXPECT_NEAR(limitVelocity(moving, {0.0, 0.0}, lim, 0.1).v, 0.27, 1e-12);  // its own
  EXPECT_NEAR(limitVelocity(moving, {0.0, 0.0, 1.0}, lim, 0.1).v, 0.2, 1e-12);
  EXPECT_NEAR(limitVelocity(moving, {0.0, 0.0, 5.0}, lim, 0.1).v, 0.1, 1e-12);   // the top
  EXPECT_NEAR(limitVelocity(moving, {0.0, 0.0, 0.1}, lim, 0.1).v, 0.27, 1e-12);  // not softer
  // Speeding up is not touched.
  EXPECT_NEAR(limitVelocity({0.0, 0.0}, {0.3, 0.0, 1.0}, lim, 0.1).v, 0.03, 1e-12);
}

TEST(Kinematics, WheelConversionsRoundTrip) {
  const WheelSpeeds w = twistToWheels(0.3, 0.5, kP3dxWheelbase);
  EXPECT_NEAR(w.right - w.left, 0.5 * kP3dxWheelbase, 1e-12);
  const robot::VelocityCommand t = wheelsToTwist(w, kP3dxWheelbase);
  EXPECT_NEAR(t.v, 0.3, 1e-12);
  EXPECT_NEAR(t.omega, 0.5, 1e-12);
}

SimParams openParams() {
  SimParams p;
  p.odometry = odometryErrorPreset(OdometryErrorKind::kNone);
  p.initial_pose = {20.0, 20.0, 0.0};
  return p;
}

TEST(SimRobotKinematics, ConstantTwistWithoutLimitsDrawsTheExactCircle) {
  SimParams p = openParams();
  p.limits = unlimited();
  SimRobot robot(World(testing::freeGrid(40, 40, 0.1), {}, {}, {}), p);
  robot.setCommand({0.5, 0.25});  // radius 2 m
  robot.advanceTo(10.0);
  const Pose2 expect = integrateTwist(p.initial_pose, 0.5, 0.25, 10.0);
  EXPECT_NEAR(robot.time(), 10.0, 1e-9);
  EXPECT_NEAR(robot.truePose().x, expect.x, 1e-9);
  EXPECT_NEAR(robot.truePose().y, expect.y, 1e-9);
  EXPECT_NEAR(robot.truePose().theta, expect.theta, 1e-9);
}

TEST(SimRobotKinematics, AfterTheAccelerationPhaseTheRadiusIsVOverOmega) {
  SimParams p = openParams();  // default P3-DX accelerations
  SimRobot robot(World(testing::freeGrid(40, 40, 0.1), {}, {}, {}), p);
  robot.setCommand({0.6, 0.3});  // radius 2 m; v reaches 0.6 after 2 s at 0.3 m/s^2
  robot.advanceTo(3.0);
  EXPECT_NEAR(robot.trueVelocity().v, 0.6, 1e-12);
  EXPECT_NEAR(robot.trueVelocity().omega, 0.3, 1e-12);
  // From now on the robot stays on a circle of radius 2 around a fixed centre.
  auto centre = [&] {
    const Pose2& q = robot.truePose();
    return Eigen::Vector2d(q.x - 2.0 * std::sin(q.theta), q.y + 2.0 * std::cos(q.theta));
  };
  const Eigen::Vector2d c0 = centre();
  for (double t = 3.5; t < 25.0; t += 1.7) {
    robot.advanceTo(t);
    EXPECT_LT((centre() - c0).norm(), 1e-9) << t;
  }
}

TEST(SimRobotKinematics, OdometryFrameStartsAtZeroAndMatchesTruthWithoutErrors) {
  SimParams p = openParams();
  p.initial_pose = {15.0, 12.0, 1.0};
  SimRobot robot(World(testing::freeGrid(40, 40, 0.1), {}, {}, {}), p);
  EXPECT_DOUBLE_EQ(robot.odometry().pose.x, 0.0);
  EXPECT_DOUBLE_EQ(robot.odometry().pose.theta, 0.0);
  robot.setCommand({0.4, -0.2});
  robot.advanceTo(7.05);  // the last odometry sample is at 7.0
  EXPECT_NEAR(robot.odometry().stamp_s, 7.0, 1e-9);
  robot.advanceTo(7.1);
  const Pose2 world = robot.odometryInWorld();
  EXPECT_NEAR(world.x, robot.truePose().x, 1e-9);
  EXPECT_NEAR(world.y, robot.truePose().y, 1e-9);
  EXPECT_NEAR(geometry::wrapAngle(world.theta - robot.truePose().theta), 0.0, 1e-9);
  EXPECT_NEAR(robot.odometry().v, 0.4, 1e-9);
  EXPECT_NEAR(robot.odometry().omega, -0.2, 1e-9);
}

}  // namespace
}  // namespace p3dx::sim
