// One path check (docs/localization.md, "Path check"): the filter update that runs the search
// over the readings of the last 8 m, on the fifth floor after 14 m along the south corridor
// (the test-only sonar caster, `field`-like odometry drift), against the same update with the
// check off.
//   build-<you>/bench/localization/localization_bench --benchmark_filter=PathCheck

#include <benchmark/benchmark.h>

#include <string>
#include <tuple>
#include <vector>

#include "p3dx/localization/particle_filter.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "synthetic_world.hpp"

namespace p3dx::localization {
namespace {

using geometry::Pose2;

struct Feed {
  Pose2 odom;
  SonarArray sonar;
  double t = 0.0;
};

// The drive's inputs, and the index of the last one that ran a check (with the check on).
struct Recorded {
  map::OccupancyGrid grid;
  std::vector<Feed> feeds;
  std::size_t check_at = 0;
};

const Recorded& recorded() {
  static const Recorded r = [] {
    Recorded out{map::loadMap(std::string(P3DX_SOURCE_DIR) + "/maps/fifth_floor.yaml"), {}, 0};
    const Pose2 start{10.5, 5.5, 0.0};
    testing::Drive drive(out.grid, start, {1.01, 1.0, 0.004, 0.0, 0.0}, 1);
    drive.driveTo(
        24.5, 5.5,
        [&](const Pose2& odom, const SonarArray& s, double t) {
          out.feeds.push_back({odom, s, t});
        },
        [](const Pose2&) {});
    McLParams p;
    p.path_check = true;
    ParticleFilter pf(out.grid, p, start, 1);
    std::uint64_t checks = 0;
    for (std::size_t i = 0; i < out.feeds.size(); ++i) {
      pf.update(out.feeds[i].odom, out.feeds[i].sonar, out.feeds[i].t);
      if (pf.health().path_checks > checks) {
        checks = pf.health().path_checks;
        out.check_at = i;
      }
    }
    return out;
  }();
  return r;
}

void BM_PathCheck(benchmark::State& state) {
  const Recorded& r = recorded();
  McLParams p;
  p.path_check = state.range(0) != 0;
  ParticleFilter before(r.grid, p, Pose2{10.5, 5.5, 0.0}, 1);
  for (std::size_t i = 0; i < r.check_at; ++i) {
    before.update(r.feeds[i].odom, r.feeds[i].sonar, r.feeds[i].t);
  }
  const Feed& f = r.feeds[r.check_at];
  std::uint64_t checks = 0;
  for (auto _ : state) {
    state.PauseTiming();
    ParticleFilter pf = before;
    state.ResumeTiming();
    pf.update(f.odom, f.sonar, f.t);
    checks += pf.health().path_checks - before.health().path_checks;
    benchmark::DoNotOptimize(pf.estimate());
  }
  state.counters["checks"] = static_cast<double>(checks) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_PathCheck)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace p3dx::localization
