#include "p3dx/avoidance/replanner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <sstream>

#include "p3dx/avoidance/guard.hpp"

namespace p3dx::avoidance {

std::vector<std::size_t> waypointSamples(const trajectory::Trajectory& reference,
                                         const std::vector<Eigen::Vector2d>& waypoints) {
  std::vector<std::size_t> out;
  out.reserve(waypoints.size());
  std::size_t from = 0;
  for (const auto& w : waypoints) {
    // The first sample at the waypoint (within a few centimetres) from the previous one on;
    // failing that, the nearest.
    std::size_t found = reference.size();
    double best = 1e300;
    std::size_t nearest = reference.size();
    for (std::size_t j = from; j < reference.size(); ++j) {
      const double d = std::hypot(reference[j].x - w.x(), reference[j].y - w.y());
      if (d < 0.05) {
        found = j;
        break;
      }
      if (d < best) {
        best = d;
        nearest = j;
      }
    }
    if (found == reference.size() && best < 0.5) found = nearest;
    out.push_back(found);
    if (found < reference.size()) from = found;
  }
  return out;
}

void prependTurn(trajectory::Trajectory& reference, double heading, double omega, double dt,
                 double min_turn, bool long_way) {
  if (reference.empty() || !(omega > 0.0) || !(dt > 0.0)) return;
  const trajectory::Sample first = reference.front();
  double turn = geometry::wrapAngle(first.theta - heading);
  if (std::abs(turn) < min_turn) return;
  if (long_way) turn = otherWay(turn);
  const int n = std::max(2, static_cast<int>(std::ceil(std::abs(turn) / (omega * dt))));
  trajectory::Trajectory out;
  out.reserve(reference.size() + n);
  for (int k = 0; k < n; ++k) {
    trajectory::Sample s = first;
    s.t = first.t + k * dt;
    s.theta = geometry::wrapAngle(heading + turn * k / n);
    s.v = 0.0;
    s.omega = turn > 0 ? omega : -omega;
    s.curvature = 0.0;
    s.s = first.s;
    out.push_back(s);
  }
  const double shift = n * dt;
  for (trajectory::Sample s : reference) {
    s.t += shift;
    out.push_back(s);
  }
  reference = std::move(out);
}

namespace {

// turnGap, with the map's check left out when `cspace` is null.
double sweptGap(const map::ConfigSpace* cspace, const std::vector<Eigen::Vector2d>& points,
                double radius, const geometry::Pose2& at, double turn,
                const control::MonitorFootprint& footprint) {
  constexpr double kAngleStep = 0.05;    // rad
  constexpr double kOutlineStep = 0.05;  // m
  const double front = footprint.front;
  const double rear = -footprint.rear;
  const double half = 0.5 * footprint.width;
  // The outline in the robot frame (the map's check) and the points near enough to matter.
  std::vector<Eigen::Vector2d> outline;
  const auto edge = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / kOutlineStep)));
    for (int i = 0; i < n; ++i) outline.push_back(a + (b - a) * (static_cast<double>(i) / n));
  };
  edge({front, -half}, {front, half});
  edge({front, half}, {rear, half});
  edge({rear, half}, {rear, -half});
  edge({rear, -half}, {front, -half});
  const Eigen::Vector2d c(at.x, at.y);
  const double reach = std::hypot(std::max(front, -rear), half) + radius + 0.5;
  std::vector<Eigen::Vector2d> near;
  for (const Eigen::Vector2d& p : points) {
    if ((p - c).norm() < reach) near.push_back(p - c);
  }
  double gap = 1e9;
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(turn) / kAngleStep)));
  for (int k = 1; k <= n; ++k) {
    const double a = at.theta + turn * k / n;
    const double ca = std::cos(a);
    const double sa = std::sin(a);
    for (const Eigen::Vector2d& q : outline) {
      const Eigen::Vector2d w =
          c + Eigen::Vector2d(ca * q.x() - sa * q.y(), sa * q.x() + ca * q.y());
      if (cspace != nullptr) gap = std::min(gap, cspace->clearanceInterpolated(w));
    }
    for (const Eigen::Vector2d& p : near) {
      // The point in the turned robot frame, its signed distance to the rectangle.
      const double x = ca * p.x() + sa * p.y();
      const double y = -sa * p.x() + ca * p.y();
      const double dx = std::max(rear - x, x - front);
      const double dy = std::abs(y) - half;
      const double d = dx > 0.0 || dy > 0.0 ? std::hypot(std::max(dx, 0.0), std::max(dy, 0.0))
                                            : std::max(dx, dy);
      gap = std::min(gap, d - radius);
    }
  }
  return gap;
}

}  // namespace

