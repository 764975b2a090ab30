#include "p3dx/daemon/avoidance_step.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <utility>

#include "p3dx/avoidance/give_way.hpp"
#include "p3dx/daemon/run_messages.hpp"

namespace p3dx::daemon {

namespace {

// "(x, y)" of a point, cm resolution, for the reason of a blocked run.
std::string where(double x, double y) {
  char text[64];
  std::snprintf(text, sizeof text, "(%.2f, %.2f)", x, y);
  return text;
}

// The layer's cells block this far round their centres (half the cell's diagonal).
double cellRadius(const avoidance::LocalLayerParams& layer) {
  return 0.75 * layer.resolution;
}

// Something ahead comes closer faster than this beyond the robot's own speed, within this range
// of a sonar, over one sonar's last readings (AvoidanceStep::closingIn): someone coming head-on.
constexpr double kClosingSpeed = 0.4;      // m/s
constexpr double kClosingRange = 4.5;      // m
constexpr double kClosingMaxSpeed = 1.2;   // m/s: faster is not someone walking
constexpr double kClosingTurnRate = 0.15;  // rad/s
constexpr double kClosingWindow = 1.0;     // s between two readings of one sonar's track
// Each reading of the track this much closer (m) beyond the distance driven.
constexpr double kClosingStep = 0.03;
// Beyond the footprint's half width, the lane ahead where someone walking is watched (m): a
// person's radius.
constexpr double kApproachLane = 0.25;
// Early detours are tried at most this often.
constexpr double kEarlyDetourPause = 3.0;  // s
// A detour that got the robot nowhere (held again within this distance, m) is not tried again
// there: the wait goes on to a replan.
constexpr double kDetourAgain = 0.5;
// A replan through a narrowed place keeps the robot's half width plus this (m) from what is
// known, rather than the planner's margin, when that saves this much of the way (m).
constexpr double kNarrowSafety = 0.05;
constexpr double kNarrowGain = 10.0;

map::ConfigSpaceParams narrowed(const map::ConfigSpaceParams& cspace) {
  map::ConfigSpaceParams p = cspace;
  p.margin = std::clamp(0.5 * robot::kRobotWidth + kNarrowSafety - cspace.robot_radius, 0.0,
                        cspace.margin);
  return p;
}

// Detours and narrow replans look for a way past an obstacle's edge: quadtree cells of the
// local layer's resolution (the mission's coarser cells merge a narrowed way into its walls).
constexpr int kFineCellPx = 1;

mission::MissionOptions fine(const mission::MissionOptions& options) {
  mission::MissionOptions o = options;
  o.min_cell_px = std::min(o.min_cell_px, kFineCellPx);
  return o;
}

// A hold goes on through releases shorter than this (s), unless the robot got this far from
// where it was first stopped (m).
constexpr double kHoldGap = 3.0;
constexpr double kHoldMoved = 0.5;
// Stepping aside for someone coming head-on: to this far ahead on the reference, this far to
// its side (m).
constexpr double kAsideAhead = 1.0;
constexpr double kAsideOffset = 0.45;
// The layer's cells this far ahead (m) tell the freer side.
constexpr double kAsideLook = 3.0;

// Giving way: only to someone seen closing in at most this long (s) before the hold began (a
// box or a bench never comes towards the robot); the lane someone walking the way goes is the
// references within the pocket range plus this (m) of the robot; the pocket is reached within
// this of it (m) and this of its arc length on the plan (m).
constexpr double kGiveWayMemory = 20.0;
constexpr double kLaneBehind = 2.0;
constexpr double kPocketReached = 0.25;
constexpr double kPocketOn = 0.1;
// In the pocket the robot turns to face the way out (within this, rad) and watches the returns
// within this of it (m) before it goes on, at most this long (s).
constexpr double kFacingOut = 0.2;
constexpr double kWatchRange = 3.0;
// Someone walking the way comes within this (m) of the mission's reference (a person's radius
// and 5 cm): an echo farther off (an oblique wall's, short of it) is not them.
constexpr double kWatchLane = 0.3;
constexpr double kGiveWayMaxWait = 60.0;
// The pocket keeps this beyond the footprint's farthest corner from the map (m): room to turn.
constexpr double kPocketTurnGap = 0.1;
// The pocket is entered from the mission's reference where it passes within the pocket's
// offset plus this (m).
constexpr double kEntryReach = 0.5;
// The way out of a pocket rejoins the mission's reference this far on (m).
constexpr double kEntryAhead = 1.0;

// Someone closing in this far off (m, the sonar's range) or more, less this margin (m, where
// they will have come by then), is given way to at once in a pocket beside or ahead (at most
// this far behind the axle, m) short of that.
constexpr double kEarlyGiveWayMin = 1.0;
constexpr double kEarlyGiveWayMargin = 2.0;
constexpr double kEarlyGiveWayBehind = 1.5;
// Only where the room beside them (m, AvoidanceStep::roomBeside) is less than the robot's width
// and this each side (m): elsewhere (the open, someone walking off the middle) a step aside lets
// them pass.
constexpr double kPassMargin = 0.1;
// roomBeside: where someone's echo could be, on the arc of the sonar that tracks them, every
// this (rad); another sonar whose last two readings are longer than the distance there by more
// than this (m) saw no one there (its cone is free up to its range); the walls beside them are
// looked for out to this (m).
constexpr double kRoomArcStep = geometry::kPi / 180.0;
constexpr double kRoomSeenTol = 0.5;
constexpr double kRoomReach = 3.0;

// A give-way's turns keep this more than avoidance::kTurnGap from the map (m).
constexpr double kGiveWayTurnGap = 0.05;
// ... and never sweep the body through what the sonars see (an echo is someone's surface:
// yielding_back_and_forth seeds 50 and 54, someone 0.14 m off the side beside the tail, the turn
// back swung the tail's corner into them). Not more: every give-way's turn passes the nose's
// corners a few cm off the one it gives way to (0.045-0.07 m), and they stand while the robot
// stands in their line, so a wider gap never clears (seeds 46-60: 8 cm 1 of 15, 5 cm 6 of 15).
// A turn refused leaves the robot standing (no moving contact); asked again this often (s).
constexpr double kGiveWayPointGap = 0.0;
constexpr double kGiveWayRetry = 0.5;
// With both ways of a give-way's turn refused, the robot backs straight off along the way it
// came (the front ring does not see behind it: only where its axle went, within kDrivenTol, is
// known free) by the least multiple of kBackOffStep up to kBackOffMax from where a way of the
// turn is not refused, its body keeping kBackOffGap from the map and the points (or no less
// than where it stands), then gives way from there; at most kBackOffTotal between two plans.
constexpr double kBackOffStep = 0.05;
constexpr double kBackOffMax = 0.4;
constexpr double kBackOffTotal = 0.8;
constexpr double kBackOffGap = 0.05;
constexpr double kDrivenTol = 0.1;
// The robot stands when slower than these (m/s, rad/s).
constexpr double kStandingV = 0.005;
constexpr double kStandingOmega = 0.01;
constexpr double kDrivenSpacing = 0.05;
// A turn on the spot the tracker asks for (faster than this, rad/s, with v at most this, m/s)
// and the guard stops is no hold (the tracker does not ask to drive on): stopped this long (s),
// it leads to a give-way (someone came towards the robot) or a replan from where it stands,
// whose turn goes a way the guard does not stop; never a stand-off until the time limit.
constexpr double kTurnAsked = 0.1;
constexpr double kTurnAskedV = 0.02;
constexpr double kStoppedTurnWait = 3.0;

// A detour's path in its telemetry: a point this often (m), on the old plan within this (m),
// at most this long (m).
constexpr double kDetourSpacing = 0.1;
constexpr double kDetourOn = 0.05;
constexpr double kDetourMaxLength = 30.0;

// The last sample of the turn on the spot `reference` starts with (0: none).
std::size_t turnEnd(const trajectory::Trajectory& reference) {
  std::size_t k = 0;
  while (k + 1 < reference.size() && reference[k + 1].x == reference[0].x &&
         reference[k + 1].y == reference[0].y && reference[k + 1].s == reference[0].s) {
    ++k;
  }
  return k;
}

}  // namespace

std::vector<Eigen::Vector2d> detourPart(const trajectory::Trajectory& path,
                                        const trajectory::Trajectory& old, std::size_t from,
                                        double spacing, double on, double max_length,
                                        double& rejoin_s) {
  std::vector<Eigen::Vector2d> out;
  rejoin_s = path.empty() ? 0.0 : path.front().s;
  if (path.empty() || old.empty()) return out;
  // Distance of each sample of `path` to `old`, near the old sample matched last (both run
  // forward): a window keeps it linear in the length.
  std::size_t k = std::min(from, old.size() - 1);
  const auto offOld = [&](const trajectory::Sample& p) {
    const std::size_t lo = k > 40 ? k - 40 : 0;
    const std::size_t hi = std::min(old.size(), k + 400);
    double best = 1e18;
    for (std::size_t j = lo; j < hi; ++j) {
      const double d = std::hypot(old[j].x - p.x, old[j].y - p.y);
      if (d < best) {
        best = d;
        k = j;
      }
    }
    return best;
  };
  const std::size_t none = path.size();
  std::size_t leave = none, end = none, last_on = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i].s - path.front().s > max_length) break;
    const double d = offOld(path[i]);
    end = i;
    if (leave == none) {
      if (d <= on) {
        last_on = i;
      } else if (d > 2.0 * on) {
        leave = last_on;  // it left after the last sample on the old plan
      }
    } else if (d <= on) {
      break;  // back on it
    }
  }
  if (leave == none) return out;  // never left
  double next = path[leave].s;
  for (std::size_t j = leave; j <= end; ++j) {
    if (path[j].s >= next || j == end) {
      out.emplace_back(path[j].x, path[j].y);
      next = path[j].s + spacing;
    }
  }
  rejoin_s = path[end].s;
  return out;
}

