// Quadtree + A* against an 8-connected grid A* on generated office floors (1000^2, 2000^2,
// 4000^2 px at 0.05 m/px) and on maps/fifth_floor.yaml. Argument: side in px, 0 = fifth floor.

#include <benchmark/benchmark.h>

#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "grid_astar.hpp"
#include "office_map.hpp"
#include "p3dx/map/config_space.hpp"
#include "p3dx/planning/path_planner.hpp"
#include "p3dx/planning/quadtree.hpp"
#include "p3dx/planning/shortening.hpp"

namespace p3dx::planning::bench {
namespace {

constexpr int kMinCell = 10;

struct Scenario {
  std::unique_ptr<map::ConfigSpace> cspace;
  Eigen::Vector2d start, goal;
};

// Maps are built once per process (the distance transform of a 4000^2 map takes a while).
const Scenario& scenario(int side_px) {
  static std::map<int, Scenario> cache;
  auto it = cache.find(side_px);
  if (it != cache.end()) return it->second;
  Scenario s;
  if (side_px == 0) {
    const std::string path = std::string(P3DX_SOURCE_DIR) + "/maps/fifth_floor.yaml";
    s.cspace = std::make_unique<map::ConfigSpace>(map::loadMap(path), map::ConfigSpaceParams{});
    s.start = {5.5, 5.5};  // south-west corridor corner -> north-east corner
    s.goal = {34.5, 19.5};
  } else {
    OfficeMap m = makeOfficeMap(side_px);
    s.cspace = std::make_unique<map::ConfigSpace>(std::move(m.grid), map::ConfigSpaceParams{});
    s.start = m.start;
    s.goal = m.goal;
  }
  return cache.emplace(side_px, std::move(s)).first->second;
}

double length(const std::vector<Eigen::Vector2d>& p) {
  double l = 0;
  for (std::size_t i = 1; i < p.size(); ++i) l += (p[i] - p[i - 1]).norm();
  return l;
}

Eigen::Vector2i cellOf(const map::ConfigSpace& cs, const Eigen::Vector2d& p) {
  const Eigen::Vector2d uv = cs.grid().worldToGrid(p);
  return {static_cast<int>(uv.x()), static_cast<int>(uv.y())};
}

void BM_QuadtreeBuild(benchmark::State& state) {
  const Scenario& s = scenario(static_cast<int>(state.range(0)));
  const map::OccupancyGrid& g = s.cspace->grid();
  int leaves = 0, free_leaves = 0;
  for (auto _ : state) {
    const Quadtree qt(s.cspace->freeMask(), g.width(), g.height(), kMinCell);
    leaves = qt.leafCount();
    free_leaves = qt.freeLeafCount();
    benchmark::DoNotOptimize(qt.graph().targets.data());
  }
  state.counters["leaves"] = leaves;
  state.counters["free_leaves"] = free_leaves;
}

void BM_QuadtreeAStar(benchmark::State& state) {
  const Scenario& s = scenario(static_cast<int>(state.range(0)));
  auto planner = makeQuadtreePlanner(*s.cspace, kMinCell);
  std::size_t points = 0;
  for (auto _ : state) {
    const LegResult r = planner->plan(s.start, s.goal);
    if (r.status != PlanStatus::kOk) {
      state.SkipWithError(r.message.c_str());
      return;
    }
    points = r.points.size();
  }
  state.counters["path_points"] = static_cast<double>(points);
}

// The target figure: decomposition + graph + A* from scratch.
void BM_QuadtreeBuildAndPlan(benchmark::State& state) {
  const Scenario& s = scenario(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto planner = makeQuadtreePlanner(*s.cspace, kMinCell);
    const LegResult r = planner->plan(s.start, s.goal);
    if (r.status != PlanStatus::kOk) {
      state.SkipWithError(r.message.c_str());
      return;
    }
    benchmark::DoNotOptimize(r.points.data());
  }
}

void BM_QuadtreeShorten(benchmark::State& state) {
  const Scenario& s = scenario(static_cast<int>(state.range(0)));
  const LegResult r = makeQuadtreePlanner(*s.cspace, kMinCell)->plan(s.start, s.goal);
  if (r.status != PlanStatus::kOk) {
    state.SkipWithError(r.message.c_str());
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(shortenPath(*s.cspace, r.points).data());
}

void BM_QuadtreeShortenDense(benchmark::State& state) {
  const Scenario& s = scenario(static_cast<int>(state.range(0)));
  const LegResult r = makeQuadtreePlanner(*s.cspace, kMinCell)->plan(s.start, s.goal);
  if (r.status != PlanStatus::kOk) {
    state.SkipWithError(r.message.c_str());
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(shortenPathDense(*s.cspace, r.points).data());
}

// Baseline; also reports path lengths (m) after line-of-sight shortening and their ratio.
void BM_GridAStar(benchmark::State& state) {
  const Scenario& s = scenario(static_cast<int>(state.range(0)));
  const map::ConfigSpace& cs = *s.cspace;
  const Eigen::Vector2i a = cellOf(cs, s.start), b = cellOf(cs, s.goal);
  GridPath path;
  for (auto _ : state) {
    path = gridAStar(cs.freeMask(), cs.grid().width(), cs.grid().height(), a, b);
    if (!path.found) {
      state.SkipWithError("grid A*: no path");
      return;
    }
  }
  std::vector<Eigen::Vector2d> grid_points;
  for (const Eigen::Vector2i& c : turningPoints(path.cells))
    grid_points.push_back(cs.grid().cellCenter(c.x(), c.y()));
  grid_points.front() = s.start;
  grid_points.back() = s.goal;
  const double grid_short = length(shortenPath(cs, grid_points));
  const double grid_dense = length(shortenPathDense(cs, grid_points));
  const LegResult q = makeQuadtreePlanner(cs, kMinCell)->plan(s.start, s.goal);
  if (q.status != PlanStatus::kOk) {
    state.SkipWithError(q.message.c_str());
    return;
  }
  const double qt_short = length(shortenPath(cs, q.points));
  const double qt_dense = length(shortenPathDense(cs, q.points));
  state.counters["expanded"] = static_cast<double>(path.expanded);
  state.counters["grid_raw_m"] = path.cost * cs.grid().resolution();
  state.counters["grid_short_m"] = grid_short;
  state.counters["qt_raw_m"] = length(q.points);
  state.counters["qt_short_m"] = qt_short;
  state.counters["grid_dense_m"] = grid_dense;
  state.counters["qt_dense_m"] = qt_dense;
  // Against the best-shortened grid path (densified, then line of sight).
  state.counters["qt_short_ratio"] = qt_short / grid_dense;
  state.counters["qt_dense_ratio"] = qt_dense / grid_dense;
}

void sizes(benchmark::internal::Benchmark* b) {
  b->Arg(1000)->Arg(2000)->Arg(4000);
  if (std::ifstream(std::string(P3DX_SOURCE_DIR) + "/maps/fifth_floor.yaml")) b->Arg(0);
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_QuadtreeBuild)->Apply(sizes);
BENCHMARK(BM_QuadtreeAStar)->Apply(sizes);
BENCHMARK(BM_QuadtreeBuildAndPlan)->Apply(sizes);
BENCHMARK(BM_QuadtreeShorten)->Apply(sizes);
BENCHMARK(BM_QuadtreeShortenDense)->Apply(sizes);
BENCHMARK(BM_GridAStar)->Apply(sizes);

}  // namespace
}  // namespace p3dx::planning::bench

BENCHMARK_MAIN();
