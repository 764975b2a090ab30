// OMPL adapters: the checks around a search (waypoints, connectivity, the configuration
// space's segment test) here; the OMPL search itself in a module loaded on first use
// (ompl_search.hpp says why).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "ompl_search.hpp"

#include "p3dx/io/module.hpp"
#include "p3dx/planning/path_planner.hpp"
#include "p3dx/planning/waypoint_check.hpp"

namespace p3dx::planning {
namespace {

// Motion checks every half cell (as ConfigSpace::segmentFree).
constexpr double kCheckResolutionCells = 0.5;
// Without a path at the time limit the search goes on, up to this many times the limit.
constexpr double kGiveUpFactor = 10.0;
// True when the free cells holding @p a and @p b are joined by 8-connected free cells (both
// must be free). Sampling planners cannot tell "no path" from "not found yet"; this answers
// at once for waypoints in separate parts of the free space. 8-connected, so that it never
// refuses a leg a planner could drive (a motion may cut between two diagonal cells).
bool freeConnected(const map::ConfigSpace& cspace, const Eigen::Vector2d& a,
                   const Eigen::Vector2d& b) {
  const map::OccupancyGrid& grid = cspace.grid();
  const int w = grid.width();
  const int h = grid.height();
  const std::vector<std::uint8_t>& free = cspace.freeMask();
  int ca = 0, ra = 0, cb = 0, rb = 0;
  if (!grid.worldToCell(a, ca, ra) || !grid.worldToCell(b, cb, rb)) return false;
  const auto index = [w](int c, int r) {
    return static_cast<std::size_t>(r) * static_cast<std::size_t>(w) + static_cast<std::size_t>(c);
  };
  const std::size_t from = index(ca, ra);
  const std::size_t to = index(cb, rb);
  if (free[from] == 0 || free[to] == 0) return false;
  std::vector<std::uint8_t> seen(free.size(), 0);
  std::vector<std::size_t> queue{from};
  seen[from] = 1;
  while (!queue.empty()) {
    const std::size_t i = queue.back();
    queue.pop_back();
    if (i == to) return true;
    const int c = static_cast<int>(i % static_cast<std::size_t>(w));
    const int r = static_cast<int>(i / static_cast<std::size_t>(w));
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        const int nc = c + dc;
        const int nr = r + dr;
        if (nc < 0 || nr < 0 || nc >= w || nr >= h) continue;
        const std::size_t n = index(nc, nr);
        if (free[n] == 0 || seen[n] != 0) continue;
        seen[n] = 1;
        queue.push_back(n);
      }
    }
  }
  return false;
}

ompl_module::CreateSearch loadSearch() {
  static_assert(sizeof(void*) == sizeof(ompl_module::CreateSearch), "dlsym's function pointers");
  const io::ModuleLocation where P3DX_OMPL_MODULE;
  return reinterpret_cast<ompl_module::CreateSearch>(
      io::moduleSymbol(where, ompl_module::kCreateSearchSymbol, "the OMPL planners"));
}

class OmplPlanner final : public PathPlanner {
 public:
  OmplPlanner(const map::ConfigSpace& cspace, PlannerKind kind, double time_limit_s, unsigned seed,
              const std::atomic<bool>* cancel)
      : cspace_(cspace), kind_(kind), time_limit_s_(time_limit_s), cancel_(cancel) {
    const map::OccupancyGrid& grid = cspace.grid();
    const double w = grid.width();
    const double h = grid.height();
    ompl_module::SearchSpace space;
    // World bounding box of the map (the origin may carry a yaw).
    space.lo = Eigen::Vector2d(1e300, 1e300);
    space.hi = Eigen::Vector2d(-1e300, -1e300);
    for (const Eigen::Vector2d& uv : {Eigen::Vector2d(0, 0), Eigen::Vector2d(w, 0),
                                      Eigen::Vector2d(0, h), Eigen::Vector2d(w, h)}) {
      const Eigen::Vector2d p = grid.gridToWorld(uv);
      space.lo = space.lo.cwiseMin(p);
      space.hi = space.hi.cwiseMax(p);
    }
    space.check_resolution_m = kCheckResolutionCells * grid.resolution();
    space.algorithm = kind == PlannerKind::kPrm       ? ompl_module::Algorithm::kPrm
                      : kind == PlannerKind::kBitStar ? ompl_module::Algorithm::kBitStar
                                                      : ompl_module::Algorithm::kRrtStar;
    const map::ConfigSpace* cs = &cspace_;
    space.valid = [cs](const Eigen::Vector2d& p) { return cs->isFreeAt(p); };
    search_.reset(loadSearch()(space, seed));
  }

