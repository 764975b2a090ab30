// One path check (docs/localization.md, "Path check"): the filter update that runs a check on
// the readings of the last 8 m, on the fifth floor after 14 m along the south corridor (the
// test-only sonar caster, `field`-like odometry drift): /1 a check that searches, /2 one that
// only scores the belief (as the defaults do while it fits the window as before), /0 the same
// update with the check off. The check runs inside the update here (path_check_delay 0): the
// figure is its cost, wherever it runs.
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
    p.path_check_delay = 0.0;  // the check counted at the update that runs it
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
  p.path_check_delay = 0.0;  // the check inside the update timed: its whole cost
  p.path_check = state.range(0) != 0;
  if (state.range(0) == 1) p.path_search_every = p.path_check_every;  // every check searches
  if (state.range(0) == 2) {  // the belief scored, no search (its history is full by then)
    p.path_drop = 1e6;
    p.path_search_every = 100.0;
  }
  ParticleFilter before(r.grid, p, Pose2{10.5, 5.5, 0.0}, 1);
  for (std::size_t i = 0; i < r.check_at; ++i) {
    before.update(r.feeds[i].odom, r.feeds[i].sonar, r.feeds[i].t);
  }
  const Feed& f = r.feeds[r.check_at];
  std::uint64_t checks = 0, searches = 0;
  for (auto _ : state) {
    state.PauseTiming();
    ParticleFilter pf = before;
    state.ResumeTiming();
    pf.update(f.odom, f.sonar, f.t);
    checks += pf.health().path_checks - before.health().path_checks;
    searches += pf.health().path_searches - before.health().path_searches;
    benchmark::DoNotOptimize(pf.estimate());
  }
  const auto per = [&](std::uint64_t n) {
    return static_cast<double>(n) / static_cast<double>(state.iterations());
  };
  state.counters["checks"] = per(checks);
  state.counters["searches"] = per(searches);
  state.counters["searches_before"] = static_cast<double>(before.health().path_searches);
  state.counters["checks_before"] = static_cast<double>(before.health().path_checks);
}
BENCHMARK(BM_PathCheck)->Arg(1)->Arg(2)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace p3dx::localization