bool AvoidanceStep::closingIn(const geometry::Pose2& pose, const robot::RobotState& state,
                              double now_s) {
  // Each front sonar's readings with a return in the lane ahead someone walking could come into
  // (the footprint's half width and a person's radius each side) that the map does not explain
  // (not a wall): someone coming head-on shortens the same sonar's range reading after reading
  // by more than the robot drove. A box a cone sees better as the robot comes closer shortens it
  // once (a nearer edge enters the cone), then by what the robot drives: every step of the
  // track must close. The sonars see someone 4-5 m away in a corridor, long before the layer
  // marks them (its cones' arcs touch the walls there: the map explains the echo).
  const double dt = last_closing_s_ < 0.0 ? 0.0 : now_s - last_closing_s_;
  last_closing_s_ = now_s;
  driven_ += std::max(0.0, state.v) * dt;
  const auto& fp = params_.monitor.footprint;
  const double lane = 0.5 * fp.width + kApproachLane;
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  const double off = 0.5 * params_.layer.half_angle;
  bool closing = false;
  for (int i = 0; i < robot::kNumFrontSonars; ++i) {
    const robot::SonarReading& r = state.sonar[i];
    SonarTrack& track = tracks_[i];
    if (r.stamp_s < 0.0 || r.stamp_s <= track.stamp_s) {
      closing = closing || track.closing;
      continue;
    }
    track.stamp_s = r.stamp_s;
    track.closing = false;
    track.prev_range_m = track.range_m;
    track.range_m = r.range_m;
    const geometry::Pose2& mount = robot::kFrontSonarMounts[i];
    bool in_lane = false;
    double lateral = 0.0;
    if (std::isfinite(r.range_m) && r.range_m > 0.0 && r.range_m < kClosingRange) {
      for (const double a : {0.0, -off, off}) {
        const Eigen::Vector2d q(mount.x + r.range_m * std::cos(mount.theta + a),
                                mount.y + r.range_m * std::sin(mount.theta + a));
        if (q.x() <= fp.front || std::abs(q.y()) > lane) continue;
        const Eigen::Vector2d w(pose.x + c * q.x() - s * q.y(), pose.y + s * q.x() + c * q.y());
        if (map_.clearanceAt(w) <= params_.layer.map_tolerance) continue;
        in_lane = true;
        lateral = q.y();
        break;
      }
    }
    // Turning sweeps the cone across walls and corners: only a robot going about straight on.
    if (!in_lane || std::abs(state.omega) > kClosingTurnRate) {
      track.n = 0;
      continue;
    }
    const ClosingSample now{r.stamp_s, r.range_m, driven_};
    if (track.n > 0) {
      const ClosingSample& last = track.samples[track.n - 1];
      const bool closer = (last.travel - now.travel) - (now.driven - last.driven) > kClosingStep;
      if (!closer || now.t - last.t > kClosingWindow) track.n = 0;
    }
    if (track.n == track.samples.size()) {
      std::rotate(track.samples.begin(), track.samples.begin() + 1, track.samples.end());
      --track.n;
    }
    track.samples[track.n++] = now;
    if (track.n < track.samples.size()) continue;
    const ClosingSample& first = track.samples[0];
    const double span = now.t - first.t;
    if (span <= 0.0) continue;
    const double rate = ((first.travel - now.travel) - (now.driven - first.driven)) / span;
    // Someone walking closes at a steady rate, each reading about as much as the last; an echo
    // jumping between surfaces of the cone (a wall seen at a grazing angle) does not.
    bool steady = rate < kClosingMaxSpeed;
    for (std::size_t k = 1; k < track.n && steady; ++k) {
      const ClosingSample& a = track.samples[k - 1];
      const ClosingSample& b = track.samples[k];
      const double step = ((a.travel - b.travel) - (b.driven - a.driven)) / (b.t - a.t);
      steady = step > 0.5 * rate && step < 1.5 * rate;
    }
    if (steady && rate > kClosingSpeed) {
      track.closing = true;
      approach_lateral_ = lateral;
      approach_range_ = now.travel;
      approach_sonar_ = i;
    }
    closing = closing || track.closing;
  }
  return closing && !staticAhead(pose, now_s, kClosingRange);
}

