// planning_grid_plan MAP WAYPOINTS: the baseline as a whole process, for the whole-process
// benchmark beside p3plan (planning_process_bench). The same map reader and configuration space
// as p3plan, then per leg 8-connected grid A* (grid_astar.hpp) and the same shortening as the
// mission (the grid path's turning points, densified, line of sight). Prints one line on stderr:
// "grid: path L m, load=.. cspace=.. search=.. shorten=.. (ms)"; exit 1 when a leg has no path.

#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "grid_astar.hpp"
#include "p3dx/geometry/polyline.hpp"
#include "p3dx/io/memory.hpp"
#include "p3dx/map/config_space.hpp"
#include "p3dx/mission/waypoints.hpp"
#include "p3dx/planning/shortening.hpp"
#include "p3dx/robot/p3dx_params.hpp"

int main(int argc, char** argv) {
  using namespace p3dx;
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  };
  if (argc != 3) {
    std::fprintf(stderr, "usage: planning_grid_plan MAP WAYPOINTS\n");
    return 2;
  }
  try {
    auto t = Clock::now();
    map::OccupancyGrid grid = map::loadMap(argv[1]);
    const double load_ms = ms(t);
    t = Clock::now();
    const map::ConfigSpace cs(std::move(grid), map::ConfigSpaceParams{robot::kRobotRadius, 0.05});
    const double cspace_ms = ms(t);
    const std::vector<Eigen::Vector2d> wps = mission::readWaypoints(argv[2]);
    double search_ms = 0.0;
    double shorten_ms = 0.0;
    std::vector<Eigen::Vector2d> path;
    for (std::size_t i = 0; i + 1 < wps.size(); ++i) {
      const Eigen::Vector2d a = cs.grid().worldToGrid(wps[i]);
      const Eigen::Vector2d b = cs.grid().worldToGrid(wps[i + 1]);
      t = Clock::now();
      const planning::bench::GridPath g =
          planning::bench::gridAStar(cs.freeMask(), cs.grid().width(), cs.grid().height(),
                                     {static_cast<int>(a.x()), static_cast<int>(a.y())},
                                     {static_cast<int>(b.x()), static_cast<int>(b.y())});
      search_ms += ms(t);
      if (!g.found) {
        std::fprintf(stderr, "grid: no path for leg %zu\n", i + 1);
        return 1;
      }
      t = Clock::now();
      std::vector<Eigen::Vector2d> pts;
      for (const Eigen::Vector2i& c : planning::bench::turningPoints(g.cells)) {
        pts.push_back(cs.grid().cellCenter(c.x(), c.y()));
      }
      pts.front() = wps[i];
      pts.back() = wps[i + 1];
      if (pts.size() < 2) pts.push_back(wps[i + 1]);
      const std::vector<Eigen::Vector2d> leg = planning::shortenPathDense(cs, pts);
      shorten_ms += ms(t);
      for (std::size_t k = path.empty() ? 0 : 1; k < leg.size(); ++k) path.push_back(leg[k]);
    }
    std::fprintf(stderr,
                 "grid: path %.3f m, load=%.2f cspace=%.2f search=%.2f shorten=%.2f (ms), peak "
                 "RSS %.1f MB\n",
                 geometry::polylineLength(path), load_ms, cspace_ms, search_ms, shorten_ms,
                 static_cast<double>(io::peakResidentBytes()) / (1024.0 * 1024.0));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "planning_grid_plan: %s\n", e.what());
    return 1;
  }
  return 0;
}
