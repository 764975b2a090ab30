// p3plan MAP WAYPOINTS [options] > traj.csv
// Plans a P3-DX mission through the waypoints and writes the reference trajectory as CSV.
// Every error is one line on stderr with a non-zero exit status and nothing on stdout.

#include <malloc.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/cli.hpp"

#include "p3dx/geometry/polyline.hpp"
#include "p3dx/io/files.hpp"
#include "p3dx/io/memory.hpp"
#include "p3dx/map/config_space.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/mission/mission.hpp"
#include "p3dx/mission/waypoints.hpp"
#include "p3dx/planning/quadtree.hpp"
#include "p3dx/report/mission_render.hpp"
#include "p3dx/robot/p3dx_params.hpp"
#include "p3dx/trajectory/trajectory.hpp"

namespace {

// The names of a planning::plannerNames()-style table, for CLI11's IsMember check.
template <typename E>
std::vector<std::string> names(const std::vector<std::pair<std::string, E>>& table) {
  std::vector<std::string> out;
  for (const auto& entry : table) out.push_back(entry.first);
  return out;
}

// The value of a name already checked by IsMember.
template <typename E>
E lookup(const std::vector<std::pair<std::string, E>>& table, const std::string& name) {
  for (const auto& [n, e] : table) {
    if (n == name) return e;
  }
  return table.front().second;
}

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// CPU time of this thread, ms: the stage figures of --timing, comparable on a loaded machine.
double cpuMs() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// Prints one line (newlines flattened) and returns the exit status for errors.
int fail(const std::string& message, int status = 1) {
  std::string line = message;
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  std::cerr << "p3plan: " << line << '\n';
  return status;
}

// "value must be a number in (lo, hi]" (or [lo, hi]) with the offending text, for CLI11.
// The ranges are the P3-DX's (include/p3dx/robot/p3dx_params.hpp) and the daemon
// configuration's for the same keys (docs/robustness.md), so that no option can make a plan
// run for minutes and die of bad_alloc.
CLI::Validator numberIn(double lo, bool lo_inclusive, double hi) {
  return CLI::Validator(
      [lo, lo_inclusive, hi](std::string& text) -> std::string {
        double v = 0.0;
        const bool parsed = p3dx::apps::parseFiniteNumber(text, v);
        if (parsed && (lo_inclusive ? v >= lo : v > lo) && v <= hi) return {};
        char msg[160];
        std::snprintf(msg, sizeof msg, "must be a number in %s%g, %g], got '%s'",
                      lo_inclusive ? "[" : "(", lo, hi, text.c_str());
        return msg;
      },
      "NUMBER");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace p3dx;
  const CLI::Validator positive = numberIn(0.0, false, 1e9);
  CLI::App app{
      "p3plan: plans a Pioneer P3-DX mission through waypoints on an occupancy map and writes "
      "the reference trajectory (t,x,y,theta,v,omega,curvature,s) as CSV on stdout."};
  std::string map_path;
  std::string waypoints_path;
  std::string planner_name = "quadtree";
  std::string interp_name = "pchip";
  bool raw = false;
  bool centroids = false;
  int min_cell_px = 10;
  double min_cell_m = 0.0;
  double margin = 0.05;
  mission::MissionOptions opt;
  double resolution = 0.05;
  std::string render_path;
  std::string output_path;
  bool quiet = false;
  bool timing = false;
  app.add_option("MAP", map_path, "map: ROS map_server .yaml, or a .pgm/.png image")->required();
  app.add_option("WAYPOINTS", waypoints_path, "waypoints file: 'x y' in metres per line")
      ->required();
  app.add_option("--planner", planner_name, "quadtree | rrtstar | prm | bitstar")
      ->check(CLI::IsMember(names(planning::plannerNames())))
      ->capture_default_str();
  app.add_option("--interp", interp_name, "pchip | spline")
      ->check(CLI::IsMember(names(mission::interpNames())))
      ->capture_default_str();
  app.add_flag("--raw", raw, "keep the planner's path (no line-of-sight shortening)");
  app.add_flag("--centroids", centroids,
               "quadtree: the centroid method (as p3dxd plans), not the search through the free "
               "pixels of partly free cells");
  auto* cell_px = app.add_option("--min-cell", min_cell_px, "quadtree minimum cell side, pixels")
                      ->check(numberIn(0.0, false, 1000.0))
                      ->capture_default_str();
  app.add_option("--min-cell-m", min_cell_m, "quadtree minimum cell side, metres")
      ->check(positive)
      ->excludes(cell_px);
  app.add_option("--margin", margin, "clearance kept beyond the robot radius, m")
      ->check(numberIn(0.0, true, 2.0))
      ->capture_default_str();
  app.add_option("--speed", opt.speed, "cruise speed, m/s")
      ->check(numberIn(0.01, true, robot::kMaxVelocity))
      ->capture_default_str();
  app.add_option("--max-omega", opt.max_omega, "|omega| limit, rad/s")
      ->check(numberIn(0.01, true, robot::kMaxOmega))
      ->capture_default_str();
  app.add_option("--max-accel", opt.max_accel, "acceleration limit, m/s^2")
      ->check(numberIn(0.01, true, 10.0))
      ->capture_default_str();
  app.add_option("--dt", opt.dt, "sample period, s")
      ->check(numberIn(0.001, true, 1.0))
      ->capture_default_str();
  app.add_option("--time-limit", opt.ompl_time_limit, "OMPL time limit per leg, s")
      ->check(numberIn(0.0, false, 600.0))
      ->capture_default_str();
  app.add_option("--seed", opt.ompl_seed, "OMPL random seed")->capture_default_str();
  app.add_option("--resolution", resolution, "m/px for a bare image without a YAML")
      ->check(positive)
      ->capture_default_str();
  // The renderer writes PNG whatever the name says: a plan.jpg that is a PNG fools viewers. A
  // name without an extension (a device, a pipe) is taken.
  const CLI::Validator png_name(
      [](std::string& path) {
        std::string ext = std::filesystem::path(path).extension().string();
        for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        return ext.empty() || ext == ".png"
                   ? std::string()
                   : "'" + path + "' ends in " + ext + ", but a PNG is written";
      },
      "FILE.png");
  app.add_option("--render", render_path, "write a PNG of the plan")->check(png_name);
  app.add_flag("--quiet,-q", quiet, "no diagnostics on stderr");
  app.add_flag("--timing", timing,
               "print the time of every stage on stderr (one 'p3plan: timing' line), also with "
               "--quiet");
  app.add_option("-o,--output", output_path, "write the CSV to FILE instead of stdout");
  p3dx::apps::addVersion(app, "p3plan");
  if (const int rc = p3dx::apps::parseCommandLine(app, "p3plan", argc, argv); rc >= 0) return rc;
  // One short run with a few large buffers (a 16 MB map, 48 MB of configuration space) and many
  // medium ones (the trajectory's): served from the heap and kept there when freed, instead of
  // fresh mmap()ed pages for each, whose page faults cost more than the planning on a virtual
  // machine (docs/performance.md).
  ::mallopt(M_MMAP_THRESHOLD, 512 * 1024 * 1024);
  ::mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  const auto t_start = Clock::now();
  std::ostringstream diag;
  char buf[512];
  double load_ms = 0.0;  // wall, for the diagnostics
  double cspace_ms = 0.0;
  double render_ms = 0.0;
  double load_cpu = 0.0;  // CPU, for --timing
  double cspace_cpu = 0.0;
  double waypoints_cpu = 0.0;
  double csv_cpu = 0.0;
  double render_cpu = 0.0;

  // Map and configuration space.
  auto t0 = Clock::now();
  double c0 = cpuMs();
  std::unique_ptr<map::ConfigSpace> cspace;
  try {
    map::LoadOptions load;
    load.default_resolution = resolution;
    map::OccupancyGrid grid = map::loadMap(map_path, load);
    load_ms = msSince(t0);
    load_cpu = cpuMs() - c0;
    std::snprintf(buf, sizeof buf,
                  "map %s: %d x %d px at %.3f m/px (%.1f x %.1f m), loaded in %.1f ms\n",
                  map_path.c_str(), grid.width(), grid.height(), grid.resolution(),
                  grid.width() * grid.resolution(), grid.height() * grid.resolution(), load_ms);
    diag << buf;
    t0 = Clock::now();
    c0 = cpuMs();
    cspace = std::make_unique<map::ConfigSpace>(
        std::move(grid), map::ConfigSpaceParams{robot::kRobotRadius, margin});
    cspace_ms = msSince(t0);
    cspace_cpu = cpuMs() - c0;
    std::snprintf(buf, sizeof buf,
                  "configuration space: robot radius %.2f m + margin %.2f m, built in %.1f ms\n",
                  robot::kRobotRadius, margin, cspace_ms);
    diag << buf;
  } catch (const map::MapError& e) {
    return fail(e.what());
  } catch (const std::exception& e) {
    return fail(map_path + ": " + e.what());
  }
  const double res_m = cspace->grid().resolution();

  std::vector<Eigen::Vector2d> waypoints;
  c0 = cpuMs();
  try {
    waypoints = mission::readWaypoints(waypoints_path);
    waypoints_cpu = cpuMs() - c0;
  } catch (const std::exception& e) {
    return fail(e.what());
  }

  opt.planner = lookup(planning::plannerNames(), planner_name);
  opt.interp = lookup(mission::interpNames(), interp_name);
  opt.shorten = !raw;
  opt.pixel_passages = !centroids;
  if (min_cell_m > 0.0) {
    const long px = std::lround(min_cell_m / res_m);
    if (px < 1) {
      std::snprintf(buf, sizeof buf, "--min-cell-m %g is less than one pixel (%.3f m/px)",
                    min_cell_m, res_m);
      return fail(buf, 2);
    }
    min_cell_px = static_cast<int>(px);
  }
  opt.min_cell_px = min_cell_px;

  mission::MissionResult result;
  try {
    result = mission::planMission(*cspace, waypoints, opt);
  } catch (const std::exception& e) {
    return fail(e.what(), 2);
  }
  if (!result.ok) return fail(waypoints_path + ": " + result.error);

  c0 = cpuMs();
  const std::string csv = trajectory::csvText(result.trajectory);
  csv_cpu = cpuMs() - c0;

  if (!render_path.empty()) {
    t0 = Clock::now();
    c0 = cpuMs();
    try {
      report::RenderInput in;
      in.cspace = cspace.get();
      in.result = &result;
      in.waypoints = &waypoints;
      in.tree = result.quadtree.get();  // the planner's own: no second decomposition
      std::snprintf(buf, sizeof buf, "%s  |  %s + %s%s  |  path %.1f m  |  %.1f s",
                    map_path.c_str(), planner_name.c_str(), interp_name.c_str(),
                    raw ? " (raw)" : "", result.path_length_m, result.trajectory.back().t);
      in.title = buf;
      in.cruise_speed = opt.speed;
      report::renderMission(in, render_path);
    } catch (const std::exception& e) {
      return fail(e.what());
    }
    render_ms = msSince(t0);
    render_cpu = cpuMs() - c0;
    std::snprintf(buf, sizeof buf, "render %s written in %.1f ms\n", render_path.c_str(),
                  render_ms);
    diag << buf;
  }

  // Every write checked; a file is replaced only whole (docs/robustness.md).
  c0 = cpuMs();
  if (!output_path.empty()) {
    try {
      io::writeFileAtomic(output_path, csv);
    } catch (const io::FileError& e) {
      return fail(std::string("cannot write the trajectory: ") + e.what());
    }
  } else {
    const int err = io::writeAll(STDOUT_FILENO, csv.data(), csv.size());
    if (err != 0)
      return fail(std::string("cannot write the trajectory to stdout: ") + std::strerror(err));
  }
  csv_cpu += cpuMs() - c0;

  if (!quiet) {
    if (opt.planner == planning::PlannerKind::kQuadtree) {
      std::snprintf(buf, sizeof buf,
                    "planner quadtree: min cell %d px (%.2f m), %d leaves, %d free\n",
                    opt.min_cell_px, opt.min_cell_px * res_m, result.quadtree_leaves,
                    result.quadtree_free_leaves);
      for (const auto& leg : result.refined_legs) {
        diag << buf;  // the line before, then this leg's
        std::snprintf(buf, sizeof buf,
                      "planner quadtree: leg %d runs through %d px cells finer than the "
                      "minimum (a narrow passage, a diagonal corridor or close along a wall)\n",
                      leg.leg, leg.min_cell_px);
      }
    } else {
      std::snprintf(buf, sizeof buf, "planner %s: %.2f s per leg, seed %u\n", planner_name.c_str(),
                    opt.ompl_time_limit, opt.ompl_seed);
    }
    diag << buf;
    std::snprintf(
        buf, sizeof buf, "path: %zu waypoints, raw %zu points %.2f m, %s %zu points %.2f m\n",
        waypoints.size(), result.raw_path.size(), geometry::polylineLength(result.raw_path),
        raw ? "kept" : "shortened", result.path.size(), result.path_length_m);
    diag << buf;
    double min_clear = 1e9;
    double max_omega = 0.0;
    double max_v = 0.0;
    for (const trajectory::Sample& s : result.trajectory) {
      // Exact only where it could be a new minimum (a clearance costs its size in cells).
      if (!cspace->hasClearance({s.x, s.y}, min_clear)) {
        min_clear = std::min(min_clear, cspace->clearanceAt({s.x, s.y}));
      }
      max_omega = std::max(max_omega, std::abs(s.omega));
      max_v = std::max(max_v, s.v);
    }
    const trajectory::Sample& last = result.trajectory.back();
    std::snprintf(buf, sizeof buf,
                  "trajectory %s: %zu samples, %.2f m in %.1f s, max v %.2f m/s, max |omega| "
                  "%.2f rad/s, min clearance %.2f m\n",
                  interp_name.c_str(), result.trajectory.size(), last.s, last.t, max_v, max_omega,
                  min_clear);
    diag << buf;
    std::snprintf(buf, sizeof buf, "planMission %.1f ms, total %.1f ms\n", result.plan_time_s * 1e3,
                  msSince(t_start));
    diag << buf;
    std::istringstream lines(diag.str());
    for (std::string l; std::getline(lines, l);) std::cerr << "p3plan: " << l << '\n';
  }
  if (timing) {
    // One line for bench/planning: the CPU time of every stage (ms), then main's wall time and
    // the process's CPU time and peak memory so far (the start-up before main is only in the
    // last two; the benchmark measures the whole process from outside too).
    rusage ru{};
    ::getrusage(RUSAGE_SELF, &ru);
    const double cpu_ms = 1e3 * (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                          1e-3 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
    std::snprintf(buf, sizeof buf,
                  "p3plan: timing (CPU ms) load=%.2f cspace=%.2f waypoints=%.2f setup=%.2f "
                  "search=%.2f shorten=%.2f trajectory=%.2f csv=%.2f render=%.2f; main wall "
                  "%.2f ms, process CPU %.2f ms, peak RSS %.1f MB\n",
                  load_cpu, cspace_cpu, waypoints_cpu, result.setup_time_s * 1e3,
                  result.search_time_s * 1e3, result.shorten_time_s * 1e3,
                  result.trajectory_time_s * 1e3, csv_cpu, render_cpu, msSince(t_start), cpu_ms,
                  static_cast<double>(io::peakResidentBytes()) / (1024.0 * 1024.0));
    std::cerr << buf;
  }
  return 0;
}