double AvoidanceStep::roomBeside(const geometry::Pose2& pose) const {
  // Where the echo of whoever closes in can be: on the arc of the sonar that tracks them at its
  // range, off the map's walls (the track left out what the map explains), and not where
  // another cone saw farther than that (the free space a cone's longer reading shows: Moravec
  // and Elfes 1985). One sonar's cone is 1.5 m wide 3.5 m off, so its own reading cannot tell
  // someone on the corridor's middle from someone 0.4 m off it; the neighbouring cone that sees
  // nobody (or sees them too) can.
  const auto& fp = params_.monitor.footprint;
  const double h = params_.layer.half_angle;
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  const auto world = [&](const Eigen::Vector2d& q) {
    return Eigen::Vector2d(pose.x + c * q.x() - s * q.y(), pose.y + s * q.x() + c * q.y());
  };
  const geometry::Pose2& mount = robot::kFrontSonarMounts[approach_sonar_];
  double lo = 1e9, hi = -1e9, x_sum = 0.0;
  int n = 0;
  for (double a = -h; a <= h + 1e-9; a += kRoomArcStep) {
    const Eigen::Vector2d q(mount.x + approach_range_ * std::cos(mount.theta + a),
                            mount.y + approach_range_ * std::sin(mount.theta + a));
    if (q.x() <= fp.front || map_.clearanceAt(world(q)) <= params_.layer.map_tolerance) continue;
    bool seen_free = false;
    for (int j = 0; j < robot::kNumFrontSonars && !seen_free; ++j) {
      if (j == approach_sonar_) continue;
      const geometry::Pose2& m = robot::kFrontSonarMounts[j];
      const Eigen::Vector2d v = q - Eigen::Vector2d(m.x, m.y);
      const double bearing = geometry::wrapAngle(std::atan2(v.y(), v.x()) - m.theta);
      const double d = v.norm() + kRoomSeenTol;
      seen_free = std::abs(bearing) <= h && tracks_[j].range_m > d && tracks_[j].prev_range_m > d;
    }
    if (seen_free) continue;
    lo = std::min(lo, q.y());
    hi = std::max(hi, q.y());
    x_sum += q.x();
    ++n;
  }
  if (n == 0) return 0.0;  // the readings disagree: assume no room
  // Their body reaches a person's radius beyond where the echo can be, on their way along the
  // robot's heading; they are met somewhere between the nose and where they are now: the room
  // on each side is the least, over that stretch, from their body out to the map's wall (a door
  // or a lobby beside them where they are now is no room where they will be met).
  const double x_far = x_sum / n;
  const double step = map_.grid().resolution();
  const auto freeFrom = [&](double x, double y0, double dir) {
    double y = y0;
    while (std::abs(y - y0) < kRoomReach && map_.clearanceAt(world({x, y})) > 0.0) y += dir * step;
    return std::abs(y - y0);
  };
  double left = kRoomReach, right = kRoomReach;
  for (double x = fp.front; x <= x_far + 1e-9; x += step) {
    left = std::min(left, freeFrom(x, hi + kApproachLane, 1.0));
    right = std::min(right, freeFrom(x, lo - kApproachLane, -1.0));
  }
  return std::max(left, right);
}

bool AvoidanceStep::staticAhead(const geometry::Pose2& pose, double now_s, double range) const {
  // A box a sonar sees better as the robot comes closer also comes closer faster than the robot
  // drives (a nearer edge of it enters a cone): a layer cell that stayed (static) in the strip
  // ahead says the return is that, not someone walking.
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  const double step = params_.layer.resolution;
  const double half = 0.5 * params_.monitor.footprint.width + 0.2;
  for (double d = params_.monitor.footprint.front; d <= range; d += step) {
    for (double y = -half; y <= half + 1e-9; y += step) {
      const Eigen::Vector2d p(pose.x + c * d - s * y, pose.y + s * d + c * y);
      if (guard_.layer().occupied(p, now_s) && !guard_.layer().fresh(p, now_s)) return true;
    }
  }
  return false;
}

AvoidanceStep::AvoidanceStep(const avoidance::AvoidanceParams& params,
                             const map::OccupancyGrid& grid, AvoidancePlanning planning,
                             const trajectory::Trajectory& reference)
    : params_(params),
      planning_(std::move(planning)),
      map_(grid, planning_.cspace),
      guard_(params, &map_),
      replanner_(grid, planning_.cspace, planning_.planner, params.replan_memory),
      narrow_planner_(grid, narrowed(planning_.cspace), fine(planning_.planner),
                      params.replan_memory),
      detour_planner_(grid, {planning_.cspace.robot_radius, 0.0}, fine(planning_.planner)),
      reference_(&reference),
      mission_reference_(&reference),
      waypoints_(planning_.waypoints.empty() ? std::vector<Eigen::Vector2d>{planning_.goal}
                                             : planning_.waypoints),
      waypoint_samples_(avoidance::waypointSamples(reference, waypoints_)) {
  plans_.reserve(static_cast<std::size_t>(2 * params.max_replans + 64));
  cells_.reserve(4096);
  watch_.reserve(4 * robot::kNumFrontSonars);
  if (planning_.threaded) worker_ = std::thread([this] { workerLoop(); });
}

AvoidanceStep::~AvoidanceStep() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