  LegResult plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal) override {
    LegResult r;
    r.message = waypointProblem(cspace_, start, "start");
    if (!r.message.empty()) {
      r.status = PlanStatus::kStartInvalid;
      return r;
    }
    r.message = waypointProblem(cspace_, goal, "goal");
    if (!r.message.empty()) {
      r.status = PlanStatus::kGoalInvalid;
      return r;
    }
    const std::string leg = formatPoint(start) + " to " + formatPoint(goal);
    if (!freeConnected(cspace_, start, goal)) {
      r.status = PlanStatus::kNoPath;
      r.message = "no path from " + leg + ": they lie in separate parts of the free space";
      return r;
    }
    ompl_module::SearchResult found =
        search_->solve(start, goal, time_limit_s_, kGiveUpFactor, cancel_);
    if (found.outcome == ompl_module::Outcome::kCancelled) {
      r.status = PlanStatus::kCancelled;
      r.message = plannerName(kind_) + " search from " + leg + " cancelled";
      return r;
    }
    if (found.outcome != ompl_module::Outcome::kExact) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.2f s", kGiveUpFactor * time_limit_s_);
      r.status = found.outcome == ompl_module::Outcome::kTimeout ? PlanStatus::kTimeout
                                                                 : PlanStatus::kNoPath;
      r.message = plannerName(kind_) + " found no path from " + leg + " within " + buf + " (" +
                  found.status + ")";
      return r;
    }
    // OMPL checks motions by sampling; check again with the configuration space's own test,
    // falling back to the unsimplified path.
    for (std::vector<Eigen::Vector2d>* candidate : {&found.simplified, &found.unsimplified}) {
      std::vector<Eigen::Vector2d>& points = *candidate;
      points.front() = start;
      if ((points.back() - goal).norm() > 1e-9) points.push_back(goal);
      points.back() = goal;
      if (allSegmentsFree(points)) {
        r.status = PlanStatus::kOk;
        r.points = std::move(points);
        r.message.clear();
        return r;
      }
    }
    r.status = PlanStatus::kNoPath;
    r.message = plannerName(kind_) + " path from " + leg +
                " crosses an obstacle of the configuration space";
    return r;
  }

 private:
  bool allSegmentsFree(const std::vector<Eigen::Vector2d>& points) const {
    for (std::size_t i = 1; i < points.size(); ++i) {
      if (!cspace_.segmentFree(points[i - 1], points[i])) return false;
    }
    return true;
  }

  const map::ConfigSpace& cspace_;
  PlannerKind kind_;
  double time_limit_s_;
  const std::atomic<bool>* cancel_;
  std::unique_ptr<ompl_module::Search> search_;
};

}  // namespace

std::unique_ptr<PathPlanner> makeOmplPlanner(const map::ConfigSpace& cspace, PlannerKind kind,
                                             double time_limit_s, unsigned seed,
                                             const std::atomic<bool>* cancel) {
  if (kind == PlannerKind::kQuadtree) {
    throw std::invalid_argument("makeOmplPlanner: kQuadtree is not an OMPL planner");
  }
  if (!(time_limit_s > 0.0)) {
    throw std::invalid_argument("makeOmplPlanner: time limit must be > 0 s, got " +
                                std::to_string(time_limit_s));
  }
  // A time-limited run is not reproducible even when the seed takes effect: the number of
  // iterations depends on the machine's speed (and PRM grows its roadmap in a second thread).
  return std::make_unique<OmplPlanner>(cspace, kind, time_limit_s, seed, cancel);
}

}  // namespace p3dx::planning
