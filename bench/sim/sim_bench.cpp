// Simulator speed on the fifth-floor map: the lap driven at 10 Hz with sonar ray casting.
// The `sim_s` rate counter is the real-time factor (simulated seconds per CPU second).

#include <string>

#include <benchmark/benchmark.h>

#include "lap_driver.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/mission/waypoints.hpp"
#include "p3dx/sim/sim_robot.hpp"
#include "p3dx/sim/sonar_model.hpp"

namespace {

using namespace p3dx;

const map::OccupancyGrid& fifthFloor() {
  static const map::OccupancyGrid grid =
      map::loadMap(std::string(P3DX_SOURCE_DIR) + "/maps/fifth_floor.yaml");
  return grid;
}

std::vector<Eigen::Vector2d> waypoints() {
  return mission::readWaypoints(std::string(P3DX_SOURCE_DIR) + "/maps/fifth_floor_mission.txt");
}

// The whole lap, `rays` rays a sonar, with a bench, a box and two people in the world.
void BM_Lap(benchmark::State& state) {
  const auto wp = waypoints();
  sim::SimParams p;
  p.odometry = sim::odometryErrorPreset(sim::OdometryErrorKind::kField);
  p.sonar.rays = static_cast<int>(state.range(0));
  p.initial_pose = mission::startPose(wp);
  sim::BoxObstacle bench;
  bench.pose = {20.0, 20.3, 0.0};
  bench.length = 1.5;
  bench.width = 0.4;
  p.boxes = {bench};
  sim::Person walker;
  walker.a = {14.0, 5.5};
  walker.b = {30.0, 5.5};
  sim::Person crosser;
  crosser.a = {34.5, 10.0};
  crosser.b = {34.5, 16.0};
  p.people = {walker, crosser};
  const sim::World world(fifthFloor(), p.boxes, p.discs, p.people);
  double simulated = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    sim::SimRobot robot(world, p);  // world copy not timed
    state.ResumeTiming();
    simulated += sim::testing::driveLap(robot, wp);
    benchmark::DoNotOptimize(robot.truePose());
  }
  state.counters["sim_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Lap)->Arg(7)->Arg(1)->Unit(benchmark::kMillisecond);

// One sonar reading (7 rays) from the middle of a corridor, looking along it.
void BM_SonarReading(benchmark::State& state) {
  const sim::World world(fifthFloor(), {}, {}, {});
  const sim::SonarParams params;
  std::mt19937_64 rng(1);
  const geometry::Pose2 pose{20.0, 5.5, 0.0};
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        sim::sonarRangeNoisy(world, pose, robot::kFrontSonarMounts[i], params, rng));
    i = (i + 1) % robot::kNumFrontSonars;
  }
}
BENCHMARK(BM_SonarReading);

// Footprint clearance near a wall (the per-step collision check).
void BM_FootprintClearance(benchmark::State& state) {
  const sim::World world(fifthFloor(), {}, {}, {});
  const sim::Footprint fp;
  for (auto _ : state) {
    benchmark::DoNotOptimize(world.footprintClearance({20.0, 5.0, 0.3}, fp, 2.0));
  }
}
BENCHMARK(BM_FootprintClearance);

// Building the world (distance transform of the 800 x 500 map).
void BM_WorldBuild(benchmark::State& state) {
  for (auto _ : state) {
    sim::World world(fifthFloor(), {}, {}, {});
    benchmark::DoNotOptimize(&world);
  }
}
BENCHMARK(BM_WorldBuild)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
