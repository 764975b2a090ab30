#include "p3dx/sim/world.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "test_worlds.hpp"

namespace p3dx::sim {
namespace {

using geometry::kPi;
using testing::fillRect;
using testing::freeGrid;

// A 10 x 6 m room with a wall whose face is at x = 8.0.
World wallWorld() {
  map::OccupancyGrid g = freeGrid(10, 6);
  fillRect(g, 8.0, 0.0, 8.2, 6.0);
  return World(g, {}, {}, {});
}

TEST(World, RayHitsTheWallFaceAtNormalIncidence) {
  const World w = wallWorld();
  const RayHit hit = w.castRay({5.0, 3.0}, 0.0, 5.0);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range, 3.0, 1e-9);
  EXPECT_NEAR(hit.incidence, 0.0, 1e-9);
}

TEST(World, IncidenceGrowsWithTheRayAngle) {
  const World w = wallWorld();
  const RayHit hit = w.castRay({5.0, 3.0}, 40.0 * kPi / 180.0, 5.0);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range, 3.0 / std::cos(40.0 * kPi / 180.0), 1e-9);
  EXPECT_NEAR(hit.incidence, 40.0 * kPi / 180.0, 1e-9);
}

TEST(World, ADiagonalWallsIncidenceComesFromTheMapGradient) {
  // Cells below the line x + y = 10 are free, above it occupied: a 45-degree staircase.
  map::OccupancyGrid g = freeGrid(10, 10);
  for (int r = 0; r < g.height(); ++r) {
    for (int c = 0; c < g.width(); ++c) {
      const double x = (c + 0.5) * 0.05, y = (g.height() - r - 0.5) * 0.05;
      if (x + y > 10.0) g.set(c, r, map::CellState::kOccupied);
    }
  }
  const World w(g, {}, {}, {});
  const RayHit hit = w.castRay({3.0, 3.0}, 0.0, 5.0);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range, 4.0, 0.06);
  EXPECT_NEAR(hit.incidence, kPi / 4, 5.0 * kPi / 180.0);  // not 0 (the cell face crossed)
}

TEST(World, NothingWithinRangeIsAMiss) {
  const World w = wallWorld();
  const RayHit hit = w.castRay({5.0, 3.0}, 0.0, 2.5);
  EXPECT_FALSE(hit.hit);
  EXPECT_DOUBLE_EQ(hit.range, 2.5);
}

TEST(World, OutsideTheMapAndUnknownCellsAreObstacles) {
  map::OccupancyGrid g = freeGrid(10, 6);
  const World open(g, {}, {}, {});
  const RayHit border = open.castRay({5.0, 3.0}, kPi / 2, 5.0);
  ASSERT_TRUE(border.hit);
  EXPECT_NEAR(border.range, 3.0, 1e-9);  // the map's top edge at y = 6
  EXPECT_TRUE(open.castRay({-1.0, 3.0}, 0.0, 5.0).range == 0.0);

  for (int r = 0; r < g.height(); ++r) g.set(140, r, map::CellState::kUnknown);  // x = 7.0
  const World unknown_blocks(g, {}, {}, {}, true);
  const World unknown_free(g, {}, {}, {}, false);
  EXPECT_NEAR(unknown_blocks.castRay({5.0, 3.0}, 0.0, 5.0).range, 2.0, 1e-9);
  EXPECT_NEAR(unknown_free.castRay({5.0, 3.0}, 0.0, 5.0).range, 5.0, 1e-9);
}

