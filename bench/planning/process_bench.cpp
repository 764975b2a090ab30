// Whole-process benchmark: the p3plan binary (what a user waits for) against the 8-connected
// grid A* baseline as a process (planning_grid_plan), on generated floors of 1000^2, 2000^2,
// 4000^2 and 9000 x 6000 px (bench/planning/office_map.hpp: streets between blocks, a mission of
// four waypoints corner to corner), a two-wing floor joined by 0.9 m doors, an open hall, the
// project's fifth floor and the public maps (P3DX_SHARED_MAPS, when there). Wall time per run
// (manual time), peak resident memory (the program's own figure), CPU time, p3plan's own stage
// figures (--timing), the path lengths and their ratio to the shortened grid path. Maps are
// written once per build under the build tree.

#include <benchmark/benchmark.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <queue>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "office_map.hpp"
#include "p3dx/map/config_space.hpp"
#include "p3dx/map/occupancy_grid.hpp"

extern char** environ;

namespace p3dx::planning::bench {
namespace {

namespace fs = std::filesystem;

struct Floor {
  std::string name;
  std::string yaml;
  std::string mission;
  long long pixels = 0;
};

struct Run {
  bool ok = false;
  double wall_s = 0.0;
  double cpu_s = 0.0;
  std::string err;
};

// Runs argv with stderr into a file, waits, and measures its time from outside.
Run runProcess(const std::vector<std::string>& args) {
  Run r;
  const std::string err_path = std::string(P3DX_BENCH_DIR) + "/stderr.txt";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) != 0) {
    posix_spawn_file_actions_destroy(&fa);
    r.err = "cannot start " + args[0];
    return r;
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  posix_spawn_file_actions_destroy(&fa);
  r.cpu_s =
      ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  std::ifstream in(err_path);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  r.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return r;
}

double number(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (std::regex_search(text, m, std::regex(pattern))) return std::stod(m[1]);
  return std::nan("");
}

// A mission over the largest free region of a real map: a point of it, the point farthest from
// it (4-connected steps), the farthest from that, and the farthest from both: three long legs.
std::vector<Eigen::Vector2d> farMission(const map::ConfigSpace& cs) {
  const int w = cs.grid().width();
  const int h = cs.grid().height();
  const auto& mask = cs.freeMask();
  const std::size_t n = mask.size();
  // The 4-connected neighbours of cell u inside the map.
  auto forEachNeighbour = [w, h](std::size_t u, auto&& fn) {
    const int c = static_cast<int>(u % w);
    const int r = static_cast<int>(u / w);
    if (c + 1 < w) fn(u + 1);
    if (c > 0) fn(u - 1);
    if (r + 1 < h) fn(u + w);
    if (r > 0) fn(u - w);
  };
  std::vector<int> label(n, -1);
  int best_label = -1;
  std::size_t best_size = 0;
  std::size_t best_seed = 0;
  int next = 0;
  for (std::size_t s = 0; s < n; ++s) {
    if (!mask[s] || label[s] >= 0) continue;
    std::size_t size = 0;
    std::deque<std::size_t> q{s};
    label[s] = next;
    while (!q.empty()) {
      const std::size_t u = q.front();
      q.pop_front();
      ++size;
      forEachNeighbour(u, [&](std::size_t v) {
        if (mask[v] && label[v] < 0) {
          label[v] = next;
          q.push_back(v);
        }
      });
    }
    if (size > best_size) {
      best_size = size;
      best_label = next;
      best_seed = s;
    }
    ++next;
  }
  auto distancesFrom = [&](const std::vector<std::size_t>& sources) {
    std::vector<int> d(n, -1);
    std::deque<std::size_t> q;
    for (std::size_t s : sources) {
      d[s] = 0;
      q.push_back(s);
    }
    while (!q.empty()) {
      const std::size_t u = q.front();
      q.pop_front();
      forEachNeighbour(u, [&](std::size_t v) {
        if (label[v] == best_label && d[v] < 0) {
          d[v] = d[u] + 1;
          q.push_back(v);
        }
      });
    }
    std::size_t far = sources.front();
    for (std::size_t i = 0; i < n; ++i) {
      if (d[i] > d[far]) far = i;
    }
    return far;
  };
  const std::size_t a = distancesFrom({best_seed});
  const std::size_t b = distancesFrom({a});
  const std::size_t c = distancesFrom({a, b});
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i : {a, b, c}) {
    out.push_back(cs.grid().cellCenter(static_cast<int>(i % w), static_cast<int>(i / w)));
  }
  return out;
}