AvoidanceStep::Job AvoidanceStep::makeJob(const geometry::Pose2& pose,
                                          const control::TrackOutput& track, double now_s,
                                          bool detour) {
  Job job;
  job.detour = detour;
  job.utime = toUtime(now_s);
  job.request.start = pose;
  job.request.keep_obstacles = !detour;
  if (!detour && forget_kept_) {
    job.request.forget_kept = true;
    forget_kept_ = false;
  }
  job.request.stamp_s = now_s;
  // A turn the tracker would drive through is not a turn on the spot (it would stop on it).
  job.request.min_turn = 1.5 * planning_.tracker.pivot_min_angle + 0.01;
  job.request.obstacle_radius = cellRadius(params_.layer);
  job.request.footprint = params_.monitor.footprint;
  guard_.layer().occupiedCells(now_s, cells_);
  // The stop zone's returns too: the layer leaves out a whole cone's arc that touches the map,
  // so a box against a wall is only there up to the wall in them. A return on a wall of the map
  // (within map_tolerance: the off-axis points of an oblique echo fall short of it) is the
  // wall, which the planner has: it would narrow the way.
  const std::size_t layer_cells = cells_.size();
  guard_.recentReturns(pose, cells_);
  cells_.erase(
      std::remove_if(cells_.begin() + static_cast<std::ptrdiff_t>(layer_cells), cells_.end(),
                     [this](const Eigen::Vector2d& p) {
                       return map_.clearanceAt(p) <= params_.layer.map_tolerance;
                     }),
      cells_.end());
  job.request.obstacles = cells_;
  // What the guard stops under way: its stop zone's returns (all of them), the layer's cells,
  // its map.
  job.request.turn_stop.monitor = params_.monitor;
  job.request.turn_stop.map = &map_;
  guard_.recentReturns(pose, job.request.turn_stop.points);
  job.request.turn_stop.cells.assign(cells_.begin(),
                                     cells_.begin() + static_cast<std::ptrdiff_t>(layer_cells));
  job.request.turn_stop.omega = planning_.tracker.limits.omega_max;
  // The waypoints still ahead of the nearest sample (the goal always).
  for (std::size_t i = 0; i < waypoints_.size(); ++i) {
    const bool last = i + 1 == waypoints_.size();
    if (last ||
        (waypoint_samples_[i] < reference_->size() && waypoint_samples_[i] > track.ref_index)) {
      job.request.waypoints.push_back(waypoints_[i]);
    }
  }
  for (std::size_t i = 0; i < trail_n_; ++i) {
    job.driven.push_back(trail_[(trail_head_ + kDrivenCap - i) % kDrivenCap]);
  }
  job.max_length = reference_->back().s - track.ref.s + params_.detour_max_extra;
  job.may_move = kBackOffTotal - backed_m_;
  job.old = reference_;
  job.old_index = track.ref_index;
  return job;
}

AvoidanceStep::Job AvoidanceStep::makeStepAside(const geometry::Pose2& pose,
                                                const control::TrackOutput& track, double now_s) {
  // Someone coming head-on walks on: plan past a point kAsideAhead ahead and kAsideOffset to
  // the side the layer holds less on (their cells left out: they will have moved), and let the
  // stop zone hold the robot there until they have passed.
  Job job = makeJob(pose, track, now_s, true);
  job.aside = true;
  // What stays (a box, a bench: static cells) still counts; who walks will have moved on.
  job.request.obstacles.clear();
  guard_.layer().occupiedCells(now_s, cells_);
  for (const Eigen::Vector2d& p : cells_) {
    if (!guard_.layer().fresh(p, now_s)) job.request.obstacles.push_back(p);
  }
  const double c = std::cos(track.ref.theta);
  const double s = std::sin(track.ref.theta);
  const auto ahead = [&](double d, double y) {
    return Eigen::Vector2d(track.ref.x + c * d - s * y, track.ref.y + s * d + c * y);
  };
  int left = 0, right = 0;
  for (double d = 0.5; d <= kAsideLook; d += params_.layer.resolution) {
    for (double y = 0.05; y <= 0.6; y += params_.layer.resolution) {
      left += guard_.layer().occupied(ahead(d, y), now_s) ? 1 : 0;
      right += guard_.layer().occupied(ahead(d, -y), now_s) ? 1 : 0;
    }
  }
  // The freer side; with nothing in the layer yet (someone seen far off), away from the side
  // they come on.
  const double side = left != right             ? (left > right ? -1.0 : 1.0)
                      : approach_lateral_ > 0.0 ? -1.0
                                                : 1.0;
  job.request.waypoints.insert(job.request.waypoints.begin(),
                               ahead(kAsideAhead, side * kAsideOffset));
  return job;
}

AvoidanceStep::Job AvoidanceStep::makeGiveWay(const geometry::Pose2& pose,
                                              const control::TrackOutput& track, double now_s) {
  // What holds the robot (someone standing facing it) and the walls close the way on: back to
  // a pocket, round what the layer and the stop zone hold (for this plan only).
  Job job = makeJob(pose, track, now_s, true);
  job.give_way = true;
  // Where someone walking the way goes: the plan followed now and the mission's (a detour or
  // a step aside may have left the corridor's middle) round the robot.
  const double reach = params_.give_way_range + kLaneBehind;
  const Eigen::Vector2d at(pose.x, pose.y);
  for (const trajectory::Trajectory* ref : {reference_, mission_reference_}) {
    for (const trajectory::Sample& q : *ref) {
      if ((Eigen::Vector2d(q.x, q.y) - at).norm() <= reach) job.lane.emplace_back(q.x, q.y);
    }
  }
  job.entry_from.clear();
  for (const trajectory::Sample& q : *mission_reference_) {
    if ((Eigen::Vector2d(q.x, q.y) - at).norm() <= reach) job.entry_from.push_back(q);
  }
  return job;
}

void AvoidanceStep::startGiveWay(const geometry::Pose2& pose, const control::TrackOutput& track,
                                 double now_s) {
  give_way_tried_ = true;
  submit(makeGiveWay(pose, track, now_s));
}

bool AvoidanceStep::turnAway(trajectory::Trajectory& reference,
                             const avoidance::ReplanRequest& request,
                             const control::MonitorFootprint& body,
                             const avoidance::TurnStop& stop) const {
  // The way of the first turn on the spot: the map's walls kept the guard's tail gap (the grown
  // footprint of `request`) and the points (someone standing close, their echoes' surface)
  // kept off the body itself; the way that keeps more when the shorter one does not. A way that
  // sweeps the body through a point (kGiveWayPointGap) or that the guard stops under way is
  // refused (false: no turn, the robot stands).
  const std::size_t k = turnEnd(reference);
  const double shift = reference[k].t - reference[0].t;
  reference.erase(reference.begin(), reference.begin() + static_cast<std::ptrdiff_t>(k));
  for (trajectory::Sample& q : reference) q.t -= shift;
  const double turn = geometry::wrapAngle(reference.front().theta - request.start.theta);
  bool long_way = false;
  if (std::abs(turn) >= request.min_turn) {
    const avoidance::TurnWay way =
        avoidance::chooseTurn(map_, request.obstacles, request.start, turn, request.footprint, body,
                              kGiveWayPointGap, &stop);
    if (way == avoidance::TurnWay::kRefused) return false;
    long_way = way == avoidance::TurnWay::kLong;
  }
  avoidance::prependTurn(reference, request.start.theta, planning_.planner.max_omega,
                         planning_.planner.dt, request.min_turn, long_way);
  return true;
}