TEST(World, RaysHitBoxesDiscsAndPeople) {
  BoxObstacle box;
  box.pose = {7.0, 3.0, kPi / 4};  // a 1 x 1 box turned 45 degrees: a corner points at us
  box.length = 1.0;
  box.width = 1.0;
  const World with_box(freeGrid(10, 6), {box}, {}, {});
  const RayHit b = with_box.castRay({5.0, 3.0}, 0.0, 5.0);
  ASSERT_TRUE(b.hit);
  EXPECT_NEAR(b.range, 2.0 - std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(b.incidence, kPi / 4, 1e-9);

  DiscObstacle disc{{7.0, 3.0}, 0.5};
  const World with_disc(freeGrid(10, 6), {}, {disc}, {});
  EXPECT_NEAR(with_disc.castRay({5.0, 3.0}, 0.0, 5.0).range, 1.5, 1e-9);

  Person person;
  person.a = {7.0, 1.0};
  person.b = {7.0, 5.0};
  person.speed = 1.0;
  World with_person(freeGrid(10, 6), {}, {}, {person});
  EXPECT_FALSE(with_person.castRay({5.0, 3.0}, 0.0, 4.0).hit);  // at (7, 1) at t = 0
  const geometry::Pose2 far_robot{1.0, 5.0, 0.0};
  for (int k = 1; k <= 200; ++k) with_person.advancePeople(0.01 * k, 0.01, far_robot, {}, 0.005);
  EXPECT_NEAR(with_person.castRay({5.0, 3.0}, 0.0, 5.0).range, 1.75, 1e-6);  // at (7, 3)
}

TEST(World, PeopleWalkBackAndForthOrOnceAfterTheirDelay) {
  Person p;
  p.a = {0.0, 0.0};
  p.b = {4.0, 0.0};
  p.speed = 1.0;
  p.start_delay = 1.0;
  EXPECT_NEAR(personPosition(p, 0.5).x(), 0.0, 1e-12);
  EXPECT_NEAR(personPosition(p, 3.0).x(), 2.0, 1e-12);
  EXPECT_NEAR(personPosition(p, 7.0).x(), 2.0, 1e-12);  // on the way back
  EXPECT_NEAR(personPosition(p, 9.0).x(), 0.0, 1e-12);
  p.back_and_forth = false;
  EXPECT_NEAR(personPosition(p, 7.0).x(), 4.0, 1e-12);
}

TEST(World, FootprintClearanceToAWall) {
  const World w = wallWorld();
  const Footprint fp;
  // Facing the wall, axle 1.0 m from it: the front edge is 0.79 m away.
  EXPECT_NEAR(w.footprintClearance({7.0, 3.0, 0.0}, fp, 2.0), 0.79, 1e-9);
  // Backing towards it: rear edge 0.301 behind the axle.
  EXPECT_NEAR(w.footprintClearance({7.5, 3.0, kPi}, fp, 2.0), 0.5 - 0.301, 1e-9);
  // Side on: half width.
  EXPECT_NEAR(w.footprintClearance({7.5, 3.0, kPi / 2}, fp, 2.0), 0.5 - 0.2125, 1e-9);
  // Overlapping the wall.
  EXPECT_LE(w.footprintClearance({7.9, 3.0, 0.0}, fp, 2.0), 0.0);
  // Far from everything: the cap.
  EXPECT_NEAR(w.footprintClearance({4.0, 3.0, 0.0}, fp, 0.5), 0.5, 1e-12);
}

TEST(World, FootprintClearanceToPrimitives) {
  BoxObstacle box;
  box.pose = {5.0, 3.0, 0.0};
  box.length = 1.0;
  box.width = 1.0;
  const World w(freeGrid(10, 6), {box}, {{{5.0, 1.0}, 0.2}}, {});
  const Footprint fp;
  EXPECT_NEAR(w.footprintClearance({4.0, 3.0, 0.0}, fp, 2.0), 0.5 - 0.21, 1e-9);
  EXPECT_LE(w.footprintClearance({4.4, 3.0, 0.0}, fp, 2.0), 0.0);
  // The disc at (5, 1), robot sideways above it at (5, 1.6): 0.6 - 0.2125 - 0.2.
  EXPECT_NEAR(w.footprintClearance({5.0, 1.6, 0.0}, fp, 2.0), 0.6 - 0.2125 - 0.2, 1e-9);
}

TEST(World, RejectsInvalidObstacles) {
  EXPECT_THROW(World(freeGrid(2, 2), {}, {{{1.0, 1.0}, 0.0}}, {}), std::invalid_argument);
  Person p;
  p.speed = -0.5;
  EXPECT_THROW(World(freeGrid(2, 2), {}, {}, {p}), std::invalid_argument);
}

// The robot's footprint parked on a person's line, 4 m ahead of where it starts.
constexpr double kSkin = 0.005;
const geometry::Pose2 kParked{6.0, 3.0, 0.0};

Person walkerTowardsParked(PersonBehavior behavior) {
  Person p;
  p.a = {2.0, 3.0};
  p.b = {9.0, 3.0};
  p.speed = 1.0;
  p.back_and_forth = false;
  p.behavior = behavior;
  return p;
}

TEST(World, AYieldingPersonStopsShortOfTheRobotAheadAndGoesOnWhenItHasGone) {
  World w(freeGrid(12, 6), {}, {}, {walkerTowardsParked(PersonBehavior::kYielding)});
  const Footprint fp;
  double t = 0.0;
  for (int k = 0; k < 1000; ++k) w.advancePeople(t += 0.01, 0.01, kParked, fp, kSkin);
  // Stopped between 0.4 and 1 m from the rear edge (x = 6 - 0.301), never touching.
  const double gap = (kParked.x - fp.rear) - w.peopleState()[0].position.x() - 0.25;
  EXPECT_GE(gap, 0.39);
  EXPECT_LE(gap, 1.0);
  EXPECT_GT(w.footprintClearance(kParked, fp, 2.0), 0.3);
  // The robot leaves: the person walks on to the end of its line.
  const geometry::Pose2 away{6.0, 5.5, 0.0};
  for (int k = 0; k < 1000; ++k) w.advancePeople(t += 0.01, 0.01, away, fp, kSkin);
  EXPECT_NEAR(w.peopleState()[0].position.x(), 9.0, 1e-9);
}

TEST(World, ABlindPersonWalksOnUntilTheRobotsBodyStopsIt) {
  World w(freeGrid(12, 6), {}, {}, {walkerTowardsParked(PersonBehavior::kBlind)});
  const Footprint fp;
  double t = 0.0;
  for (int k = 0; k < 1000; ++k) {
    w.advancePeople(t += 0.01, 0.01, kParked, fp, kSkin);
    ASSERT_GT(w.footprintClearance(kParked, fp, 2.0), 0.0) << "overlap at t = " << t;
  }
  // Pressed against the rear edge, the skin short of it.
  EXPECT_NEAR(w.footprintClearance(kParked, fp, 2.0), kSkin, 1e-3);
}

TEST(World, AStandingPersonLeavesAfterItsDuration) {
  Person p;
  p.a = p.b = {5.0, 3.0};
  p.speed = 0.0;
  p.start_delay = 2.0;
  p.duration = 30.0;
  World w(freeGrid(12, 6), {}, {}, {p});
  const geometry::Pose2 robot{2.0, 3.0, 0.0};
  EXPECT_TRUE(w.castRay({3.0, 3.0}, 0.0, 5.0).hit);
  double t = 0.0;
  while (t < 31.9) w.advancePeople(t += 0.01, 0.01, robot, {}, kSkin);
  EXPECT_TRUE(w.peopleState()[0].present);
  while (t < 32.1) w.advancePeople(t += 0.01, 0.01, robot, {}, kSkin);
  EXPECT_FALSE(w.peopleState()[0].present);
  EXPECT_FALSE(w.castRay({3.0, 3.0}, 0.0, 5.0).hit);  // gone: no echo, no collision
  EXPECT_NEAR(w.footprintClearance({4.9, 3.0, 0.0}, {}, 2.0), 2.0, 1e-9);
}

}  // namespace
}  // namespace p3dx::sim
