// Calibration of the odometry error profiles on the fifth-floor lap (maps/fifth_floor*).

#include <cstdio>

#include <gtest/gtest.h>

#include "lap_driver.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/mission/waypoints.hpp"
#include "p3dx/sim/sim_robot.hpp"

namespace p3dx::sim {
namespace {

struct LapResult {
  double drift = 0.0;
  double duration = 0.0;
  int collisions = 0;
};

LapResult runLap(OdometryErrorKind kind, std::uint64_t seed) {
  static const map::OccupancyGrid grid =
      map::loadMap(std::string(P3DX_SOURCE_DIR) + "/maps/fifth_floor.yaml");
  const auto wp =
      mission::readWaypoints(std::string(P3DX_SOURCE_DIR) + "/maps/fifth_floor_mission.txt");
  SimParams p;
  p.seed = seed;
  p.odometry = odometryErrorPreset(kind);
  p.initial_pose = mission::startPose(wp);
  SimRobot robot(World(grid, {}, {}, {}), p);
  LapResult r;
  r.duration = testing::driveLap(robot, wp);
  r.drift = geometry::distance(robot.truePose(), robot.odometryInWorld());
  r.collisions = robot.collisions();
  std::printf("lap %s seed %llu: %.1f s, drift %.3f m, collisions %d\n", toString(kind).c_str(),
              static_cast<unsigned long long>(seed), r.duration, r.drift, r.collisions);
  return r;
}

TEST(OdometryDrift, NoneIsExact) {
  const LapResult r = runLap(OdometryErrorKind::kNone, 1);
  EXPECT_LT(r.drift, 1e-6);
  EXPECT_GT(r.duration, 250.0);  // the lap was driven (~95 m at <= 0.3 m/s)
}

TEST(OdometryDrift, NominalIsSmall) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const LapResult r = runLap(OdometryErrorKind::kNominal, seed);
    EXPECT_LT(r.drift, 0.1) << seed;
    EXPECT_GT(r.drift, 1e-4) << seed;  // noise is there
  }
}

TEST(OdometryDrift, FieldDriftsAboutTwoMetres) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const LapResult r = runLap(OdometryErrorKind::kField, seed);
    EXPECT_GT(r.drift, 1.3) << seed;
    EXPECT_LT(r.drift, 3.0) << seed;
  }
}

}  // namespace
}  // namespace p3dx::sim
