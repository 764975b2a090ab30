// One particle-filter update (motion + 8 sonar beams x cone rays + resampling when due) on a
// corridor map, for several particle counts.
//   build-<you>/bench/localization/localization_bench

#include <benchmark/benchmark.h>

#include <vector>

#include "p3dx/localization/particle_filter.hpp"
#include "p3dx/map/occupancy_grid.hpp"

namespace p3dx::localization {
namespace {

using geometry::Pose2;
using map::CellState;

// A 60 m x 20 m floor of 5 cm cells: a rectangular loop of 1.8 m corridors.
map::OccupancyGrid floorGrid() {
  map::OccupancyGrid g(1200, 400, 0.05, Pose2{}, CellState::kUnknown);
  auto carve = [&](double x0, double y0, double x1, double y1) {
    for (int r = 0; r < g.height(); ++r)
      for (int c = 0; c < g.width(); ++c) {
        const auto p = g.cellCenter(c, r);
        if (p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1) g.set(c, r, CellState::kFree);
      }
  };
  carve(1.0, 1.0, 59.0, 2.8);
  carve(1.0, 17.2, 59.0, 19.0);
  carve(1.0, 1.0, 2.8, 19.0);
  carve(57.2, 1.0, 59.0, 19.0);
  map::OccupancyGrid out = g;
  for (int r = 1; r + 1 < g.height(); ++r)
    for (int c = 1; c + 1 < g.width(); ++c)
      if (g.at(c, r) != CellState::kFree)
        for (int k = -1; k <= 1; ++k)
          if (g.at(c + k, r) == CellState::kFree || g.at(c, r + k) == CellState::kFree)
            out.set(c, r, CellState::kOccupied);
  return out;
}

// The path check (every 2 m) runs beside the updates by default (McLParams::path_check_delay):
// Google Benchmark's CPU time is the calling thread's (ThreadCPUUsage; MeasureProcessCPUTime()
// counts every thread), so BM_FilterUpdate is the update's own thread and the process_time
// variant both. The counters: checks and the checks the update had to wait for, per update;
// BM_FilterUpdateInline runs the checks inside the updates (path_check_delay 0), as before.
void filterUpdates(benchmark::State& state, double path_check_delay) {
  static const map::OccupancyGrid grid = floorGrid();
  McLParams p;
  p.num_particles = static_cast<int>(state.range(0));
  p.max_beams = static_cast<int>(state.range(1));
  p.path_check_delay = path_check_delay;
  ParticleFilter pf(grid, p, Pose2{5.0, 1.9, 0.0}, 1);
  SonarArray sonar{};
  const double ranges[8] = {0.85, 1.2, 1.8, 2.5, 2.5, 1.8, 1.2, 0.85};
  double t = 0.0;
  double x = 0.0;
  for (auto _ : state) {
    t += 0.1;
    x += 0.06;  // above update_min_d: every call is a full filter update
    for (int i = 0; i < 8; ++i) sonar[static_cast<std::size_t>(i)] = {ranges[i], t};
    pf.update(Pose2{x, 0.0, 0.0}, sonar, t);
    if (x > 40.0) {
      state.PauseTiming();
      pf.reset(Pose2{5.0, 1.9, 0.0}, 0.1, 0.1, 0.05);
      x = 0.0;
      state.ResumeTiming();
    }
  }
  state.counters["resamplings"] = static_cast<double>(pf.resamplings());
  const auto per_update = [&](std::uint64_t n) {
    return benchmark::Counter(static_cast<double>(n) / static_cast<double>(state.iterations()));
  };
  state.counters["checks"] = per_update(pf.health().path_checks);
  state.counters["waits"] = per_update(pf.health().path_check_waits);
}

void BM_FilterUpdate(benchmark::State& state) {
  filterUpdates(state, McLParams{}.path_check_delay);
}
BENCHMARK(BM_FilterUpdate)
    ->Args({500, 8})
    ->Args({1000, 8})
    ->Args({2000, 8})
    ->Args({1000, 3})
    ->Unit(benchmark::kMicrosecond);
// A fixed 1000 updates (60 m of the loop, a reset at 40 m: the path checks and their searches
// as in the timed run, which also makes about 1000), for instruction counts that include them
// (docs/performance.md, "One update: the path check's refinement").
BENCHMARK(BM_FilterUpdate)->Args({1000, 8})->Iterations(1000)->Unit(benchmark::kMicrosecond);
// Both threads' CPU (the update's and the path check's).
BENCHMARK(BM_FilterUpdate)->Args({1000, 8})->MeasureProcessCPUTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FilterUpdate)
    ->Args({1000, 8})
    ->Iterations(1000)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMicrosecond);