template <typename Turnable>
double AvoidanceStep::moveToTurn(const Job& job, const avoidance::ReplanRequest& request,
                                 bool forward, const Turnable& turnable) const {
  // Straight along the heading, every kBackOffStep, the body clear of the map and the points:
  // back with the axle on the way it came (the front ring does not see behind), forward with
  // the stop zone's returns beyond the move and its stop distance; the least move after which
  // the turn is free there, back first at each distance.
  const geometry::Pose2& at = request.start;
  const control::MonitorFootprint& body = job.request.footprint;
  const control::CollisionMonitorParams& zone = params_.monitor;
  const double gap_now = avoidance::turnGap(map_, request.obstacles, 0.0, at, 0.0, body);
  const double c = std::cos(at.theta);
  const double s = std::sin(at.theta);
  double ahead = zone.horizon;  // m of travel forward to the nearest return
  for (const Eigen::Vector2d& q : request.turn_stop.points) {
    const Eigen::Vector2d d = q - Eigen::Vector2d(at.x, at.y);
    const Eigen::Vector2d r(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    ahead = std::min(
        ahead, control::travelToContact(r, 0.0, 1, zone.footprint, zone.side_margin, zone.horizon));
  }
  bool back_ok = true;
  bool front_ok = forward;
  for (double d = kBackOffStep; d <= kBackOffMax + 1e-9 && (back_ok || front_ok);
       d += kBackOffStep) {
    for (const int dir : {-1, 1}) {
      bool& ok = dir < 0 ? back_ok : front_ok;
      if (!ok) continue;
      const geometry::Pose2 p{at.x + dir * d * c, at.y + dir * d * s, at.theta};
      if (dir < 0) {
        const Eigen::Vector2d axle(p.x, p.y);
        ok = std::any_of(job.driven.begin(), job.driven.end(), [&](const auto& q) {
          return (q - axle).squaredNorm() <= kDrivenTol * kDrivenTol;
        });
      } else {
        ok = d + zone.stop_distance < ahead;
      }
      const double gap = ok ? avoidance::turnGap(map_, request.obstacles, 0.0, p, 0.0, body) : 0.0;
      ok = ok && !(gap < kBackOffGap && gap < gap_now - 1e-3);
      if (ok && turnable(p)) return dir * d;
    }
  }
  return 0.0;
}

double AvoidanceStep::backOffToTurn(const Job& job, const avoidance::ReplanRequest& request,
                                    double turn, const avoidance::TurnStop& stop) const {
  // Straight back along the way it came until a way of the turn is not refused there.
  const control::MonitorFootprint& body = job.request.footprint;
  return -moveToTurn(job, request, false, [&](const geometry::Pose2& p) {
    return avoidance::chooseTurn(map_, request.obstacles, p, turn, request.footprint, body,
                                 kGiveWayPointGap, &stop) != avoidance::TurnWay::kRefused;
  });
}

AvoidanceStep::Result AvoidanceStep::giveWay(const Job& job) {
  Result r;
  r.detour = true;  // refused: wait on, the replan comes at wait_timeout
  const auto t0 = std::chrono::steady_clock::now();
  const control::MonitorFootprint& fp = params_.monitor.footprint;
  avoidance::PocketParams pp;
  pp.range = std::min(params_.give_way_range, job.range);
  pp.offset = params_.give_way_offset;
  pp.clearance = std::hypot(std::max(fp.front, fp.rear), 0.5 * fp.width) + kPocketTurnGap;
  pp.obstacle_radius = planning_.cspace.robot_radius + job.request.obstacle_radius;
  pp.ahead = job.ahead;
  pp.behind = job.behind;
  Eigen::Vector2d pocket;
  if (!avoidance::findPocket(map_, job.request.start, job.lane, job.request.obstacles, pp,
                             pocket)) {
    r.result.error = "no pocket to give way in";
    return r;
  }
  // Its turns on the spot (back, and on out of the pocket) keep the guard's tail gap (8 cm,
  // docs/safety.md "The tail"), not the replanner's 5 cm: a turn the guard drops leaves the
  // robot standing in the way.
  avoidance::ReplanRequest there = job.request;
  there.footprint.front += kGiveWayTurnGap;
  there.footprint.rear += kGiveWayTurnGap;
  there.footprint.width += 2.0 * kGiveWayTurnGap;
  there.turn_map = &map_;
  // Through the way's middle beside the pocket, there and back: the reference's line, where
  // the walls do not slow the robot (the sonar reactions of table 1).
  there.waypoints = {pocket};
  // The way on joins the mission's reference kEntryAhead past the pocket (a smooth turn out of
  // it, not a corner turned on the spot), and the way there passes that point when the robot
  // comes from farther on.
  bool through = false;
  Eigen::Vector2d entry = pocket;
  bool approach = false;
  if (!job.entry_from.empty()) {
    const auto nearest = [&](const Eigen::Vector2d& p) {
      return *std::min_element(job.entry_from.begin(), job.entry_from.end(),
                               [&](const trajectory::Sample& a, const trajectory::Sample& b) {
                                 return std::hypot(a.x - p.x(), a.y - p.y()) <
                                        std::hypot(b.x - p.x(), b.y - p.y());
                               });
    };
    const trajectory::Sample beside = nearest(pocket);
    r.pocket_way_theta = beside.theta;
    const double s_out = beside.s + kEntryAhead;
    for (const trajectory::Sample& q : job.entry_from) {
      if (q.s >= s_out && q.s <= s_out + kEntryReach) {
        entry = {q.x, q.y};
        through =
            map_.isFreeAt(entry) && std::hypot(beside.x - pocket.x(), beside.y - pocket.y()) <=
                                        params_.give_way_offset + kEntryReach;
        break;
      }
    }
    const Eigen::Vector2d from(job.request.start.x, job.request.start.y);
    approach = through && nearest(from).s > s_out + kEntryReach;
  }
  if (approach) there.waypoints.insert(there.waypoints.begin(), entry);
  avoidance::ReplanResult a = detour_planner_.plan(there);
  const avoidance::TurnStop& stop = job.request.turn_stop;
  if (a.ok) {
    const double turn =
        geometry::wrapAngle(a.reference[turnEnd(a.reference)].theta - there.start.theta);
    if (!turnAway(a.reference, there, job.request.footprint, stop)) {
      r.result.error = "the turn to give way would sweep someone beside the robot";
      r.turn_refused = true;
      r.backoff_m = backOffToTurn(job, there, turn, stop);
      return r;
    }
  }
  if (!a.ok) {
    r.result = std::move(a);
    return r;
  }
  // On from the pocket to the rest of the mission: who stood in the way will have passed.
  avoidance::ReplanRequest on = there;
  on.waypoints = job.request.waypoints;
  if (through) on.waypoints.insert(on.waypoints.begin(), entry);
  const trajectory::Sample last = a.reference.back();
  on.start = {last.x, last.y, last.theta};
  on.obstacles.clear();
  avoidance::ReplanResult b = detour_planner_.plan(on);
  if (!b.ok) {
    r.result = std::move(b);
    return r;
  }
  r.result = std::move(a);
  r.pocket = {last.x, last.y};
  r.pocket_s = last.s;
  // The heading out of the pocket: where its turn on the spot ends.
  r.pocket_out_theta = b.reference.back().theta;
  for (const trajectory::Sample& q : b.reference) {
    if (q.s > b.reference.front().s + 1e-3) {
      r.pocket_out_theta = q.theta;
      break;
    }
  }
  const double ds = last.s - b.reference.front().s;
  const double dt = last.t + planning_.period_s - b.reference.front().t;
  for (trajectory::Sample q : b.reference) {
    q.s += ds;
    q.t += dt;
    r.result.reference.push_back(q);
  }
  // The mission's waypoints (the pocket is not one: later plans go to the mission's).
  r.result.waypoints.assign(1, Eigen::Vector2d(job.request.start.x, job.request.start.y));
  r.result.waypoints.insert(r.result.waypoints.end(), b.waypoints.begin() + (through ? 2 : 1),
                            b.waypoints.end());
  r.result.dropped = b.dropped;
  r.result.plan_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

AvoidanceStep::Result AvoidanceStep::work(const Job& job) {
  Result r;
  r.detour = job.detour;
  if (job.give_way) {
    r = giveWay(job);
    if (!r.result.ok && job.fallback != nullptr) return work(*job.fallback);
  } else if (job.detour) {
    r.result = detour_planner_.plan(job.request);
  } else {
    // Where an obstacle narrows the way (a bench half across a corridor) the planner's margin
    // may shut it: the same plan with the narrow margin is taken when it is much shorter (the
    // stop zone and the detours still keep the robot off what the sonars see).
    r.result = replanner_.plan(job.request);
    avoidance::ReplanResult narrow = narrow_planner_.plan(job.request);
    const double time_s = r.result.plan_time_s + narrow.plan_time_s;
    const auto length = [](const avoidance::ReplanResult& p) {
      return p.reference.back().s - p.reference.front().s;
    };
    if (narrow.ok && (!r.result.ok || length(narrow) + kNarrowGain < length(r.result))) {
      r.result = std::move(narrow);
    }
    r.result.plan_time_s = time_s;
  }
  if (!r.result.ok) return r;
  if (!job.give_way && !job.aside) {
    // The first turn on the spot, the way the replanner chose: the guard stops it both ways
    // (the replanner turns it the other way when that one is free) where the robot stands.
    // Move straight to where a way is free, and plan from there (the robot touched a bench's
    // corner turning beside it: docs/safety.md, bench seed 37).
    const trajectory::Trajectory& ref = r.result.reference;
    const std::size_t k = turnEnd(ref);
    const avoidance::TurnStop& ts = job.request.turn_stop;
    if (k > 0 && ts.omega > 0.0) {
      double turn = geometry::wrapAngle(ref[k].theta - job.request.start.theta);
      if (turn * ref[0].omega < 0.0) turn = avoidance::otherWay(turn);
      const auto stopped = [&](const geometry::Pose2& at, double t) {
        return avoidance::turnStopped(ts.monitor, ts.map, ts.points, at, t, ts.omega, ts.cells);
      };
      if (stopped(job.request.start, turn)) {
        const double other = avoidance::otherWay(turn);
        r.move_m = moveToTurn(job, job.request, true, [&](const geometry::Pose2& p) {
          return !stopped(p, turn) || !stopped(p, other);
        });
        if (std::abs(r.move_m) > job.may_move + 1e-9) r.move_m = 0.0;
        if (r.move_m != 0.0 && !job.detour) {
          // Not taken: what it kept in the map is planned again from where the robot goes.
          replanner_.unkeep(job.request.stamp_s);
          narrow_planner_.unkeep(job.request.stamp_s);
        }
      }
    }
  }
  const trajectory::Trajectory& ref = r.result.reference;
  const double length = ref.back().s - ref.front().s;
  if (job.aside && r.result.dropped > 0) {  // the point aside is not free: no room there
    r.result.ok = false;
    r.result.error = "no room to step aside";
    return r;
  }
  if (job.detour && !job.give_way && length > job.max_length) {
    r.result.ok = false;
    r.result.error = "no local detour (the way round is " + std::to_string(length) + " m)";
    return r;
  }
  auto plan = std::make_unique<AvoidancePlan>();
  plan->reference = std::move(r.result.reference);
  plan->waypoints = r.result.waypoints;
  // The point aside is not part of the mission: later plans go to the mission's waypoints.
  if (job.aside && plan->waypoints.size() > 2) plan->waypoints.erase(plan->waypoints.begin() + 1);
  plan->waypoint_samples = avoidance::waypointSamples(plan->reference, plan->waypoints);
  plan->detour = job.detour;
  plan->aside = job.aside;
  plan->give_way = job.give_way;
  plan->pocket = r.pocket;
  plan->pocket_s = r.pocket_s;
  plan->pocket_out_theta = r.pocket_out_theta;
  plan->pocket_way_theta = r.pocket_way_theta;
  if (job.give_way) {
    for (const trajectory::Sample& q : job.entry_from) {
      const Eigen::Vector2d l(q.x, q.y);
      if ((l - plan->pocket).norm() <= kWatchRange + kWatchLane) plan->watch_lane.push_back(l);
    }
  }
  if (job.detour && job.old != nullptr) {
    plan->detour_path = detourPart(plan->reference, *job.old, job.old_index, kDetourSpacing,
                                   kDetourOn, kDetourMaxLength, plan->rejoin_s);
  }
  try {
    plan->tracker = std::make_unique<control::Tracker>(
        plan->reference, planning_.goal, planning_.tracker, planning_.sonar, planning_.period_s);
  } catch (const std::exception& e) {
    r.result.ok = false;
    r.result.error = std::string("the new reference cannot be tracked: ") + e.what();
    return r;
  }
  plan->message = makePlan(plan->reference, plan->waypoints, job.utime);
  r.plan = std::move(plan);
  return r;
}

void AvoidanceStep::workerLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || job_ != nullptr; });
    if (stop_) return;
    const std::unique_ptr<Job> job = std::move(job_);
    lock.unlock();
    auto result = std::make_unique<Result>(work(*job));
    lock.lock();
    result_ = std::move(result);
  }
}