double turnGap(const map::ConfigSpace& cspace, const std::vector<Eigen::Vector2d>& points,
               double radius, const geometry::Pose2& at, double turn,
               const control::MonitorFootprint& footprint) {
  return sweptGap(&cspace, points, radius, at, turn, footprint);
}

TurnWay chooseTurn(const map::ConfigSpace& cspace, const std::vector<Eigen::Vector2d>& points,
                   const geometry::Pose2& at, double turn, const control::MonitorFootprint& walls,
                   const control::MonitorFootprint& body, double point_gap, const TurnStop* stop) {
  static const std::vector<Eigen::Vector2d> kNone;
  const double other = otherWay(turn);
  const double walls_short = turnGap(cspace, kNone, 0.0, at, turn, walls);
  const double walls_long = turnGap(cspace, kNone, 0.0, at, other, walls);
  const bool short_ok = walls_short >= kTurnGap;
  const bool long_ok = walls_long >= kTurnGap;
  // What the sonars see (someone standing beside the tail): a way that sweeps the body within
  // point_gap of it is never taken, whatever the map allows.
  // (A way that only keeps what the body keeps now is no closer: as the guard's tail check.)
  const double now = sweptGap(nullptr, points, 0.0, at, 0.0, body);
  // A way the guard stops under way (the stop zone's turn check, the tail check) leaves the
  // robot standing in the way: no better than one through someone.
  const auto clear = [&](double t) {
    if (stop != nullptr &&
        turnStopped(stop->monitor, stop->map, stop->points, at, t, stop->omega, stop->cells)) {
      return false;
    }
    const double gap = sweptGap(nullptr, points, 0.0, at, t, body);
    return gap >= point_gap || gap >= now - 1e-3;
  };
  const bool clear_short = clear(turn);
  const bool clear_long = clear(other);
  if (!clear_short && !clear_long) return TurnWay::kRefused;
  if (clear_short != clear_long) {
    // The free way, unless the map allows only the other one (the free way swings into a wall).
    const bool map_free_way = clear_short ? short_ok : long_ok;
    const bool map_other_way = clear_short ? long_ok : short_ok;
    if (!map_free_way && map_other_way) return TurnWay::kRefused;
    return clear_short ? TurnWay::kShort : TurnWay::kLong;
  }
  // Both clear of the points: the way the map allows; of two, the one that keeps the body
  // farther from the map and the points.
  if (short_ok && long_ok) {
    return turnGap(cspace, points, 0.0, at, other, body) >
                   turnGap(cspace, points, 0.0, at, turn, body) + 0.02
               ? TurnWay::kLong
               : TurnWay::kShort;
  }
  if (short_ok || long_ok) return long_ok ? TurnWay::kLong : TurnWay::kShort;
  return walls_long > walls_short ? TurnWay::kLong : TurnWay::kShort;
}

Replanner::Replanner(map::OccupancyGrid grid, const map::ConfigSpaceParams& cspace,
                     const mission::MissionOptions& options, double memory_s)
    : base_(std::move(grid)), memory_s_(memory_s), cspace_(cspace), options_(options) {}

map::OccupancyGrid& Replanner::working() {
  if (!grid_copied_) {
    grid_ = base_;
    grid_copied_ = true;
  }
  return grid_;
}

void Replanner::block(map::OccupancyGrid& grid, const std::vector<Eigen::Vector2d>& points,
                      double radius, const Eigen::Vector2d& start) const {
  const double keep_clear = cspace_.robot_radius + cspace_.margin + 2.0 * grid.resolution();
  const double res = grid.resolution();
  const int reach = static_cast<int>(std::ceil(radius / res));
  for (const auto& p : points) {
    if ((p - start).norm() < keep_clear + radius) continue;
    int c0, r0;
    if (!grid.worldToCell(p, c0, r0)) continue;
    for (int r = r0 - reach; r <= r0 + reach; ++r) {
      for (int c = c0 - reach; c <= c0 + reach; ++c) {
        if (!grid.inBounds(c, r)) continue;
        if ((grid.cellCenter(c, r) - p).norm() <= radius + 0.5 * res) {
          grid.set(c, r, map::CellState::kOccupied);
        }
      }
    }
  }
}

