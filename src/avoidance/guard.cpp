#include "p3dx/avoidance/guard.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace p3dx::avoidance {

namespace {

// The robot is held when the tracker asks to go forward and the stop zone says no.
constexpr double kWantsToMove = 0.02;  // m/s
// After backing off, a short pause lets the sonars look again before going on.
constexpr double kBumpPause = 1.0;  // s
// Backing off (or forward) that has not got its distance in its time plus this is given up:
// something the robot cannot see holds it.
constexpr double kBackoffSlack = 1.0;  // s
// The tail check: turns faster than this (rad/s) on arcs tighter than this radius (m), the rear
// half's outline kept this far (m) from the map at the localization pose (which may be a few cm
// off: 3 cm in the corner where a turn swung the tail into a wall's end).
constexpr double kTailTurnRate = 0.2;
constexpr double kTailArcRadius = 0.5;
constexpr double kTailGap = 0.08;
// A stop brakes at stop_decel when the robot's own deceleration would take more than this (m) to
// stop it (above 0.17 m/s): slower, a harder stop saves a few millimetres and only changes the
// timing (a detour's 0.15 m/s stopped by the bench it goes round: 3.75 cm).
constexpr double kHardStopGain = 0.05;
// A hard slowdown is held while the return is this much (m) farther than the static braking
// distance: someone stepping in comes 0.05 m nearer each cycle at 0.5 m/s.
constexpr double kHardSlowHold = 0.2;

// World points `from` (`count` of them) into the robot frame at `pose`, written to `to` (which
// may be `from`).
void toRobotFrame(const geometry::Pose2& pose, const Eigen::Vector2d* from, std::size_t count,
                  Eigen::Vector2d* to) {
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector2d d = from[i] - Eigen::Vector2d(pose.x, pose.y);
    to[i] = {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
  }
}

}  // namespace

Guard::Guard(const AvoidanceParams& params, const map::ConfigSpace* map)
    : params_(params), map_(map), layer_(params.layer, map) {
  last_stamp_.fill(-1.0);
  return_stamp_.fill(-1.0);
  bump_places_.reserve(64);
  const auto& f = params_.monitor.footprint;
  const double res = params_.layer.resolution;
  cell_reach_ = std::hypot(std::max(f.front, f.rear), 0.5 * f.width) + params_.monitor.turn_margin +
                0.75 * res;
  const auto side = static_cast<std::size_t>(std::ceil(2.0 * cell_reach_ / res)) + 2;
  near_cells_.resize(side * side);
  if (params_.beside_speed > 0.0) {
    beside_reach_ = besideReach(params_);
    const auto beside = static_cast<std::size_t>(std::ceil(2.0 * beside_reach_ / res)) + 2;
    beside_cells_.resize(beside * beside);
  }
}

double besideReach(const AvoidanceParams& params) {
  const control::MonitorFootprint& f = params.monitor.footprint;
  return params.beside_ahead +
         std::hypot(std::max(f.front, f.rear),
                    0.5 * f.width + params.monitor.side_margin + params.beside_width) +
         params.layer.resolution;
}

double besideSpeedLimit(const Eigen::Vector2d* cells, std::size_t count,
                        const robot::VelocityCommand& command, const AvoidanceParams& params,
                        double zone_travel) {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  if (!(params.beside_speed > 0.0) || command.v <= 1e-6) return kNone;
  const control::MonitorFootprint& f = params.monitor.footprint;
  const double margin = params.monitor.side_margin + params.beside_width;
  const double curvature = command.omega / command.v;
  double travel = params.beside_ahead;
  for (std::size_t i = 0; i < count; ++i) {
    if (cells[i].x() <= f.front) continue;
    travel = std::min(travel, control::travelToContact(cells[i], curvature, 1, f, margin, travel));
  }
  if (travel >= params.beside_ahead) return kNone;
  // Something in the path itself (a cell, or a return of the stop zone's) that the stop zone
  // stops for before the nose comes abreast of what is beside it: the stop zone's business. A
  // bench across part of the way is both; slowed for its beside part first, the approach changes
  // and the bench's detours with it (docs/safety.md).
  const double reach = travel + params.monitor.stop_distance;
  if (zone_travel <= reach) return kNone;
  for (std::size_t i = 0; i < count; ++i) {
    if (cells[i].x() > f.front &&
        control::travelToContact(cells[i], curvature, 1, f, params.monitor.side_margin, reach) <
            reach) {
      return kNone;
    }
  }
  if (params.beside_time <= 0.0) return params.beside_speed;
  return std::max(params.beside_speed,
                  (travel - params.monitor.stop_distance) / params.beside_time);
}