void BM_FilterUpdateInline(benchmark::State& state) {
  filterUpdates(state, 0.0);
}
BENCHMARK(BM_FilterUpdateInline)->Args({1000, 8})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FilterUpdateInline)->Args({1000, 8})->Iterations(1000)->Unit(benchmark::kMicrosecond);

// The same updates spread over filters of eight seeds, one update of one filter an iteration:
// the corridor's fixed readings leave a filter in a state (spread, how often it resamples) that
// depends on its random stream, so that one seed's figure moves when the stream changes while
// the work per update does not.
void BM_FilterUpdateSeeds(benchmark::State& state) {
  static const map::OccupancyGrid grid = floorGrid();
  McLParams p;
  p.num_particles = static_cast<int>(state.range(0));
  p.max_beams = static_cast<int>(state.range(1));
  constexpr int kSeeds = 8;
  std::vector<ParticleFilter> filters;
  filters.reserve(kSeeds);
  for (int s = 0; s < kSeeds; ++s) filters.emplace_back(grid, p, Pose2{5.0, 1.9, 0.0}, s + 1);
  SonarArray sonar{};
  const double ranges[8] = {0.85, 1.2, 1.8, 2.5, 2.5, 1.8, 1.2, 0.85};
  double t = 0.0;
  double x = 0.0;
  int k = 0;
  for (auto _ : state) {
    if (k == 0) {
      t += 0.1;
      x += 0.06;
      for (int i = 0; i < 8; ++i) sonar[static_cast<std::size_t>(i)] = {ranges[i], t};
    }
    filters[static_cast<std::size_t>(k)].update(Pose2{x, 0.0, 0.0}, sonar, t);
    k = (k + 1) % kSeeds;
    if (k == 0 && x > 40.0) {
      state.PauseTiming();
      for (auto& f : filters) f.reset(Pose2{5.0, 1.9, 0.0}, 0.1, 0.1, 0.05);
      x = 0.0;
      state.ResumeTiming();
    }
  }
  double resamplings = 0.0;
  for (const auto& f : filters) resamplings += static_cast<double>(f.resamplings());
  state.counters["resamplings"] = resamplings;
}
BENCHMARK(BM_FilterUpdateSeeds)->Args({1000, 8})->Unit(benchmark::kMicrosecond);
// The same with a fixed number of updates (40 of each filter), for instruction counts that
// compare to the unit (valgrind --tool=callgrind; docs/performance.md, "One update").
BENCHMARK(BM_FilterUpdateSeeds)->Args({1000, 8})->Iterations(320)->Unit(benchmark::kMicrosecond);

void BM_LikelihoodFieldBuild(benchmark::State& state) {
  static const map::OccupancyGrid grid = floorGrid();
  for (auto _ : state) {
    LikelihoodField f(grid, LikelihoodFieldParams{});
    benchmark::DoNotOptimize(f.distance(10, 10));
  }
}
BENCHMARK(BM_LikelihoodFieldBuild)->Unit(benchmark::kMillisecond);

// p3dxd's localization start-up on the fifth floor (docs/performance.md, "p3dxd start-up"):
// the field alone, and the whole filter (field, free cells, coarse codes, particles).
const map::OccupancyGrid& fifthFloor() {
  static const map::OccupancyGrid grid = map::loadMap(P3DX_SOURCE_DIR "/maps/fifth_floor.yaml");
  return grid;
}

void BM_FifthFloorFieldBuild(benchmark::State& state) {
  const map::OccupancyGrid& grid = fifthFloor();
  for (auto _ : state) {
    LikelihoodField f(grid, LikelihoodFieldParams{});
    benchmark::DoNotOptimize(f.distance(10, 10));
  }
}
BENCHMARK(BM_FifthFloorFieldBuild)->Unit(benchmark::kMillisecond);

void BM_FifthFloorFilterBuild(benchmark::State& state) {
  const map::OccupancyGrid& grid = fifthFloor();
  for (auto _ : state) {
    ParticleFilter pf(grid, McLParams{}, Pose2{10.5, 9.0, -1.5708}, 1);
    benchmark::DoNotOptimize(pf.estimate());
  }
}
BENCHMARK(BM_FifthFloorFilterBuild)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace p3dx::localization
