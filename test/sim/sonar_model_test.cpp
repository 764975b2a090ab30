#include "p3dx/sim/sonar_model.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "test_worlds.hpp"

namespace p3dx::sim {
namespace {

using geometry::kPi;
using robot::kFrontSonarMounts;
using testing::fillRect;
using testing::freeGrid;

// A long corridor along x: walls with faces at y = 1.0 and y = 4.0, end wall face at x = 28.
World corridor() {
  map::OccupancyGrid g = freeGrid(30, 5);
  fillRect(g, 0.0, 0.0, 30.0, 0.99);
  fillRect(g, 0.0, 4.01, 30.0, 5.0);
  fillRect(g, 28.0, 0.0, 30.0, 5.0);
  return World(g, {}, {}, {});
}

TEST(Sonar, FrontSonarsSeeTheWallAhead) {
  const World w = corridor();
  const SonarParams params;
  const geometry::Pose2 robot{27.0, 2.5, 0.0};  // axle 1.0 m from the end wall
  for (int i : {3, 4}) {
    const double r = sonarRangeExact(w, robot, kFrontSonarMounts[i], params);
    EXPECT_NEAR(r, 1.0 - kFrontSonarMounts[i].x, 0.005) << i;
  }
  // Sonars 2 and 5 (+-30 deg): the cone's inner edge is 17.5 deg off the wall normal.
  const double r2 = sonarRangeExact(w, robot, kFrontSonarMounts[2], params);
  EXPECT_NEAR(r2, (1.0 - kFrontSonarMounts[2].x) / std::cos(17.5 * kPi / 180.0), 0.005);
}

TEST(Sonar, SideSonarsSeeTheSideWalls) {
  const World w = corridor();
  const SonarParams params;
  const geometry::Pose2 robot{10.0, 1.8, 0.0};  // 0.8 m from the right wall, 2.2 from the left
  EXPECT_NEAR(sonarRangeExact(w, robot, kFrontSonarMounts[7], params), 0.8 - 0.136, 0.005);
  EXPECT_NEAR(sonarRangeExact(w, robot, kFrontSonarMounts[0], params), 2.2 - 0.136, 0.005);
}

TEST(Sonar, GrazingIncidenceIsASpecularMiss) {
  const World w = corridor();
  SonarParams params;
  // Along the corridor, 0.5 m from the right wall: sonar 4 (-10 deg) meets the wall at
  // 67.5..90 deg of incidence, beyond 60: no echo; nothing else within 5 m.
  const geometry::Pose2 robot{5.0, 1.5, 0.0};
  EXPECT_DOUBLE_EQ(sonarRangeExact(w, robot, kFrontSonarMounts[4], params), 5.0);
  // Sonar 6 (-50 deg) meets it at 27.5..52.5 deg: an echo.
  EXPECT_LT(sonarRangeExact(w, robot, kFrontSonarMounts[6], params), 1.0);
  // With a permissive threshold the grazing sonar does hear the wall.
  params.max_incidence = 89.0 * kPi / 180.0;
  EXPECT_LT(sonarRangeExact(w, robot, kFrontSonarMounts[4], params), 5.0);
}

TEST(Sonar, APersonIsDetected) {
  Person person;
  person.a = {8.0, 0.0};
  person.b = {8.0, 5.0};
  person.speed = 1.0;
  map::OccupancyGrid g = freeGrid(20, 5);
  World w(g, {}, {}, {person});
  const SonarParams params;
  const geometry::Pose2 robot{6.0, 2.5, 0.0};
  // At t = 0 the person is at (8, 0): out of the cone, the far wall is beyond 5 m.
  EXPECT_DOUBLE_EQ(sonarRangeExact(w, robot, kFrontSonarMounts[3], params), 5.0);
  // At t = 2.5 s the person is at (8, 2.5), 2 m ahead of the axle (walking across, it does not
  // yield: the robot is beside its line, not ahead).
  for (int k = 1; k <= 250; ++k) w.advancePeople(0.01 * k, 0.01, robot, Footprint{}, 0.005);
  const double r = sonarRangeExact(w, robot, kFrontSonarMounts[3], params);
  EXPECT_NEAR(r, 2.0 - 0.25 - kFrontSonarMounts[3].x, 0.01);
}

TEST(Sonar, RangesAreClampedAndNoiseIsSeeded) {
  const World w = corridor();
  SonarParams params;
  const geometry::Pose2 close{27.8, 2.5, 0.0};  // front sonar 0.034 m from the wall
  EXPECT_DOUBLE_EQ(sonarRangeExact(w, close, kFrontSonarMounts[3], params), 0.1);
  const geometry::Pose2 robot{27.0, 2.5, 0.0};
  std::mt19937_64 a(7), b(7);
  double sum = 0.0, sum2 = 0.0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double ra = sonarRangeNoisy(w, robot, kFrontSonarMounts[3], params, a);
    EXPECT_DOUBLE_EQ(ra, sonarRangeNoisy(w, robot, kFrontSonarMounts[3], params, b));
    sum += ra;
    sum2 += ra * ra;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.834, 0.003);
  EXPECT_NEAR(sd, 0.01 + 0.01 * 0.834, 0.003);
  params.dropout = 1.0;
  EXPECT_DOUBLE_EQ(sonarRangeNoisy(w, robot, kFrontSonarMounts[3], params, a), 5.0);
}

}  // namespace
}  // namespace p3dx::sim