bool Guard::stripClear(const geometry::Pose2& pose, double now_s, int direction) const {
  // Points just beyond the rear (direction -1) or front (+1) edge, across the width, for the
  // back-off distance plus a margin: the map and the layer, and ahead the stop zone's returns.
  const auto& f = params_.monitor.footprint;
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  const double edge = direction > 0 ? f.front : f.rear;
  for (double d = 0.05; d <= params_.backoff_distance + 0.15 + 1e-9; d += 0.05) {
    const double x = direction > 0 ? edge + d : -edge - d;
    for (double y = -0.5 * f.width; y <= 0.5 * f.width + 1e-9; y += 0.5 * f.width) {
      const Eigen::Vector2d p(pose.x + c * x - s * y, pose.y + s * x + c * y);
      if (map_ != nullptr && map_->clearanceAt(p) <= 0.0) return false;
      if (layer_.occupied(p, now_s)) return false;
    }
  }
  if (direction > 0) {
    for (std::size_t i = 0; i < n_points_; ++i) {
      if (control::travelToContact(robot_points_[i], 0.0, 1, f, params_.monitor.side_margin,
                                   params_.backoff_distance + 0.15) <=
          params_.backoff_distance + 0.1) {
        return false;
      }
    }
  }
  return true;
}

bool tailSweepsIntoMap(const map::ConfigSpace& map, const control::CollisionMonitorParams& monitor,
                       const geometry::Pose2& pose, const robot::VelocityCommand& command) {
  if (std::abs(command.omega) < kTailTurnRate ||
      std::abs(command.v) > kTailArcRadius * std::abs(command.omega)) {
    return false;
  }
  // The rear half's outline (both sides behind the axle and the rear edge, every 5 cm) along
  // the commanded arc over turn_lookahead: a point that comes within kTailGap of the map and
  // closer than it is now.
  const auto& f = monitor.footprint;
  const double half = 0.5 * f.width;
  std::array<Eigen::Vector2d, 32> outline;
  std::size_t n = 0;
  for (double x = 0.0; x >= -f.rear - 1e-9 && n + 2 <= outline.size(); x -= 0.05) {
    outline[n++] = {x, half};
    outline[n++] = {x, -half};
  }
  for (double y = -half + 0.05; y < half - 1e-9 && n < outline.size(); y += 0.05) {
    outline[n++] = {-f.rear, y};
  }
  // The robot's pose now (0) and at kSteps points of the arc, each with its heading's cosine
  // and sine: the same for every outline point.
  constexpr int kSteps = 5;
  struct ArcPose {
    double x, y, c, s;
  };
  std::array<ArcPose, kSteps + 1> arc;
  const double r = command.v / command.omega;
  for (int k = 0; k <= kSteps; ++k) {
    const double t = monitor.turn_lookahead * k / kSteps;
    const double th = command.omega * t;
    geometry::Pose2 at = pose;  // k = 0: the pose itself (th = 0 adds exactly nothing)
    at.x += r * (std::sin(pose.theta + th) - std::sin(pose.theta));
    at.y -= r * (std::cos(pose.theta + th) - std::cos(pose.theta));
    at.theta += th;
    arc[static_cast<std::size_t>(k)] = {at.x, at.y, std::cos(at.theta), std::sin(at.theta)};
  }
  const auto world = [](const ArcPose& at, const Eigen::Vector2d& q) {
    return Eigen::Vector2d(at.x + at.c * q.x() - at.s * q.y(), at.y + at.s * q.x() + at.c * q.y());
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double now = map.clearanceInterpolated(world(arc[0], outline[i]));
    for (int k = 1; k <= kSteps; ++k) {
      const double gap =
          map.clearanceInterpolated(world(arc[static_cast<std::size_t>(k)], outline[i]));
      if (gap < kTailGap && gap < now - 1e-3) return true;
    }
  }
  return false;
}