void writeMission(const std::string& path, const std::vector<Eigen::Vector2d>& pts) {
  std::ofstream out(path);
  out.precision(10);
  for (const Eigen::Vector2d& p : pts) out << p.x() << ' ' << p.y() << '\n';
}

// A map scaled up k times (each cell k x k cells, resolution / k), as a large real floor.
map::OccupancyGrid scaled(const map::OccupancyGrid& g, int k) {
  map::OccupancyGrid out(g.width() * k, g.height() * k, g.resolution() / k, g.origin());
  for (int r = 0; r < out.height(); ++r)
    for (int c = 0; c < out.width(); ++c) out.set(c, r, g.at(c / k, r / k));
  return out;
}

std::vector<Floor>& floors() {
  static std::vector<Floor> all;
  if (!all.empty()) return all;
  const std::string dir = std::string(P3DX_BENCH_DIR) + "/floors";
  fs::create_directories(dir);
  auto generated = [&](const std::string& name, OfficeMap m) {
    const std::string stem = dir + "/" + name;
    if (!fs::exists(stem + ".pgm")) map::saveMap(m.grid, stem + ".yaml");
    writeMission(stem + "_mission.txt", m.mission);
    all.push_back({name, stem + ".yaml", stem + "_mission.txt",
                   static_cast<long long>(m.grid.width()) * m.grid.height()});
  };
  generated("office_1000", makeOfficeMap(1000, 1000, 0.05, 1));
  generated("office_2000", makeOfficeMap(2000, 2000, 0.05, 1));
  generated("office_4000", makeOfficeMap(4000, 4000, 0.05, 1));
  generated("office_9000x6000", makeOfficeMap(9000, 6000, 0.05, 1));
  generated("wings_2000x1200", makeWingsMap(2000, 1200));
  generated("hall_2000", makeHallMap(2000, 2000));
  const std::string src = P3DX_SOURCE_DIR;
  all.push_back({"fifth_floor", src + "/maps/fifth_floor.yaml",
                 src + "/maps/fifth_floor_mission.txt", 800 * 500});
  const std::string shared = P3DX_SHARED_MAPS;
  for (const char* name : {"intel_lab", "willow_garage", "utexas_gdc3", "mit_stata_basement"}) {
    const std::string yaml = shared + "/" + name + ".yaml";
    if (!fs::exists(yaml)) continue;
    const map::OccupancyGrid g = map::loadMap(yaml);
    const std::string mission = dir + "/" + name + "_mission.txt";
    writeMission(mission, farMission(map::ConfigSpace(g, {})));
    all.push_back({name, yaml, mission, static_cast<long long>(g.width()) * g.height()});
    if (std::string(name) == "willow_garage") {
      // Five times finer: the size of a large building at 0.01 m/px.
      const std::string stem = dir + "/willow_garage_x5";
      const map::OccupancyGrid big = scaled(g, 5);
      if (!fs::exists(stem + ".pgm")) map::saveMap(big, stem + ".yaml");
      std::vector<Eigen::Vector2d> pts = farMission(map::ConfigSpace(g, {}));
      writeMission(stem + "_mission.txt", pts);
      all.push_back({"willow_garage_x5", stem + ".yaml", stem + "_mission.txt",
                     static_cast<long long>(big.width()) * big.height()});
    }
  }
  return all;
}

// Grid path lengths per floor, measured once by the baseline benchmark, for the ratios.
std::map<std::string, double>& gridLengths() {
  static std::map<std::string, double> m;
  return m;
}

