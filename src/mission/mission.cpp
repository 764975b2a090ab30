// planMission (include/p3dx/mission/mission.hpp): waypoints -> legs -> shortened path ->
// interpolated, time-parameterised trajectory whose every sample keeps clearance.

#include "p3dx/mission/mission.hpp"

#include <time.h>
#include <algorithm>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "p3dx/geometry/polyline.hpp"
#include "p3dx/planning/path_planner.hpp"
#include "p3dx/planning/quadtree.hpp"
#include "p3dx/planning/shortening.hpp"
#include "p3dx/planning/waypoint_check.hpp"
#include "p3dx/trajectory/path_curve.hpp"
#include "p3dx/trajectory/time_parameterization.hpp"

namespace p3dx::mission {
namespace {

using planning::LegResult;
using planning::PathPlanner;
using planning::PlanStatus;

// Rounds of knot refinement before an interpolation that leaves free space is given up.
constexpr int kMaxRefinements = 12;

std::string fmt(const char* format, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, a);
  return buf;
}

std::string waypointName(std::size_t i, const Eigen::Vector2d& p) {
  return "waypoint " + std::to_string(i + 1) + " " + planning::formatPoint(p);
}

std::string statusText(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kStartInvalid:
      return "start is not in free space";
    case PlanStatus::kGoalInvalid:
      return "goal is not in free space";
    case PlanStatus::kNoPath:
      return "no path";
    case PlanStatus::kTimeout:
      return "no path found within the time limit";
    case PlanStatus::kCancelled:
      return "cancelled";
  }
  return "unknown status";
}

void appendLeg(std::vector<Eigen::Vector2d>& path, const std::vector<Eigen::Vector2d>& leg) {
  for (std::size_t i = 0; i < leg.size(); ++i) {
    if (i == 0 && !path.empty() && (path.back() - leg[0]).norm() < 1e-9) continue;
    path.push_back(leg[i]);
  }
}

void validateOptions(const MissionOptions& o) {
  if (o.min_cell_px < 1) {
    throw std::invalid_argument("min_cell_px must be >= 1, got " + std::to_string(o.min_cell_px));
  }
  if (o.planner != PlannerKind::kQuadtree &&
      !(o.ompl_time_limit > 0.0 && std::isfinite(o.ompl_time_limit))) {
    throw std::invalid_argument("ompl_time_limit must be > 0 s, got " +
                                fmt("%g", o.ompl_time_limit));
  }
}

trajectory::TimingParams timingOf(const MissionOptions& o) {
  trajectory::TimingParams t;
  t.speed = o.speed;
  t.max_omega = o.max_omega;
  t.max_accel = o.max_accel;
  t.dt = o.dt;
  return t;
}

// Where the curve or the trajectory comes closer to an obstacle than `required`.
struct ClearanceViolations {
  std::vector<char> bad_piece;  // per curve piece
  int count = 0;
  Eigen::Vector2d worst_point = Eigen::Vector2d::Zero();
  double worst_clearance = std::numeric_limits<double>::infinity();

  void add(int piece, const Eigen::Vector2d& p, double clearance) {
    bad_piece[static_cast<std::size_t>(piece)] = 1;
    ++count;
    if (clearance < worst_clearance) {
      worst_clearance = clearance;
      worst_point = p;
    }
  }
};

// Splits every flagged piece at its midpoint (on the planned straight segment, which is free).
std::vector<Eigen::Vector2d> refine(const trajectory::PathCurve& curve,
                                    const std::vector<char>& bad_piece) {
  const std::vector<Eigen::Vector2d>& k = curve.knots();
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i + 1 < k.size(); ++i) {
    out.push_back(k[i]);
    if (bad_piece[i]) out.push_back(0.5 * (k[i] + k[i + 1]));
  }
  out.push_back(k.back());
  return out;
}

// Interpolates and time-parameterises `path`, refining the knots where the curve leaves the
// required clearance. On failure returns false with a message in `error`.
bool buildTrajectory(const map::ConfigSpace& cspace, const std::vector<Eigen::Vector2d>& path,
                     const MissionOptions& options, trajectory::Trajectory& out,
                     std::string& error) {
  const trajectory::InterpMethod method = options.interp == InterpKind::kPchip
                                              ? trajectory::InterpMethod::kPchip
                                              : trajectory::InterpMethod::kSpline;
  const char* method_name = options.interp == InterpKind::kPchip ? "pchip" : "spline";
  const double required = cspace.params().robot_radius;
  const double step = 0.25 * cspace.grid().resolution();
  const trajectory::TimingParams timing = timingOf(options);
  std::vector<Eigen::Vector2d> knots = path;
  for (int round = 0;; ++round) {
    const trajectory::PathCurve curve(knots, method);
    const std::vector<trajectory::CurvePoint> dense = curve.sample(step);
    ClearanceViolations v;
    v.bad_piece.assign(static_cast<std::size_t>(curve.pieces()), 0);
    for (const trajectory::CurvePoint& cp : dense) {
      // The threshold check costs the required clearance, not the (large) clearance of a hall.
      if (!cspace.hasClearance(cp.p, required)) v.add(cp.piece, cp.p, cspace.clearanceAt(cp.p));
    }
    if (v.count == 0) {
      try {
        out = trajectory::timeParameterize(curve, timing);
      } catch (const trajectory::TrajectoryError& e) {
        error = e.what();
        return false;
      }
      // The samples lie on the checked curve; check them anyway, against the nearest piece.
      for (const trajectory::Sample& s : out) {
        const Eigen::Vector2d p(s.x, s.y);
        if (cspace.hasClearance(p, required)) continue;
        const double c = cspace.clearanceAt(p);
        std::size_t nearest = 0;
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < dense.size(); ++i) {
          const double d = (dense[i].p - p).squaredNorm();
          if (d < best) {
            best = d;
            nearest = i;
          }
        }
        v.add(dense[nearest].piece, p, c);
      }
      if (v.count == 0) return true;
    }
    if (round == kMaxRefinements) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "the %s interpolation still leaves free space near (%.2f, %.2f) (clearance "
                    "%.2f m < robot radius %.2f m) after %d refinements",
                    method_name, v.worst_point.x(), v.worst_point.y(), v.worst_clearance, required,
                    kMaxRefinements);
      error = buf;
      return false;
    }
    knots = refine(curve, v.bad_piece);
  }
}

}  // namespace