void AvoidanceStep::submit(Job job) {
  planning_now_ = true;
  if (!planning_.threaded) {
    result_ = std::make_unique<Result>(work(job));
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = std::make_unique<Job>(std::move(job));
  }
  wake_.notify_one();
}

bool AvoidanceStep::poll(Result& out) {
  std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
  if (planning_.threaded && !lock.try_lock()) return false;  // never wait on the worker
  if (result_ == nullptr) return false;
  out = std::move(*result_);
  result_.reset();
  planning_now_ = false;
  return true;
}

void AvoidanceStep::adopt(std::unique_ptr<AvoidancePlan> plan) {
  plans_.push_back(std::move(plan));
  const AvoidancePlan& p = *plans_.back();
  reference_ = &p.reference;
  waypoints_ = p.waypoints;
  waypoint_samples_ = p.waypoint_samples;
  (p.detour ? detours_ : replans_) += 1;
  if (p.detour) last_detour_at_ = {p.reference.front().x, p.reference.front().y};
  giving_way_ = p.give_way ? &p : nullptr;
  give_way_phase_ = GiveWayPhase::kGoing;
  backed_m_ = 0.0;
  give_ways_ += p.give_way ? 1 : 0;
  active_detour_ = p.detour && !p.detour_path.empty() ? &p : nullptr;
  guard_.resetWait();
  held_since_ = -1.0;
  detour_tried_ = false;
  give_way_tried_ = false;
  hold_unmapped_ = false;
  out_.mode = AvoidanceMode::kNewPlan;
}

