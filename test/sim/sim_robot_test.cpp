#include "p3dx/sim/sim_robot.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "test_worlds.hpp"

namespace p3dx::sim {
namespace {

using geometry::kPi;
using testing::fillRect;
using testing::freeGrid;

// A 20 x 6 m hall with a box (not in the map) 3 m ahead of the start.
SimParams boxParams() {
  SimParams p;
  p.initial_pose = {2.0, 3.0, 0.0};
  BoxObstacle box;
  box.pose = {6.0, 3.0, 0.0};
  box.length = 0.6;
  box.width = 0.6;
  p.boxes = {box};
  return p;
}

World hall(const SimParams& p) {
  return World(freeGrid(20, 6), p.boxes, p.discs, p.people);
}

TEST(SimRobot, DrivingIntoABoxCountsOneCollisionEventPerContact) {
  const SimParams p = boxParams();
  SimRobot robot(hall(p), p);
  EXPECT_EQ(robot.collisions(), 0);
  robot.setCommand({0.5, 0.0});
  robot.advanceTo(20.0);  // drives into and through the box (the simulator does not stop it)
  EXPECT_EQ(robot.collisions(), 1);
  EXPECT_DOUBLE_EQ(robot.minClearance(), 0.0);
  // Back out and in again: a second event.
  robot.setCommand({-0.5, 0.0});
  robot.advanceTo(40.0);
  robot.setCommand({0.5, 0.0});
  robot.advanceTo(60.0);
  EXPECT_GE(robot.collisions(), 2);
}

TEST(SimRobot, StoppingShortOfTheBoxIsNoCollisionAndClearanceIsTracked) {
  const SimParams p = boxParams();
  SimRobot robot(hall(p), p);
  robot.setCommand({0.3, 0.0});
  // Front edge starts at 2.21, the box face is at 5.7; stop with about 0.5 m left.
  while (robot.truePose().x + 0.21 < 5.7 - 0.5 - 0.15) robot.advanceTo(robot.time() + 0.1);
  robot.setCommand({0.0, 0.0});
  robot.advanceTo(robot.time() + 3.0);
  EXPECT_EQ(robot.collisions(), 0);
  EXPECT_NEAR(robot.minClearance(), 5.7 - (robot.truePose().x + 0.21), 1e-6);
  EXPECT_GT(robot.minClearance(), 0.3);
  // Sonars 3 and 4 see the box.
  EXPECT_NEAR(robot.sonar()[3].range_m, 5.7 - robot.truePose().x - 0.166, 0.08);
}

TEST(SimRobot, SonarsFireInTurnEvery40ms) {
  const SimParams p = boxParams();
  SimRobot robot(hall(p), p, 100.0);
  robot.advanceTo(100.0 + 0.04 * 7 + 0.001);
  EXPECT_EQ(robot.sonarFirings(), 8);
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(robot.sonar()[i].stamp_s, 100.0 + 0.04 * i, 1e-9);
  robot.advanceTo(100.0 + 0.04 * 9 + 0.001);
  EXPECT_NEAR(robot.sonar()[0].stamp_s, 100.32, 1e-9);
  EXPECT_NEAR(robot.sonar()[1].stamp_s, 100.36, 1e-9);
  EXPECT_NEAR(robot.sonar()[2].stamp_s, 100.08, 1e-9);
}

TEST(SimRobot, PeopleCollideToo) {
  SimParams p;
  p.initial_pose = {5.0, 3.0, 0.0};
  Person person;
  person.a = {5.0, 0.5};
  person.b = {5.0, 5.5};
  person.speed = 1.0;
  person.back_and_forth = false;
  p.people = {person};
  SimRobot robot(World(freeGrid(10, 6), {}, {}, p.people), p);
  robot.advanceTo(1.0);
  EXPECT_EQ(robot.collisions(), 0);
  robot.advanceTo(10.0);  // the person walks through the standing robot
  EXPECT_EQ(robot.collisions(), 1);
}

// A fixed command program with turns.
void drive(SimRobot& robot) {
  for (int k = 0; k < 300; ++k) {
    const double t = 0.1 * k;
    robot.setCommand({0.4, 0.6 * std::sin(0.3 * t)});
    robot.advanceTo(t + 0.1);
  }
}

TEST(SimRobot, DeterministicForASeedWhateverTheCallPattern) {
  SimParams p = boxParams();
  p.boxes.clear();
  p.odometry = odometryErrorPreset(OdometryErrorKind::kField);
  p.seed = 42;
  SimRobot a(hall(p), p), b(hall(p), p);
  drive(a);
  // Same commands at the same times, but advanced in irregular chunks in between.
  for (int k = 0; k < 300; ++k) {
    const double t = 0.1 * k;
    b.setCommand({0.4, 0.6 * std::sin(0.3 * t)});
    b.advanceTo(t + 0.013);
    b.advanceTo(t + 0.05);
    b.advanceTo(t + 0.1);
  }
  EXPECT_EQ(a.odometry().pose.x, b.odometry().pose.x);
  EXPECT_EQ(a.odometry().pose.y, b.odometry().pose.y);
  EXPECT_EQ(a.truePose().x, b.truePose().x);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(a.sonar()[i].range_m, b.sonar()[i].range_m);

  p.seed = 43;
  SimRobot c(hall(p), p);
  drive(c);
  EXPECT_NE(a.odometry().pose.x, c.odometry().pose.x);
  EXPECT_EQ(a.truePose().x, c.truePose().x);  // the truth does not depend on the seed
}

TEST(SimRobot, InvalidParamsAreRejectedWithTheKey) {
  SimParams p;
  p.step = 0.03;
  try {
    SimRobot robot(World(freeGrid(2, 2), {}, {}, {}), p);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sim.step"), std::string::npos) << e.what();
  }
  p = SimParams{};
  p.step = 0.003;  // 0.1 and 0.04 are not whole multiples
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = SimParams{};
  p.sonar.rays = 0;
  EXPECT_THROW(validate(p), std::invalid_argument);
}

}  // namespace
}  // namespace p3dx::sim