bool turnSweepsCells(const Eigen::Vector2d* cells, std::size_t count, double angle,
                     const control::CollisionMonitorParams& monitor) {
  control::CollisionMonitorParams p = monitor;
  p.turn_margin = kCellTurnMargin;
  return control::turnSweepsPoint(cells, count, angle, control::kTurnSteps, p);
}

bool turnStopped(const control::CollisionMonitorParams& monitor, const map::ConfigSpace* map,
                 const std::vector<Eigen::Vector2d>& points, const geometry::Pose2& at, double turn,
                 double omega, const std::vector<Eigen::Vector2d>& cells) {
  // The guard's checks at every kTurnCheckStep of the way, each with the command it would get
  // there: the pivot's omega, slowing to end on the heading (the tracker's pivot gain makes
  // omega * turn_lookahead no more than the turn left), the points standing still.
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(turn) / kTurnCheckStep)));
  const double rate = std::abs(omega);
  std::vector<Eigen::Vector2d> robot_points(points.size());
  std::vector<Eigen::Vector2d> robot_cells(cells.size());
  for (int k = 0; k < n; ++k) {
    const geometry::Pose2 pose{at.x, at.y, at.theta + turn * k / n};
    const double left = std::abs(turn) * (n - k) / n;
    const double w = std::copysign(
        monitor.turn_lookahead > 0.0 ? std::min(rate, left / monitor.turn_lookahead) : rate, turn);
    toRobotFrame(pose, points.data(), points.size(), robot_points.data());
    if (control::turnSweepsPoint(robot_points.data(), robot_points.size(),
                                 w * monitor.turn_lookahead, control::kTurnSteps, monitor)) {
      return true;
    }
    toRobotFrame(pose, cells.data(), cells.size(), robot_cells.data());
    if (turnSweepsCells(robot_cells.data(), robot_cells.size(), w * monitor.turn_lookahead,
                        monitor)) {
      return true;
    }
    if (map != nullptr && tailSweepsIntoMap(*map, monitor, pose, {0.0, w})) return true;
  }
  return false;
}

double Guard::unmappedTravel(const geometry::Pose2& pose, const robot::VelocityCommand& desired,
                             double horizon) const {
  // The travel along the commanded arc to the nearest return the map does not explain (more
  // than map_tolerance from its walls); `horizon` when none is within it.
  const control::CollisionMonitorParams& p = params_.monitor;
  const int direction = desired.v > 0.0 ? 1 : -1;
  const double curvature = desired.omega / desired.v;
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  double nearest = horizon;
  for (std::size_t i = 0; i < n_points_; ++i) {
    const Eigen::Vector2d& q = robot_points_[i];
    const double travel =
        control::travelToContact(q, curvature, direction, p.footprint, p.side_margin, horizon);
    if (travel >= nearest) continue;
    const Eigen::Vector2d w(pose.x + c * q.x() - s * q.y(), pose.y + s * q.x() + c * q.y());
    if (map_ == nullptr || map_->clearanceAt(w) > params_.layer.map_tolerance) nearest = travel;
  }
  return nearest;
}

bool Guard::unmappedStop(const geometry::Pose2& pose, const robot::VelocityCommand& desired) const {
  // A return within stop_distance (and a little) of travel along the commanded arc.
  const double d = params_.monitor.stop_distance;
  return unmappedTravel(pose, desired, d + 0.1) <= d + 0.05;
}

void Guard::recentReturns(const geometry::Pose2& pose, std::vector<Eigen::Vector2d>& out) const {
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  for (std::size_t i = 0; i < n_points_; ++i) {
    const Eigen::Vector2d& p = robot_points_[i];
    out.emplace_back(pose.x + c * p.x() - s * p.y(), pose.y + s * p.x() + c * p.y());
  }
}