void Replanner::unkeep(double stamp_s) {
  const auto then = [&](const Kept& k) { return k.stamp_s == stamp_s; };
  if (std::none_of(kept_.begin(), kept_.end(), then)) return;
  kept_.erase(std::remove_if(kept_.begin(), kept_.end(), then), kept_.end());
  grid_ = base_;
  for (const Kept& k : kept_) block(grid_, k.points, k.radius, k.start);
}

ReplanResult Replanner::plan(const ReplanRequest& req) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = Clock::now();
  ReplanResult out;
  auto where = [](const Eigen::Vector2d& p) {
    std::ostringstream os;
    os.precision(2);
    os << std::fixed << "(" << p.x() << ", " << p.y() << ")";
    return os.str();
  };
  try {
    const Eigen::Vector2d start(req.start.x, req.start.y);
    // The map with what is remembered (expired obstacles forgotten), then this request's.
    if (req.forget_kept && !kept_.empty()) {
      kept_.clear();
      working() = base_;
    }
    if (memory_s_ > 0.0) {
      const auto expired = [&](const Kept& k) { return req.stamp_s - k.stamp_s > memory_s_; };
      if (std::any_of(kept_.begin(), kept_.end(), expired)) {
        kept_.erase(std::remove_if(kept_.begin(), kept_.end(), expired), kept_.end());
        working() = base_;
        for (const Kept& k : kept_) block(grid_, k.points, k.radius, start);
      }
    }
    map::OccupancyGrid scratch;
    if (!req.keep_obstacles) scratch = this->grid();
    map::OccupancyGrid& grid = req.keep_obstacles ? working() : scratch;
    block(grid, req.obstacles, req.obstacle_radius, start);
    if (req.keep_obstacles)
      kept_.push_back({req.stamp_s, req.obstacles, req.obstacle_radius, start});
    const map::ConfigSpace cspace(grid, cspace_);
    if (!cspace.isFreeAt(start)) {
      out.error = "the robot at " + where(start) + " is not in free space";
      return out;
    }
    out.waypoints.push_back(start);
    for (std::size_t i = 0; i < req.waypoints.size(); ++i) {
      const bool last = i + 1 == req.waypoints.size();
      if (cspace.isFreeAt(req.waypoints[i])) {
        out.waypoints.push_back(req.waypoints[i]);
      } else if (last) {
        out.error = "the goal " + where(req.waypoints[i]) + " is blocked";
        return out;
      } else {
        ++out.dropped;
      }
    }
    if (out.waypoints.size() < 2) {
      out.error = "no waypoint left to plan to";
      return out;
    }
    mission::MissionResult plan = mission::planMission(cspace, out.waypoints, options_);
    if (!plan.ok) {
      out.error = "no way from " + where(start) + ": " + plan.error;
      return out;
    }
    out.reference = std::move(plan.trajectory);
    // The turn on the spot onto the new path: the shorter way unless it swings the robot's tail
    // or nose into something the other way does not (the stop zone sees only ahead).
    const double turn = geometry::wrapAngle(out.reference.front().theta - req.start.theta);
    bool long_way = false;
    if (std::abs(turn) >= req.min_turn) {
      static const std::vector<Eigen::Vector2d> kNone;
      const map::ConfigSpace& judged = req.turn_map != nullptr ? *req.turn_map : cspace;
      const std::vector<Eigen::Vector2d>& points = req.turn_map != nullptr ? kNone : req.obstacles;
      const double gap =
          turnGap(judged, points, req.obstacle_radius, req.start, turn, req.footprint);
      long_way = gap < kTurnGap && turnGap(judged, points, req.obstacle_radius, req.start,
                                           otherWay(turn), req.footprint) > gap;
    }
    if (std::abs(turn) >= req.min_turn && req.turn_stop.omega > 0.0) {
      // A way the guard stops under way leaves the robot standing: the other, if it does not.
      const TurnStop& ts = req.turn_stop;
      const double other = otherWay(turn);
      const auto stopped = [&](double t) {
        return turnStopped(ts.monitor, ts.map, ts.points, req.start, t, ts.omega, ts.cells);
      };
      if (stopped(long_way ? other : turn) && !stopped(long_way ? turn : other)) {
        long_way = !long_way;
      }
    }
    prependTurn(out.reference, req.start.theta, options_.max_omega, options_.dt, req.min_turn,
                long_way);
    out.ok = out.reference.size() >= 2;
    if (!out.ok) out.error = "the new reference is too short";
  } catch (const std::exception& e) {
    out.ok = false;
    out.error = std::string("replanning failed: ") + e.what();
  }
  out.plan_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

}  // namespace p3dx::avoidance
