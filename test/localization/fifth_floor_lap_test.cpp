// The particle filter on the simulated fifth-floor lap (maps/fifth_floor*), `field` odometry
// error, the robot driven on the filter's estimate. The daemon's 20-seed test lives in
// test/daemon/; this one checks the filter alone on a few seeds.

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "p3dx/localization/odometry_only.hpp"
#include "p3dx/localization/particle_filter.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/mission/waypoints.hpp"
#include "sim_lap.hpp"

namespace p3dx::localization {
namespace {

struct Mission {
  map::OccupancyGrid grid;
  std::vector<Eigen::Vector2d> wp;
  geometry::Pose2 start;
};

const Mission& mission() {
  static const Mission m = [] {
    Mission out;
    out.grid = map::loadMap(std::string(P3DX_SOURCE_DIR) + "/maps/fifth_floor.yaml");
    out.wp = mission::readWaypoints(std::string(P3DX_SOURCE_DIR) + "/maps/fifth_floor_mission.txt");
    out.start = mission::startPose(out.wp);
    return out;
  }();
  return m;
}

sim::SimParams simParams(std::uint64_t seed, const geometry::Pose2& start) {
  sim::SimParams p;
  p.seed = seed;
  p.odometry = sim::odometryErrorPreset(sim::OdometryErrorKind::kField);
  p.initial_pose = start;
  return p;
}

TEST(FifthFloorLap, MclStaysOnTheTruthWithFieldDrift) {
  const Mission& m = mission();
  for (std::uint64_t seed : {1u, 2u}) {
    ParticleFilter pf(m.grid, McLParams{}, m.start, seed + 100);
    const testing::LapResult r = testing::runLap(m.grid, m.wp, simParams(seed, m.start), pf);
    std::printf(
        "seed %llu mcl: reached %d final %.3f rms %.3f max %.3f drift %.3f coll %d "
        "travel %.1f\n",
        static_cast<unsigned long long>(seed), r.reached, r.final_error_m, r.estimate_rms_m,
        r.estimate_max_m, r.odometry_drift_m, r.collisions, r.travelled_m);
    EXPECT_TRUE(r.reached);
    EXPECT_LT(r.final_error_m, 0.15);
    EXPECT_LT(r.estimate_rms_m, 0.10);
    EXPECT_LT(r.estimate_max_m, 0.30);
    EXPECT_EQ(r.collisions, 0);
    EXPECT_GT(r.odometry_drift_m, 0.5);  // the drift was there to correct
  }
}

TEST(FifthFloorLap, OdometryAloneEndsFarFromTheGoal) {
  const Mission& m = mission();
  OdometryOnly odo(m.start);
  // Stopped at the first collision (it fails there; pushing on against the wall until the time
  // limit only made the test slow).
  testing::LapOptions options;
  options.stop_on_collision = true;
  const testing::LapResult r = testing::runLap(m.grid, m.wp, simParams(1, m.start), odo, options);
  std::printf("odometry: reached %d final %.3f rms %.3f max %.3f drift %.3f coll %d\n", r.reached,
              r.final_error_m, r.estimate_rms_m, r.estimate_max_m, r.odometry_drift_m,
              r.collisions);
  EXPECT_TRUE(r.final_error_m > 0.15 || r.collisions > 0 || !r.reached);
}

TEST(FifthFloorLap, ConvergesFromAnOffsetStartWithin5m) {
  const Mission& m = mission();
  // The filter is told a pose 0.3 m and 10 degrees off the truth.
  const geometry::Pose2 believed{m.start.x + 0.3 / std::sqrt(2.0), m.start.y - 0.3 / std::sqrt(2.0),
                                 m.start.theta + 10.0 * geometry::kPi / 180.0};
  McLParams p;
  p.init_std_x = 0.25;
  p.init_std_y = 0.25;
  p.init_std_theta = 0.2;
  ParticleFilter pf(m.grid, p, believed, 77);
  const testing::LapResult r = testing::runLap(m.grid, m.wp, simParams(3, m.start), pf);
  std::printf("offset start: error at 5 m %.3f, max after %.3f, final %.3f\n", r.error_at_5m,
              r.estimate_max_after_5m, r.final_error_m);
  EXPECT_LT(r.error_at_5m, 0.15);
  EXPECT_LT(r.estimate_max_after_5m, 0.30);
}

}  // namespace
}  // namespace p3dx::localization
