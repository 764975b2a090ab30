// One tracker cycle (windowed nearest point + tracking law + sonar reactions + limits) on the
// planned fifth-floor reference, with the robot walking along it. Target: under 20 us.
#include <optional>

#include <benchmark/benchmark.h>

#include "p3dx/control/tracker.hpp"
#include "p3dx/daemon/config.hpp"
#include "p3dx/daemon/daemon.hpp"

namespace {

void BM_TrackerCycle(benchmark::State& state) {
  const auto config = p3dx::daemon::loadConfig(std::string(P3DX_SOURCE_DIR) + "/config/lab.yaml");
  const p3dx::daemon::Mission mission = p3dx::daemon::prepareMission(config);
  std::optional<p3dx::control::Tracker> tracker;
  auto make = [&] {
    tracker.emplace(mission.reference, mission.goal, config.control, config.sonar,
                    1.0 / config.control.rate_hz);
  };
  make();
  p3dx::robot::RobotState rs;
  for (int i = 0; i < p3dx::robot::kNumFrontSonars; ++i) rs.sonar[i] = {0.3 + 0.2 * i, 0.0};
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& s = mission.reference[k];
    const p3dx::geometry::Pose2 pose{s.x + 0.05, s.y - 0.03, s.theta + 0.02};
    benchmark::DoNotOptimize(tracker->step(pose, rs, 0.1));
    if (++k + 50 >= mission.reference.size()) {  // stay on the tracking path, never "done"
      state.PauseTiming();
      make();
      k = 0;
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_TrackerCycle)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