bool AvoidanceStep::givingWay(const geometry::Pose2& pose, const control::TrackOutput& track,
                              double now_s) {
  if (giving_way_ == nullptr) return false;
  const AvoidancePlan& p = *giving_way_;
  if (give_way_phase_ == GiveWayPhase::kGoing) {
    const bool there = track.ref.s >= p.pocket_s - kPocketOn &&
                       std::hypot(pose.x - p.pocket.x(), pose.y - p.pocket.y()) < kPocketReached;
    if (!there) return false;
    // In the pocket, out of their line: whoever stood facing the robot walks on. The plan turns
    // the robot on the spot to face the way out, where its sonars see the way.
    give_way_phase_ = GiveWayPhase::kTurning;
    guard_.resetWait();
    held_since_ = -1.0;
    hold_unmapped_ = false;
  }
  if (give_way_phase_ == GiveWayPhase::kTurning) {
    if (std::abs(geometry::wrapAngle(pose.theta - p.pocket_out_theta)) > kFacingOut) return false;
    give_way_phase_ = GiveWayPhase::kWatching;
    give_way_since_ = now_s;
    give_way_seen_ = now_s;
    give_way_side_ = 0;
  }
  // Watching the way out: someone on the way near (a return the map does not explain) is ahead
  // of the pocket (along the mission's way on) or behind it. Out once the last one seen was
  // behind (they have passed, or walk the robot's way behind it: it leaves ahead of them), or
  // after give_way_wait with nobody seen; someone seen ahead who walked on out of sight will
  // come back (the corridor's far end): wait for them to pass, at most kGiveWayMaxWait.
  watch_.clear();
  guard_.recentReturns(pose, watch_);
  const auto onLane = [&](const Eigen::Vector2d& q) {
    return std::any_of(p.watch_lane.begin(), p.watch_lane.end(), [&](const Eigen::Vector2d& l) {
      return (q - l).squaredNorm() <= kWatchLane * kWatchLane;
    });
  };
  const Eigen::Vector2d way(std::cos(p.pocket_way_theta), std::sin(p.pocket_way_theta));
  for (const Eigen::Vector2d& q : watch_) {
    if ((q - Eigen::Vector2d(pose.x, pose.y)).norm() <= kWatchRange &&
        map_.clearanceAt(q) > params_.layer.map_tolerance && onLane(q)) {
      give_way_seen_ = now_s;
      give_way_side_ = (q - p.pocket).dot(way) >= 0.0 ? 1 : -1;
      break;
    }
  }
  const bool passed = give_way_side_ < 0;
  const bool nobody = give_way_side_ == 0 && now_s - give_way_since_ >= params_.give_way_wait;
  if (passed || nobody || now_s - give_way_since_ >= kGiveWayMaxWait) {
    giving_way_ = nullptr;
    give_way_phase_ = GiveWayPhase::kGoing;
    return false;
  }
  out_.command = {};
  out_.mode = AvoidanceMode::kGivingWay;
  return true;
}

void AvoidanceStep::estimateJumped(double now_s) {
  guard_.layer().clear();
  trail_n_ = 0;  // world points through the old estimate
  forget_kept_ = true;
  jumped_at_ = now_s;
  jump_retries_ = 0;
  retry_at_ = -1.0;
  replan_requested_ = true;
}

