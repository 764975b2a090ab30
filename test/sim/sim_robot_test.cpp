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

TEST(SimRobot, DrivingIntoABoxStopsAtContactWithTheFrontBumperAndAStall) {
  const SimParams p = boxParams();
  SimRobot robot(hall(p), p);
  EXPECT_EQ(robot.collisions(), 0);
  robot.setCommand({0.5, 0.0});
  // Drives into the box face at x = 5.7 and keeps pushing: the motion is cut at contact.
  bool bumped = false, stalled = false;
  for (double t = 0.1; t <= 20.0 + 1e-9; t += 0.1) {
    robot.advanceTo(t);
    ASSERT_LE(robot.truePose().x + p.footprint.front, 5.7 + 1e-9) << "overlap at " << t;
    bumped = bumped || robot.contactFlags().bump_front;
    stalled = stalled || robot.contactFlags().stalled;
    EXPECT_FALSE(robot.contactFlags().bump_rear);
  }
  EXPECT_NEAR(robot.truePose().x + p.footprint.front, 5.7 - kContactSkin, 2e-3);
  EXPECT_TRUE(bumped);
  EXPECT_TRUE(stalled);
  EXPECT_TRUE(robot.contactFlags().stalled);  // still pushing
  EXPECT_TRUE(robot.inContact());
  EXPECT_EQ(robot.collisions(), 1);
  EXPECT_EQ(robot.collisionsMoving(), 1);  // it drove in at speed: its fault
  EXPECT_LT(robot.minClearance(), kContactDistance);
  // The encoders report what the wheels really did: nothing while pushing.
  const double x_odom = robot.odometry().pose.x;
  robot.advanceTo(25.0);
  EXPECT_NEAR(robot.odometry().pose.x, x_odom, 1e-3);
  // Backing out is free; the bumper and stall clear; a second drive in is a second event.
  robot.setCommand({-0.5, 0.0});
  robot.advanceTo(35.0);
  EXPECT_FALSE(robot.inContact());
  EXPECT_FALSE(robot.contactFlags().bump_front);
  EXPECT_FALSE(robot.contactFlags().stalled);
  robot.setCommand({0.5, 0.0});
  robot.advanceTo(60.0);
  EXPECT_EQ(robot.collisions(), 2);
  EXPECT_EQ(robot.collisionsMoving(), 2);
}

TEST(SimRobot, BackingIntoAWallPressesTheRearBumper) {
  SimParams p;
  p.initial_pose = {3.0, 3.0, 0.0};
  map::OccupancyGrid g = freeGrid(10, 6);
  fillRect(g, 0.0, 0.0, 2.0, 6.0);  // a wall face at x = 2
  SimRobot robot(World(g, {}, {}, {}), p);
  robot.setCommand({-0.3, 0.0});
  bool rear = false;
  for (double t = 0.1; t <= 10.0; t += 0.1) {
    robot.advanceTo(t);
    ASSERT_GT(robot.truePose().x - p.footprint.rear, 2.0 - 0.03) << "overlap at " << t;
    rear = rear || robot.contactFlags().bump_rear;
    EXPECT_FALSE(robot.contactFlags().bump_front);
  }
  EXPECT_TRUE(rear);
  EXPECT_EQ(robot.collisions(), 1);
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

TEST(SimRobot, SonarsFireInTheConfiguredSequence) {
  SimParams p = boxParams();
  p.sonar.sequence = {6, 1, 6, 3};  // 6 twice as often, 0, 2, 4, 5, 7 never
  SimRobot robot(hall(p), p, 100.0);
  robot.advanceTo(100.0 + 0.04 * 4 + 0.001);  // firings at 0, 0.04, ..., 0.16: 6 1 6 3 6
  EXPECT_EQ(robot.sonarFirings(), 5);
  EXPECT_NEAR(robot.sonar()[6].stamp_s, 100.16, 1e-9);
  EXPECT_NEAR(robot.sonar()[1].stamp_s, 100.04, 1e-9);
  EXPECT_NEAR(robot.sonar()[3].stamp_s, 100.12, 1e-9);
  for (int i : {0, 2, 4, 5, 7}) EXPECT_LT(robot.sonar()[i].stamp_s, 0.0) << i;
}

TEST(SimRobot, ABadSonarSequenceIsRefusedNamingIt) {
  for (const robot::SonarSequence& bad :
       {robot::SonarSequence{}, robot::SonarSequence{0, 8}, robot::SonarSequence(17, 3)}) {
    SimParams p = boxParams();
    p.sonar.sequence = bad;
    try {
      SimRobot robot(hall(p), p);
      ADD_FAILURE() << "accepted " << robot::formatSonarSequence(bad);
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("sim.sonar.sequence"), std::string::npos) << e.what();
    }
  }
}

// A robot standing at (5, 3) and a person walking across it from (5, 0.5) to (5, 5.5).
SimRobot crossedBy(PersonBehavior behavior) {
  SimParams p;
  p.initial_pose = {5.0, 3.0, 0.0};
  Person person;
  person.a = {5.0, 0.5};
  person.b = {5.0, 5.5};
  person.speed = 1.0;
  person.back_and_forth = false;
  person.behavior = behavior;
  p.people = {person};
  return SimRobot(World(freeGrid(10, 6), {}, {}, p.people), p);
}

TEST(SimRobot, ABlindPersonWalkingIntoTheStandingRobotIsNotTheRobotsFault) {
  SimRobot robot = crossedBy(PersonBehavior::kBlind);
  robot.advanceTo(1.0);
  EXPECT_EQ(robot.collisions(), 0);
  robot.advanceTo(10.0);  // the person walks into the standing robot's side and is stopped
  EXPECT_EQ(robot.collisions(), 1);
  EXPECT_EQ(robot.collisionsMoving(), 0);
  EXPECT_TRUE(robot.inContact());
  EXPECT_GT(robot.minClearance(), 0.0);  // touching, never overlapping
  EXPECT_NEAR(robot.truePose().x, 5.0, 1e-12);
}

TEST(SimRobot, AYieldingPersonStopsForTheStandingRobot) {
  SimRobot robot = crossedBy(PersonBehavior::kYielding);
  robot.advanceTo(10.0);
  EXPECT_EQ(robot.collisions(), 0);
  EXPECT_GT(robot.minClearance(), 0.3);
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