const std::vector<std::pair<std::string, InterpKind>>& interpNames() {
  static const std::vector<std::pair<std::string, InterpKind>> names{
      {"pchip", InterpKind::kPchip}, {"spline", InterpKind::kSpline}};
  return names;
}

MissionResult planMission(const map::ConfigSpace& cspace,
                          const std::vector<Eigen::Vector2d>& waypoints,
                          const MissionOptions& options, const std::atomic<bool>* cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  validateOptions(options);
  trajectory::validate(timingOf(options));
  MissionResult res;
  auto finish = [&](std::string error) {
    res.ok = error.empty();
    res.error = std::move(error);
    res.plan_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
  };
  if (waypoints.size() < 2) {
    return finish("a mission needs at least 2 waypoints, got " + std::to_string(waypoints.size()));
  }
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    std::string problem =
        planning::waypointProblem(cspace, waypoints[i], "waypoint " + std::to_string(i + 1));
    if (!problem.empty()) return finish(problem);
  }

  // Stage times in CPU time of this thread: comparable on a loaded machine, and planMission runs
  // on one thread.
  auto now = [] {
    timespec ts{};
    ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  auto since = [&](double t) { return now() - t; };
  double t_stage = now();
  std::unique_ptr<PathPlanner> planner;
  if (options.planner == PlannerKind::kQuadtree) {
    planner =
        planning::makeQuadtreePlanner(cspace, options.min_cell_px, true, options.pixel_passages);
    res.quadtree = planner->quadtree();
    res.quadtree_leaves = res.quadtree->leafCount();
    res.quadtree_free_leaves = res.quadtree->freeLeafCount();
  } else {
    planner = planning::makeOmplPlanner(cspace, options.planner, options.ompl_time_limit,
                                        options.ompl_seed, cancel);
  }
  res.setup_time_s = since(t_stage);

  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    t_stage = now();
    const LegResult leg = planner->plan(waypoints[i], waypoints[i + 1]);
    res.search_time_s += since(t_stage);
    res.cancelled = leg.status == PlanStatus::kCancelled;
    if (leg.status != PlanStatus::kOk || leg.points.size() < 2) {
      const std::string why = leg.message.empty() ? statusText(leg.status) : leg.message;
      return finish("no path for leg " + std::to_string(i + 1) + ", " +
                    waypointName(i, waypoints[i]) + " -> " + waypointName(i + 1, waypoints[i + 1]) +
                    ": " + why);
    }
    appendLeg(res.raw_path, leg.points);
    // Shortened leg by leg, so that every waypoint stays on the path.
    // The dense variant may cut corners between centroids, which keeps the path within a few
    // percent of the shortest (bench/planning).
    t_stage = now();
    appendLeg(res.path,
              options.shorten ? planning::shortenPathDense(cspace, leg.points) : leg.points);
    res.shorten_time_s += since(t_stage);
    if (leg.refined_min_cell_px > 0) {
      res.refined_legs.push_back({static_cast<int>(i) + 1, leg.refined_min_cell_px});
    }
  }
  res.path_length_m = geometry::polylineLength(res.path);

  std::string error;
  t_stage = now();
  const bool built = buildTrajectory(cspace, res.path, options, res.trajectory, error);
  res.trajectory_time_s = since(t_stage);
  if (!built) {
    res.trajectory.clear();
    return finish(error);
  }
  return finish({});
}

std::string referenceProblem(const map::ConfigSpace& cspace,
                             const trajectory::Trajectory& reference) {
  // The same spacing buildTrajectory checks its curve at: a quarter cell.
  const double step = 0.25 * cspace.grid().resolution();
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const Eigen::Vector2d p(reference[i].x, reference[i].y);
    char what[96];
    std::snprintf(what, sizeof what, "sample %zu (t = %.2f s) at", i + 1, reference[i].t);
    std::string problem = planning::footprintProblem(cspace, p, what);
    if (!problem.empty()) return problem;
    if (i == 0) continue;
    // Samples far apart (a hand-made CSV) could jump a wall: then the straight line between
    // them. Closer than two radii, an obstacle between them would be within one radius of one
    // of them, so the samples alone tell (and a planned curve's chords are not re-judged).
    const Eigen::Vector2d a(reference[i - 1].x, reference[i - 1].y);
    const double length = (p - a).norm();
    if (length < 2.0 * cspace.params().robot_radius) continue;
    const int n = static_cast<int>(std::ceil(length / step));
    for (int k = 1; k < n; ++k) {
      const Eigen::Vector2d q = a + (p - a) * (static_cast<double>(k) / n);
      std::snprintf(what, sizeof what, "the line from sample %zu to %zu at", i, i + 1);
      problem = planning::footprintProblem(cspace, q, what);
      if (!problem.empty()) return problem;
    }
  }
  return {};
}

}  // namespace p3dx::mission
