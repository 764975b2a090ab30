#include "p3dx/control/collision_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace p3dx::control {

namespace {

// The robot's pose after `s` m of travel along an arc of curvature k from the origin (signed s:
// negative is reverse), applied to a world point: the point in that pose's frame.
Eigen::Vector2d pointInMovedFrame(const Eigen::Vector2d& p, double k, double s) {
  double x, y, th;
  if (std::abs(k * s) < 1e-9) {
    x = s;
    y = 0.0;
    th = 0.0;
  } else {
    th = k * s;
    x = std::sin(th) / k;
    y = (1.0 - std::cos(th)) / k;
  }
  const double c = std::cos(th);
  const double sn = std::sin(th);
  const double dx = p.x() - x;
  const double dy = p.y() - y;
  return {c * dx + sn * dy, -sn * dx + c * dy};
}

bool inside(const Eigen::Vector2d& q, const MonitorFootprint& fp, double half_w) {
  return q.x() <= fp.front && q.x() >= -fp.rear && std::abs(q.y()) <= half_w;
}

}  // namespace

double travelToContact(const Eigen::Vector2d& point, double curvature, int direction,
                       const MonitorFootprint& fp, double side_margin, double horizon) {
  const double half_w = 0.5 * fp.width + side_margin;
  if (inside(point, fp, half_w)) return 0.0;
  const double dir = direction >= 0 ? 1.0 : -1.0;
  if (std::abs(curvature) < 1e-6) {
    // Straight: exact.
    if (std::abs(point.y()) > half_w) return horizon;
    const double s = dir > 0 ? point.x() - fp.front : -fp.rear - point.x();
    return s >= 0.0 ? std::min(s, horizon) : horizon;
  }
  // Along the arc in steps, refined by bisection at the first step inside.
  const double step = 0.02;
  double prev = 0.0;
  for (double s = step; s <= horizon + 1e-9; s += step) {
    if (inside(pointInMovedFrame(point, curvature, dir * s), fp, half_w)) {
      double lo = prev, hi = s;
      for (int i = 0; i < 6; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (inside(pointInMovedFrame(point, curvature, dir * mid), fp, half_w)) {
          hi = mid;
        } else {
          lo = mid;
        }
      }
      return lo;
    }
    prev = s;
  }
  return horizon;
}

bool turnSweepsPoint(const Eigen::Vector2d* points, std::size_t count, double angle, int steps,
                     const CollisionMonitorParams& p) {
  const int n = std::max(1, steps);
  const double half_w = 0.5 * p.footprint.width + p.turn_margin;
  MonitorFootprint grown = p.footprint;
  grown.front += p.turn_margin;
  grown.rear += p.turn_margin;
  for (int k = 1; k <= n; ++k) {
    const double a = angle * k / n;
    const double c = std::cos(a);
    const double s = std::sin(a);
    for (std::size_t i = 0; i < count; ++i) {
      // The point in the frame of the robot turned by a.
      const Eigen::Vector2d q(c * points[i].x() + s * points[i].y(),
                              -s * points[i].x() + c * points[i].y());
      if (!inside(points[i], grown, half_w) && inside(q, grown, half_w)) return true;
    }
  }
  return false;
}

MonitorResult monitorCommand(const robot::VelocityCommand& command, const Eigen::Vector2d* points,
                             std::size_t count, const CollisionMonitorParams& p) {
  MonitorResult out;
  out.command = command;
  const double v = command.v;
  if (std::abs(v) > 1e-6) {
    const int direction = v > 0.0 ? 1 : -1;
    const double curvature = command.omega / v;
    double travel = p.horizon;
    for (std::size_t i = 0; i < count; ++i) {
      travel = std::min(travel, travelToContact(points[i], curvature, direction, p.footprint,
                                                p.side_margin, p.horizon));
    }
    if (travel < p.horizon) out.travel_to_contact = travel;
    const double room = travel - p.stop_distance;
    if (room <= 0.0) {
      // Stop: no motion towards the point; keep the turn (checked below) on its own.
      out.command.v = 0.0;
      out.state = MonitorState::kStop;
    } else {
      const double v_allowed = std::max(p.v_creep, room / p.slow_time);
      if (std::abs(v) > v_allowed) {
        // Scale both so the arc stays the same.
        const double scale = v_allowed / std::abs(v);
        out.command.v = v * scale;
        out.command.omega = command.omega * scale;
        out.state = MonitorState::kSlow;
      }
    }
  }
  // Turning in place (or what is left of the turn once v is zeroed): the footprint's rotation
  // over the lookahead must not sweep a point.
  if (out.command.v == 0.0 && std::abs(out.command.omega) > 1e-9 &&
      turnSweepsPoint(points, count, out.command.omega * p.turn_lookahead, kTurnSteps, p)) {
    out.turn_blocked = true;
    out.command.omega = 0.0;
    out.state = MonitorState::kStop;
  }
  return out;
}

}  // namespace p3dx::control
