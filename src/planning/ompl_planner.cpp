// OMPL adapters. OMPL headers stay in this file; the public header only names PlannerKind.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "p3dx/planning/path_planner.hpp"
#include "p3dx/planning/waypoint_check.hpp"

namespace p3dx::planning {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// Motion checks every half cell (as ConfigSpace::segmentFree).
constexpr double kCheckResolutionCells = 0.5;
// The simplified path is interpolated so that consecutive points are at most this far apart (m).
constexpr double kMaxPointSpacing = 0.5;
// Without a path at the time limit the search goes on, up to this many times the limit.
constexpr double kGiveUpFactor = 10.0;
// How often (s) a second thread evaluates the time budget, so that the planners' loops only
// read a flag.
constexpr double kBudgetCheckPeriodS = 0.005;

std::vector<Eigen::Vector2d> toPoints(const og::PathGeometric& path) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(path.getStateCount());
  for (std::size_t i = 0; i < path.getStateCount(); ++i) {
    const auto* s = path.getState(i)->as<ob::RealVectorStateSpace::StateType>();
    out.emplace_back(s->values[0], s->values[1]);
  }
  return out;
}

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

// Sets OMPL's (process-wide) console level for a scope; OMPL's informational output would
// flood the diagnostics on stderr.
class ScopedOmplLogLevel {
 public:
  explicit ScopedOmplLogLevel(ompl::msg::LogLevel level) : saved_(ompl::msg::getLogLevel()) {
    ompl::msg::setLogLevel(level);
  }
  ~ScopedOmplLogLevel() { ompl::msg::setLogLevel(saved_); }
  ScopedOmplLogLevel(const ScopedOmplLogLevel&) = delete;
  ScopedOmplLogLevel& operator=(const ScopedOmplLogLevel&) = delete;

 private:
  ompl::msg::LogLevel saved_;
};

class OmplPlanner final : public PathPlanner {
 public:
  OmplPlanner(const map::ConfigSpace& cspace, PlannerKind kind, double time_limit_s,
              const std::atomic<bool>* cancel)
      : cspace_(cspace), kind_(kind), time_limit_s_(time_limit_s), cancel_(cancel) {
    const map::OccupancyGrid& grid = cspace.grid();
    const double w = grid.width();
    const double h = grid.height();
    // World bounding box of the map (the origin may carry a yaw).
    Eigen::Vector2d lo(1e300, 1e300);
    Eigen::Vector2d hi(-1e300, -1e300);
    for (const Eigen::Vector2d& uv : {Eigen::Vector2d(0, 0), Eigen::Vector2d(w, 0),
                                      Eigen::Vector2d(0, h), Eigen::Vector2d(w, h)}) {
      const Eigen::Vector2d p = grid.gridToWorld(uv);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, lo.x());
    bounds.setLow(1, lo.y());
    bounds.setHigh(0, hi.x());
    bounds.setHigh(1, hi.y());
    space->setBounds(bounds);
    space->setLongestValidSegmentFraction(kCheckResolutionCells * grid.resolution() /
                                          space->getMaximumExtent());
    setup_ = std::make_unique<og::SimpleSetup>(space);
    const map::ConfigSpace* cs = &cspace_;
    setup_->setStateValidityChecker([cs](const ob::State* s) {
      const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
      return cs->isFreeAt(Eigen::Vector2d(v->values[0], v->values[1]));
    });
    const ob::SpaceInformationPtr& si = setup_->getSpaceInformation();
    switch (kind) {
      case PlannerKind::kRrtStar:
        setup_->setPlanner(std::make_shared<og::RRTstar>(si));
        break;
      case PlannerKind::kPrm:
        setup_->setPlanner(std::make_shared<og::PRM>(si));
        break;
      case PlannerKind::kBitStar:
        setup_->setPlanner(std::make_shared<og::BITstar>(si));
        break;
      case PlannerKind::kQuadtree:
        break;
    }
    setup_->setup();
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
    const ScopedOmplLogLevel quiet(ompl::msg::LOG_ERROR);
    setup_->clear();
    ob::ScopedState<> s(setup_->getStateSpace());
    ob::ScopedState<> g(setup_->getStateSpace());
    s[0] = start.x();
    s[1] = start.y();
    g[0] = goal.x();
    g[1] = goal.y();
    setup_->setStartAndGoalStates(s, g);
    // The planners poll the condition in their loops (every iteration), so a raised flag
    // ends the search within one iteration. The time limit is the budget for improving a
    // path (these planners are anytime); a search that has no path yet goes on up to
    // kGiveUpFactor times the limit, so that a loaded machine (fewer iterations per second)
    // still finds the path an idle one finds, only later.
    const std::atomic<bool>* cancel = cancel_;
    const ob::ProblemDefinitionPtr& pdef = setup_->getProblemDefinition();
    const double limit_s = time_limit_s_;
    const auto t0 = std::chrono::steady_clock::now();
    const ob::PlannerTerminationCondition budget(
        [pdef, limit_s, t0] {
          const double elapsed_s =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          if (elapsed_s < limit_s) return false;
          return pdef->hasExactSolution() || elapsed_s >= kGiveUpFactor * limit_s;
        },
        kBudgetCheckPeriodS);
    const ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
        budget, ob::PlannerTerminationCondition([cancel] {
          return cancel != nullptr && cancel->load(std::memory_order_relaxed);
        }));
    const ob::PlannerStatus status = setup_->solve(ptc);
    if (cancel != nullptr && cancel->load()) {
      r.status = PlanStatus::kCancelled;
      r.message = plannerName(kind_) + " search from " + leg + " cancelled";
      return r;
    }
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.2f s", kGiveUpFactor * time_limit_s_);
      r.status =
          status == ob::PlannerStatus::TIMEOUT || status == ob::PlannerStatus::APPROXIMATE_SOLUTION
              ? PlanStatus::kTimeout
              : PlanStatus::kNoPath;
      r.message = plannerName(kind_) + " found no path from " + leg + " within " + buf + " (" +
                  status.asString() + ")";
      return r;
    }
    const std::vector<Eigen::Vector2d> unsimplified = toPoints(setup_->getSolutionPath());
    setup_->simplifySolution();
    og::PathGeometric& path = setup_->getSolutionPath();
    const double length = path.length();
    path.interpolate(static_cast<unsigned>(std::ceil(length / kMaxPointSpacing)) + 1);
    // OMPL checks motions by sampling; check again with the configuration space's own test,
    // falling back to the unsimplified path.
    for (std::vector<Eigen::Vector2d> points : {toPoints(path), unsimplified}) {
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
  std::unique_ptr<og::SimpleSetup> setup_;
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
  {
    // OMPL's seed is process-wide and takes effect only before OMPL's first random generator is
    // created (later calls are ignored, with an error message we silence). Even when it takes
    // effect a time-limited run is not reproducible: the number of iterations depends on the
    // machine's speed (and PRM grows its roadmap in a second thread).
    const ScopedOmplLogLevel quiet(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed);
  }
  const ScopedOmplLogLevel quiet(ompl::msg::LOG_ERROR);
  return std::make_unique<OmplPlanner>(cspace, kind, time_limit_s, cancel);
}

}  // namespace p3dx::planning