// The peak memory is the program's own (its "peak RSS N MB"): wait4's ru_maxrss also counts
// this benchmark's memory, which the child shares until its exec (posix_spawn).
void report(benchmark::State& state, const Floor& f, const std::vector<Run>& runs) {
  double rss = 0.0;
  double cpu = 0.0;
  for (const Run& r : runs) {
    rss = std::max(rss, number(r.err, "peak RSS ([0-9.]+) MB"));
    cpu += r.cpu_s;
  }
  state.counters["peak_MB"] = rss;
  state.counters["bytes_per_px"] = rss * 1024.0 * 1024.0 / static_cast<double>(f.pixels);
  state.counters["cpu_ms"] = 1e3 * cpu / static_cast<double>(runs.size());
  state.counters["Mpx"] = static_cast<double>(f.pixels) / 1e6;
}

// Runs @p argv once per benchmark iteration, timing each by its wall clock; false (the
// benchmark skipped with @p what's error) when a run fails.
bool timedRuns(benchmark::State& state, const std::vector<std::string>& argv, const char* what,
               std::vector<Run>& runs) {
  for (auto _ : state) {
    Run r = runProcess(argv);
    if (!r.ok) {
      state.SkipWithError((std::string(what) + " failed: " + r.err).c_str());
      return false;
    }
    state.SetIterationTime(r.wall_s);
    runs.push_back(r);
  }
  return true;
}

void BM_P3plan(benchmark::State& state, std::size_t index, const char* interp) {
  const Floor& f = floors()[index];
  std::vector<Run> runs;
  if (!timedRuns(
          state,
          {P3DX_P3PLAN, f.yaml, f.mission, "--interp", interp, "--timing", "-o", "/dev/null"},
          "p3plan", runs)) {
    return;
  }
  report(state, f, runs);
  const std::string& e = runs.back().err;
  for (const char* key : {"load", "cspace", "setup", "search", "shorten", "trajectory", "csv"}) {
    state.counters[std::string(key) + "_ms"] = number(e, std::string(" ") + key + "=([0-9.]+)");
  }
  const double path = number(e, "shortened [0-9]+ points ([0-9.]+) m");
  const double traj = number(e, "samples, ([0-9.]+) m in");
  state.counters["path_m"] = path;
  state.counters["traj_m"] = traj;
  const auto it = gridLengths().find(f.name);
  if (it != gridLengths().end()) {
    state.counters["path_ratio"] = path / it->second;
    state.counters["traj_ratio"] = traj / it->second;
  }
}

void BM_GridBaseline(benchmark::State& state, std::size_t index) {
  const Floor& f = floors()[index];
  std::vector<Run> runs;
  if (!timedRuns(state, {P3DX_GRID_PLAN, f.yaml, f.mission}, "grid baseline", runs)) return;
  report(state, f, runs);
  const std::string& e = runs.back().err;
  const double path = number(e, "path ([0-9.]+) m");
  gridLengths()[f.name] = path;
  state.counters["path_m"] = path;
  for (const char* key : {"load", "cspace", "search", "shorten"}) {
    state.counters[std::string(key) + "_ms"] = number(e, std::string(" ") + key + "=([0-9.]+)");
  }
}

// Registered at start: baseline first (its path lengths feed the ratios), then p3plan with
// pchip and with the spline. The baseline runs once per map (it takes seconds), p3plan
// P3DX_BENCH_REPS times (default 5).
int registerAll() {
  const char* reps_env = std::getenv("P3DX_BENCH_REPS");
  const int reps = reps_env != nullptr ? std::max(1, std::atoi(reps_env)) : 5;
  const std::vector<Floor>& all = floors();
  for (std::size_t i = 0; i < all.size(); ++i) {
    benchmark::RegisterBenchmark(("grid_baseline/" + all[i].name).c_str(), BM_GridBaseline, i)
        ->UseManualTime()
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
    for (const char* interp : {"pchip", "spline"}) {
      benchmark::RegisterBenchmark(("p3plan_" + std::string(interp) + "/" + all[i].name).c_str(),
                                   BM_P3plan, i, interp)
          ->UseManualTime()
          ->Iterations(1)
          ->Repetitions(std::string(interp) == "pchip" ? reps : 1)
          ->ReportAggregatesOnly(false)
          ->Unit(benchmark::kMillisecond);
    }
  }
  return 0;
}

}  // namespace
}  // namespace p3dx::planning::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  p3dx::planning::bench::registerAll();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