const AvoidanceOutput& AvoidanceStep::step(const geometry::Pose2& pose,
                                           const robot::RobotState& state, double now_s,
                                           const control::TrackOutput& track) {
  pose_ = pose;
  input_ = track.command;
  last_now_ = now_s;
  // A detour is over once the robot is past where it rejoins the plan it replaced.
  if (active_detour_ != nullptr && track.ref.s >= active_detour_->rejoin_s) {
    active_detour_ = nullptr;
  }
  const Eigen::Vector2d axle(pose.x, pose.y);
  if (trail_n_ == 0 || (axle - trail_[trail_head_]).norm() >= kDrivenSpacing) {
    trail_head_ = (trail_head_ + 1) % kDrivenCap;
    trail_[trail_head_] = axle;
    trail_n_ = std::min(trail_n_ + 1, kDrivenCap);
  }
  out_.guard = guard_.step(pose, state, now_s, track.command);
  out_.command = out_.guard.command;
  out_.mode = AvoidanceMode::kGuard;
  const avoidance::GuardMode g = out_.guard.mode;
  if (g == avoidance::GuardMode::kBumpFault) {
    out_.mode = AvoidanceMode::kBumpFault;
    return out_;
  }
  if (after_move_ != AfterMove::kNone) {
    // Moving to plan from there: nothing else until it is done, then the plan. A replan or a
    // detour waits until the robot stands: planned while it still rolls on along the way the
    // new plan goes, the tracker found itself past the plan's first turn on the spot, facing
    // 2.3 rad off it, and tracked on the spot until the run's end (slow_walker seed 39).
    if (guard_.backingOff()) return out_;
    if (after_move_ != AfterMove::kGiveWay &&
        (std::abs(state.v) > kStandingV || std::abs(state.omega) > kStandingOmega)) {
      out_.command = {};
      return out_;
    }
    const AfterMove next = after_move_;
    after_move_ = AfterMove::kNone;
    if (!planning_now_) {
      if (next == AfterMove::kGiveWay) {
        startGiveWay(pose, track, now_s);
      } else {
        submit(makeJob(pose, track, now_s, next == AfterMove::kDetour));
      }
    }
  }
  if (g != avoidance::GuardMode::kBackingOff && givingWay(pose, track, now_s)) return out_;
  // A hold lasts through short releases: the stop zone lets the robot creep on at v_creep
  // and stops it again a few centimetres on (someone in the way, a bench beside the way), so
  // the time held counts from the first stop until the robot has been free for kHoldGap or has
  // got kHoldMoved away from where it was first stopped. Only for something the map does not
  // have: creeping through a narrow door of the map (the stop zone stopping on its jambs) is
  // the reference's own way, which no detour improves (one planned there turned on the spot
  // into the jamb).
  const bool held_now =
      g == avoidance::GuardMode::kWaiting || g == avoidance::GuardMode::kReplanDue;
  if (held_now) {
    if (held_since_ < 0.0) {
      held_since_ = now_s;
      hold_at_ = {pose.x, pose.y};
    }
    last_held_ = now_s;
    hold_unmapped_ = hold_unmapped_ || out_.guard.unmapped_stop;
  } else if (held_since_ >= 0.0 &&
             (!hold_unmapped_ || now_s - last_held_ > kHoldGap ||
              std::hypot(pose.x - hold_at_.x(), pose.y - hold_at_.y()) > kHoldMoved)) {
    held_since_ = -1.0;
    detour_tried_ = false;
    give_way_tried_ = false;
    hold_unmapped_ = false;
    turn_refused_s_ = -1.0;
  }
  const bool held = held_since_ >= 0.0;
  const bool turn_stopped = std::abs(track.command.v) <= kTurnAskedV &&
                            std::abs(track.command.omega) >= kTurnAsked && !planning_now_ &&
                            g != avoidance::GuardMode::kBackingOff && out_.command.v == 0.0 &&
                            out_.command.omega == 0.0;
  if (!turn_stopped) {
    turn_stopped_since_ = -1.0;
  } else if (turn_stopped_since_ < 0.0) {
    turn_stopped_since_ = now_s;
  }
  // A give-way's turn refused (someone beside the tail): the robot stands still, no turn either.
  if (held && turn_refused_s_ >= 0.0) out_.command = {};
  const bool approaching = closingIn(pose, state, now_s);
  if (approaching) last_approach_s_ = now_s;
  if (retry_at_ >= 0.0 && !planning_now_) {
    // A replan after a jump found no way: stand (never move without a plan) until the retry.
    if (now_s < retry_at_) {
      out_.mode = AvoidanceMode::kPlanning;
      out_.command = {};
      return out_;
    }
    retry_at_ = -1.0;
    replan_requested_ = true;
  }
  if (!held && !planning_now_ && !replan_requested_ && turn_stopped_since_ >= 0.0 &&
      now_s - turn_stopped_since_ >= kStoppedTurnWait) {
    turn_stopped_since_ = -1.0;
    if (params_.give_way && giving_way_ == nullptr && last_approach_s_ >= 0.0 &&
        now_s - last_approach_s_ < kGiveWayMemory) {
      startGiveWay(pose, track, now_s);
    } else if (static_cast<int>(replans_) >= params_.max_replans) {
      blocked_ = "blocked at " + where(pose.x, pose.y) + ": a turn on the spot stopped after " +
                 std::to_string(replans_) + " replans";
      out_.mode = AvoidanceMode::kBlocked;
      out_.command = {};
      return out_;
    } else {
      replan_requested_ = true;
    }
  }
  if (!held && !planning_now_ && !replan_requested_) {
    // Someone coming head-on: step aside now, before the stop zone holds the robot in the way.
    if (!approaching || now_s < next_early_detour_) return out_;
    next_early_detour_ = now_s + kEarlyDetourPause;
    Job aside = makeStepAside(pose, track, now_s);
    const bool narrow = roomBeside(pose) < params_.monitor.footprint.width + 2.0 * kPassMargin;
    if (params_.give_way && narrow && approach_range_ - kEarlyGiveWayMargin > kEarlyGiveWayMin) {
      // A pocket beside or ahead, short of where they will be met: go there now (it is the
      // way round someone walking a corridor too narrow for both); else step aside.
      Job early = makeGiveWay(pose, track, now_s);
      early.ahead = approach_range_ - kEarlyGiveWayMargin;
      early.behind = kEarlyGiveWayBehind;
      early.range = early.ahead + params_.give_way_offset + kEarlyGiveWayBehind;
      early.fallback = std::make_shared<Job>(std::move(aside));
      submit(std::move(early));
    } else {
      submit(std::move(aside));
    }
  }
  if (!planning_now_ && replan_requested_) {
    replan_requested_ = false;
    submit(makeJob(pose, track, now_s, false));
  } else if (held && !planning_now_) {
    const double held_for = now_s - held_since_;
    const bool give_way_due = params_.give_way && !give_way_tried_ && hold_unmapped_ &&
                              (turn_refused_s_ < 0.0 || now_s - turn_refused_s_ >= kGiveWayRetry) &&
                              last_approach_s_ >= 0.0 &&
                              held_since_ - last_approach_s_ < kGiveWayMemory;
    if (held_now && (g == avoidance::GuardMode::kReplanDue || held_for >= params_.wait_timeout)) {
      if (static_cast<int>(replans_) >= params_.max_replans) {
        blocked_ = "blocked at " + where(pose.x, pose.y) + ": still shut after " +
                   std::to_string(replans_) + " replans";
        out_.mode = AvoidanceMode::kBlocked;
        out_.command = {};
        return out_;
      }
      submit(makeJob(pose, track, now_s, false));
    } else if (give_way_due && held_for >= params_.give_way_after) {
      // Someone came towards the robot and stands facing it: a detour round them is planned
      // through where they will walk (it led the robot on beside them, both standing).
      startGiveWay(pose, track, now_s);
    } else if (!give_way_due && turn_refused_s_ < 0.0 && !detour_tried_ &&
               held_for >= params_.detour_after &&
               std::hypot(pose.x - last_detour_at_.x(), pose.y - last_detour_at_.y()) >
                   kDetourAgain) {
      detour_tried_ = true;
      submit(makeJob(pose, track, now_s, true));
    }
  }
  if (planning_now_) {
    out_.mode = AvoidanceMode::kPlanning;
    out_.command = {};  // held stopped while planning
    Result r;
    if (poll(r)) {
      max_plan_s_ = std::max(max_plan_s_, r.result.plan_time_s);
      const double move = std::abs(r.move_m);
      if (r.plan != nullptr && move > 0.0) {
        // Its first turn would be stopped both ways here: move to where it is not, plan there.
        guard_.moveStraight(r.move_m);
        backed_m_ += move;
        after_move_ = r.detour ? AfterMove::kDetour : AfterMove::kReplan;
      } else if (r.plan != nullptr) {
        turn_refused_s_ = -1.0;
        adopt(std::move(r.plan));
      } else if (r.turn_refused) {
        // Stand and ask again as they move: never turn into them; or back straight off along
        // the way the robot came to where it can turn, and give way from there.
        turn_refused_s_ = now_s;
        give_way_tried_ = false;
        if (r.backoff_m > 0.0 && backed_m_ + r.backoff_m <= kBackOffTotal + 1e-9) {
          guard_.backOff(r.backoff_m);
          backed_m_ += r.backoff_m;
          after_move_ = AfterMove::kGiveWay;
        }
      } else if (!r.detour && jump_retries_ < kJumpRetries &&
                 (jump_retries_ > 0 || now_s - jumped_at_ <= kJumpSettle)) {
        ++jump_retries_;
        retry_at_ = now_s + kJumpRetryWait;
      } else if (!r.detour) {
        blocked_ = "blocked at " + where(pose.x, pose.y) + ": " + r.result.error;
        out_.mode = AvoidanceMode::kBlocked;
      }  // a refused detour: wait on, the replan comes at wait_timeout
    }
  }
  return out_;
}

}  // namespace p3dx::daemon