GuardOutput Guard::step(const geometry::Pose2& pose, const robot::RobotState& state, double now_s,
                        const robot::VelocityCommand& desired) {
  GuardOutput out;
  out.command = desired;
  const double dt = last_now_ < 0.0 ? 0.0 : std::max(0.0, now_s - last_now_);
  last_now_ = now_s;

  // 1-2. New readings: into the layer (world) and the stop zone's memory (odometry frame).
  layer_.recenter({pose.x, pose.y});
  const double off = 0.5 * params_.layer.half_angle;
  for (int i = 0; i < robot::kNumFrontSonars; ++i) {
    const robot::SonarReading& r = state.sonar[i];
    if (r.stamp_s < 0.0 || r.stamp_s <= last_stamp_[i]) continue;
    last_stamp_[i] = r.stamp_s;
    const geometry::Pose2& mount = robot::kFrontSonarMounts[i];
    layer_.addReading(geometry::compose(pose, mount), r.range_m, robot::kSonarMaxRange, r.stamp_s);
    has_return_[i] =
        std::isfinite(r.range_m) && r.range_m > 0.0 && r.range_m < robot::kSonarMaxRange;
    return_stamp_[i] = r.stamp_s;
    if (!has_return_[i]) continue;
    const double angles[kPointsPerSonar] = {0.0, -off, off};
    for (int k = 0; k < kPointsPerSonar; ++k) {
      const double a = mount.theta + angles[k];
      const geometry::Pose2 p_robot{mount.x + r.range_m * std::cos(a),
                                    mount.y + r.range_m * std::sin(a), 0.0};
      const geometry::Pose2 p_odom = geometry::compose(state.odom, p_robot);
      odom_points_[i * kPointsPerSonar + k] = {p_odom.x, p_odom.y};
    }
  }
  std::size_t n = 0;
  const double c = std::cos(state.odom.theta);
  const double s = std::sin(state.odom.theta);
  for (int i = 0; i < robot::kNumFrontSonars; ++i) {
    if (!has_return_[i] || now_s - return_stamp_[i] > params_.sonar_max_age) continue;
    for (int k = 0; k < kPointsPerSonar; ++k) {
      const Eigen::Vector2d d =
          odom_points_[i * kPointsPerSonar + k] - Eigen::Vector2d(state.odom.x, state.odom.y);
      robot_points_[n++] = {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
    }
  }

  n_points_ = n;
  // The layer's cells a turn on the spot could sweep (world at the estimate, as the layer),
  // in the robot frame.
  n_cells_ = layer_.cellsNear({pose.x, pose.y}, cell_reach_, now_s, near_cells_.data(),
                              near_cells_.size());
  toRobotFrame(pose, near_cells_.data(), n_cells_, near_cells_.data());

  // And those the slowdown beside them looks at (besideSpeedLimit), robot frame.
  std::size_t n_beside = 0;
  if (!beside_cells_.empty()) {
    n_beside = layer_.cellsNear({pose.x, pose.y}, beside_reach_, now_s, beside_cells_.data(),
                                beside_cells_.size());
    toRobotFrame(pose, beside_cells_.data(), n_beside, beside_cells_.data());
  }

  // 4. Bumps: stop, back off if the rear is clear, mark, go on.
  const bool bumped = state.bumped || state.stalled;
  if (bumped && !was_bumped_ && !backing_off_) {
    ++bumps_;
    out.bumped = true;
    const double ahead = state.bump_rear ? -(params_.monitor.footprint.rear + 0.05)
                                         : params_.monitor.footprint.front + 0.05;
    const Eigen::Vector2d place(pose.x + ahead * std::cos(pose.theta),
                                pose.y + ahead * std::sin(pose.theta));
    layer_.markStatic(place, now_s);
    int near = 0;
    for (const auto& q : bump_places_) near += (q - place).norm() <= params_.bump_radius ? 1 : 0;
    if (bump_places_.size() < bump_places_.capacity()) bump_places_.push_back(place);
    if (near + 1 >= params_.max_bumps) {
      was_bumped_ = bumped;
      out.command = {};
      out.mode = GuardMode::kBumpFault;
      return out;
    }
    // Away from what was touched, straight (a turn swings the other end and may press on
    // against it): back off after a front bump, forward after a rear one (someone walking into
    // the robot's tail, a tail swung into a wall's corner), when the way there is clear.
    backoff_direction_ = state.bump_rear ? 1 : -1;
    backing_off_ = false;
    asked_backoff_ = 0.0;
    if (!(state.bump_front && state.bump_rear) && stripClear(pose, now_s, backoff_direction_)) {
      backing_off_ = true;
      backoff_asked_ = false;
      backoff_goal_ = params_.backoff_distance;
      backoff_start_ = state.odom;
      backoff_until_ = now_s + backoff_goal_ / params_.backoff_speed + kBackoffSlack;
    } else {
      pause_until_ = now_s + kBumpPause;
    }
  }
  was_bumped_ = bumped;
  if (asked_backoff_ > 0.0) {
    if (!backing_off_ && !bumped) {
      backing_off_ = true;
      backoff_asked_ = true;
      backoff_direction_ = asked_direction_;
      backoff_goal_ = asked_backoff_;
      backoff_start_ = state.odom;
      backoff_until_ = now_s + backoff_goal_ / params_.backoff_speed + kBackoffSlack;
    }
    asked_backoff_ = 0.0;
  }
  if (backing_off_) {
    const bool hit = backoff_direction_ < 0 ? state.bump_rear : state.bump_front;
    // An asked move forward is the stop zone's too: the front ring sees that way.
    const robot::VelocityCommand ahead{params_.backoff_speed, 0.0};
    const bool seen =
        backoff_asked_ && backoff_direction_ > 0 && !hit &&
        control::monitorCommand(ahead, robot_points_.data(), n, params_.monitor).state ==
            control::MonitorState::kStop;
    if (geometry::distance(state.odom, backoff_start_) >= backoff_goal_ || hit || seen ||
        now_s > backoff_until_) {
      backing_off_ = false;
      pause_until_ = backoff_asked_ && !hit ? now_s : now_s + kBumpPause;
      // A back-off asked for that ends on a bump: the bump is handled as any other next cycle.
      if (backoff_asked_ && hit) was_bumped_ = false;
    } else {
      out.command = {backoff_direction_ * params_.backoff_speed, 0.0};
      out.mode = GuardMode::kBackingOff;
      return out;
    }
  }
  if (now_s < pause_until_) {
    out.command = {};
    out.mode = GuardMode::kBackingOff;
    return out;
  }

  // The stop zone.
  control::MonitorResult m =
      control::monitorCommand(desired, robot_points_.data(), n, params_.monitor);
  // Beside what the layer holds: slow enough that someone stepping in from there is stopped for
  // (besideSpeedLimit), the arc kept.
  const double v_beside =
      besideSpeedLimit(beside_cells_.data(), n_beside, m.command, params_, m.travel_to_contact);
  if (m.command.v > v_beside) {
    const double scale = v_beside / m.command.v;
    m.command.v *= scale;
    m.command.omega *= scale;
    if (m.state == control::MonitorState::kFree) m.state = control::MonitorState::kSlow;
    out.beside_slow = true;
  }
  // The tail: a turn on the spot or on a tight arc swings the rear corners out where the front
  // ring does not look; the map has the walls there. And a turn on the spot swings the nose's
  // and the tail's corners over what the layer holds beside the robot and no return shows now
  // (a bench's corner 0.27 m off the axle, its echoes on the face beyond the corner's reach:
  // docs/safety.md, bench seed 37): the stop zone's turn check on the layer's cells. Such a turn
  // is dropped for a creep straight on when that is free (of the returns and the cells), else
  // the robot stops (and is held like any stop).
  const auto sweepsCells = [&](const robot::VelocityCommand& cmd) {
    return cmd.v == 0.0 && std::abs(cmd.omega) > 1e-9 &&
           turnSweepsCells(near_cells_.data(), n_cells_, cmd.omega * params_.monitor.turn_lookahead,
                           params_.monitor);
  };
  if ((map_ != nullptr && tailSweepsIntoMap(*map_, params_.monitor, pose, m.command)) ||
      sweepsCells(m.command)) {
    const robot::VelocityCommand straight{std::max(m.command.v, params_.monitor.v_creep), 0.0};
    const control::MonitorResult ms =
        control::monitorCommand(straight, robot_points_.data(), n, params_.monitor);
    const control::MonitorResult mc =
        control::monitorCommand(straight, near_cells_.data(), n_cells_, params_.monitor);
    if (ms.state != control::MonitorState::kStop && mc.state != control::MonitorState::kStop &&
        (map_ == nullptr || !tailSweepsIntoMap(*map_, params_.monitor, pose, ms.command))) {
      m.command = ms.command;
    } else {
      m.command = {};
      m.state = control::MonitorState::kStop;
    }
    out.tail_blocked = true;
  }
  // A stop while the robot is still faster than the slowdown lets it be there (its own braking
  // takes more than kHardStopGain), by a return the map does not explain: something came into the
  // path from beside it, too late for the slowdown (someone stepping out: the stop zone sees them
  // there only a few tenths of a second before, and they keep coming, docs/safety.md). Brake harder
  // than the robot's own deceleration, and straight: a turn swings the nose's corner towards them.
  // Held until the robot is down to v_creep: a cycle the zone lets go (their echo flickers
  // between cones) is not the end of it.
  const double v_now = std::max(0.0, state.v);
  if (params_.stop_decel <= robot::kTransDecel || v_now <= params_.monitor.v_creep) {
    hard_stop_ = false;
    hard_slow_ = false;
  } else {
    if (m.state == control::MonitorState::kStop &&
        (hard_slow_ || v_now * v_now / (2.0 * robot::kTransDecel) > kHardStopGain) &&
        std::abs(desired.v) > 1e-6) {
      // Only for what the map does not have: a door's jamb coming into a tight arc's path is
      // there all along and braking at the robot's own rate stops short of it.
      hard_stop_ = unmappedStop(pose, desired);
    }
    // Slowing down (the zone's slowdown, or the tracker's sonar reactions) for a return the map
    // does not explain, when the robot's own deceleration would take more than kHardStopGain to
    // shed the speed and would not have it shed before stop_distance of the return: brake at
    // stop_decel too (someone stepping in from beside the path: the zone slows for them a
    // cycle or two before it stops, docs/safety.md). Measured along the arc the robot is on:
    // braking, it goes on along that, not along the command's. Once braking, held while the
    // robot is faster than asked and the return is kHardSlowHold nearer than that (they keep
    // coming: the static travel says there is room when there is not), as the hard stop is.
    const double v_to = std::max(0.0, m.command.v);
    const double braking = (v_now * v_now - v_to * v_to) / (2.0 * robot::kTransDecel);
    const bool go_on = hard_slow_ && braking > 0.0;
    hard_slow_ = false;
    if (m.state != control::MonitorState::kStop && desired.v > 1e-6 &&
        (go_on || braking > kHardStopGain)) {
      const double needed = params_.monitor.stop_distance + braking + (go_on ? kHardSlowHold : 0.0);
      hard_slow_ = unmappedTravel(pose, {v_now, state.omega}, needed + 0.05) < needed;
    }
  }
  if (hard_stop_) {
    m.command = {0.0, 0.0, std::min(params_.stop_decel, robot::kTransAccTop)};
    out.hard_stop = true;
  } else if (hard_slow_) {
    m.command.decel = std::min(params_.stop_decel, robot::kTransAccTop);
    out.hard_stop = true;
  }
  out.command = m.command;
  out.monitor = m.state;
  out.travel_to_contact = m.travel_to_contact;

  if (m.state == control::MonitorState::kStop && std::abs(desired.v) > 1e-6) {
    out.unmapped_stop = unmappedStop(pose, desired);
  }

  // 3. Held by the stop zone while the tracker wants to go on: waiting.
  const bool held = m.state == control::MonitorState::kStop && desired.v > kWantsToMove;
  if (held) {
    if (held_since_ < 0.0) held_since_ = now_s;
    waited_s_ += dt;
    out.mode =
        now_s - held_since_ >= params_.wait_timeout ? GuardMode::kReplanDue : GuardMode::kWaiting;
  } else {
    held_since_ = -1.0;
  }
  return out;
}

}  // namespace p3dx::avoidance
