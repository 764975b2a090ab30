#include "p3dx/control/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace p3dx::control {

namespace {

// A turn on the spot the nearest-point search may not jump: facing back more than this (rad).
constexpr double kTurnBack = 0.75 * geometry::kPi;

}  // namespace

Tracker::Tracker(const trajectory::Trajectory& reference, const Eigen::Vector2d& goal,
                 const TrackerParams& control, const SonarReactionParams& sonar, double period_s)
    : reference_(reference), goal_(goal), control_(control), sonar_(sonar), period_s_(period_s) {
  if (reference_.size() < 2) {
    throw std::invalid_argument("Tracker: the reference needs at least two samples, got " +
                                std::to_string(reference_.size()));
  }
  total_length_ = reference_.back().s - reference_.front().s;
  // Runs of samples at one position (turns on the spot), and the first one ahead of each sample.
  const std::size_t n = reference_.size();
  pivot_end_.resize(n);
  next_pivot_.assign(n + 1, n);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t j = i;
    while (j + 1 < n && std::hypot(reference_[j + 1].x - reference_[i].x,
                                   reference_[j + 1].y - reference_[i].y) < 1e-4) {
      ++j;
    }
    pivot_end_[i] = j;
  }
  for (std::size_t i = n; i-- > 0;) {
    const std::size_t j = pivot_end_[i];
    const bool pivot = j > i && j + 1 < n &&
                       std::fabs(geometry::wrapAngle(reference_[j].theta - reference_[i].theta)) >=
                           control_.pivot_min_angle;
    next_pivot_[i] = pivot ? i : next_pivot_[i + 1];
  }
}

TrackOutput Tracker::step(const geometry::Pose2& pose, const robot::RobotState& state,
                          double now_s) {
  TrackOutput out;
  // (2) The nearest reference sample; (6) the sonar reactions; then the phase of the run.
  locate(pose, out);
  const SonarReaction reaction = react(state, now_s, out);
  advancePhase(now_s, out);
  out.phase = phase_;

  // (3)-(5) The command of the phase, plus the sonar's turn-away correction.
  Twist desired;
  if (phase_ == TrackPhase::kPivoting) {
    desired = pivot(pose, out);
  } else if (phase_ == TrackPhase::kRegulating) {
    desired = regulate(pose, reaction, out);
  } else if (phase_ == TrackPhase::kTracking) {
    desired = track(pose, reaction, out);
  }
  // Not while turning on the spot: the turn ends within pivot_tolerance of its heading, and a
  // turn-away near an obstacle kept it swinging round that heading for ever.
  if (phase_ == TrackPhase::kTracking || phase_ == TrackPhase::kRegulating) {
    desired.omega += out.sonar_adjust;
  }

  // (7) Limits on v, omega and their rates of change.
  out.command = phase_ == TrackPhase::kDone
                    ? robot::VelocityCommand{}
                    : applyLimits(desired, last_command_, period_s_, control_.limits);
  last_command_ = out.command;
  return out;
}

void Tracker::rejoin(const geometry::Pose2& pose) {
  if (phase_ == TrackPhase::kDone) return;
  double nearest = std::numeric_limits<double>::infinity();
  for (const trajectory::Sample& q : reference_) {
    nearest = std::min(nearest, std::hypot(q.x - pose.x, q.y - pose.y));
  }
  const double s_last = reference_[search_.index].s;
  std::size_t best = search_.index;
  double best_ds = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < reference_.size(); ++i) {
    const trajectory::Sample& q = reference_[i];
    if (std::hypot(q.x - pose.x, q.y - pose.y) > nearest + 0.5) continue;
    const double ds = std::abs(q.s - s_last);
    if (ds < best_ds) {
      best_ds = ds;
      best = i;
    }
  }
  search_.index = best;
  phase_ = TrackPhase::kTracking;
}

void Tracker::locate(const geometry::Pose2& pose, TrackOutput& out) {
  // Searched forward from the last one (not while turning on a corner: the search would stay on
  // the run's first sample anyway).
  if (phase_ == TrackPhase::kPivoting) {
    pivot_left_ -= geometry::wrapAngle(pose.theta - pivot_heading_);
    pivot_heading_ = pose.theta;
    if (std::fabs(pivot_left_) < control_.pivot_tolerance) {
      phase_ = TrackPhase::kTracking;
      search_.index = pivot_to_;
    }
  }
  if (phase_ != TrackPhase::kPivoting) {
    const std::size_t ahead = next_pivot_[search_.index];
    search_ = nearestPoint(search_, reference_, pose, control_.search).state;
    // The search's window may reach past a whole turn on the spot whose way out runs back
    // beside its way in (a give-way's pocket, docs/safety.md): landing there facing back from
    // the way on (more than kTurnBack), the turn is made, not jumped (the robot tracked on facing
    // the wrong way, turning slowly on the spot until the run's time limit). A corner's quarter
    // turn jumped is the lap's own way (the tracking law turns it).
    std::size_t p = next_pivot_[search_.index];
    if (ahead < reference_.size() && search_.index > pivot_end_[ahead] &&
        std::fabs(geometry::wrapAngle(reference_[search_.index].theta - pose.theta)) > kTurnBack) {
      p = ahead;
    }
    if (phase_ == TrackPhase::kTracking && p < reference_.size() && search_.index >= p) {
      phase_ = TrackPhase::kPivoting;  // on the corner: stop and turn
      pivot_to_ = pivot_end_[p];
      search_.index = p;
      // The way the run's samples go: a run of more than half a turn goes the long way round
      // (a replan keeping the tail off a wall on the short side, avoidance::prependTurn), and
      // the turn left is counted from the heading on, not wrapped to the shorter way.
      double run = 0.0;
      for (std::size_t k = p; k < pivot_to_; ++k) {
        run += geometry::wrapAngle(reference_[k + 1].theta - reference_[k].theta);
      }
      pivot_left_ = geometry::wrapAngle(reference_[pivot_to_].theta - pose.theta);
      if (std::fabs(run) > geometry::kPi && pivot_left_ * run < 0.0) {
        pivot_left_ += std::copysign(2.0 * geometry::kPi, run);
      }
      pivot_heading_ = pose.theta;
    }
  }
  out.ref_index = search_.index;
  out.ref = reference_[search_.index];
  out.goal_distance = (Eigen::Vector2d(pose.x, pose.y) - goal_).norm();
  out.progress = total_length_ > 0.0
                     ? std::clamp((out.ref.s - reference_.front().s) / total_length_, 0.0, 1.0)
                     : 1.0;
}

SonarReaction Tracker::react(const robot::RobotState& state, double now_s, TrackOutput& out) const {
  // Fresh readings only (stale ones count as no echo).
  SonarRanges ranges{};
  for (int i = 0; i < robot::kNumFrontSonars; ++i) {
    const robot::SonarReading& r = state.sonar[i];
    const bool fresh = r.stamp_s >= 0.0 && now_s - r.stamp_s <= sonar_.max_age;
    ranges[i] = fresh ? r.range_m : robot::kSonarMaxRange;
  }
  SonarReaction reaction;
  if (sonar_.enabled) reaction = sonarReaction(ranges, sonar_.params);
  out.danger_level = reaction.overall;
  out.danger = reaction.level;
  out.sonar_adjust = sonar_.enabled ? reaction.omega_correction : 0.0;
  return reaction;
}

void Tracker::advancePhase(double now_s, const TrackOutput& out) {
  // Past the last sample the regulator (or nothing) takes over.
  const double remaining = reference_.back().s - out.ref.s;
  if (phase_ == TrackPhase::kTracking && search_.index >= reference_.size() - 1) {
    phase_ = control_.posture_regulation ? TrackPhase::kRegulating : TrackPhase::kDone;
    regulating_since_ = now_s;
  }
  if (phase_ == TrackPhase::kTracking && remaining < control_.goal_tolerance &&
      out.goal_distance < control_.stop_tolerance) {
    phase_ = TrackPhase::kDone;  // already on the goal before the last sample
  }
  if (phase_ == TrackPhase::kRegulating) {
    if (out.goal_distance < control_.stop_tolerance ||
        (out.goal_distance < control_.goal_tolerance &&
         now_s - regulating_since_ > control_.settle_time)) {
      phase_ = TrackPhase::kDone;
    }
  }
}

Twist Tracker::pivot(const geometry::Pose2& pose, TrackOutput& out) const {
  const double err = pivot_left_;
  const Twist desired{0.0, control_.pivot_gain * err};
  const TrackingErrors e = trackingErrors(referenceFromSample(out.ref), pose);
  out.e_x = e.e_x;
  out.e_y = e.e_y;
  out.e_theta = err;
  out.v_ref = 0.0;
  out.omega_ref = std::clamp(desired.omega, -control_.limits.omega_max, control_.limits.omega_max);
  return desired;
}

Twist Tracker::regulate(const geometry::Pose2& pose, const SonarReaction& reaction,
                        TrackOutput& out) const {
  // Into the goal position; the heading of the last sample (the lab's direction).
  const geometry::Pose2 goal_pose{goal_.x(), goal_.y(), reference_.back().theta};
  Twist desired = postureRegulation(goal_pose, pose, control_.posture).command;
  desired.v *= reaction.v_scale;
  const TrackingErrors e = trackingErrors(referenceFromSample(reference_.back()), pose);
  out.e_x = e.e_x;
  out.e_y = e.e_y;
  out.e_theta = e.e_theta;
  out.v_ref = desired.v;
  out.omega_ref = 0.0;
  return desired;
}

Twist Tracker::track(const geometry::Pose2& pose, const SonarReaction& reaction,
                     TrackOutput& out) const {
  // Constant cruise speed, ramped down into the next stop (a corner or the last sample);
  // omega_ref from the path's curvature at that speed (the same path whatever the speed).
  const double remaining = reference_.back().s - out.ref.s;
  const std::size_t p = next_pivot_[search_.index];
  const double to_stop = p < reference_.size() ? reference_[p].s - out.ref.s : remaining;
  const double ramp = std::sqrt(2.0 * control_.end_decel * std::max(0.0, to_stop));
  const double v_ref =
      std::max(std::min(control_.v_ref, ramp), std::min(control_.v_min, control_.v_ref));
  Reference ref = referenceFromSample(out.ref);
  ref.v = v_ref;
  ref.omega = out.ref.curvature * v_ref;
  ref = scaleReference(ref, reaction.v_scale);
  const TrackingOutput law =
      trackingLaw(ref, pose, control_.law, sonar_.enabled ? reaction.inhibit : TurnInhibit{});
  out.e_x = law.errors.e_x;
  out.e_y = law.errors.e_y;
  out.e_theta = law.errors.e_theta;
  out.v_ref = ref.v * law.turn_scale;
  out.omega_ref = law.omega_feedforward;
  return law.command;
}

}  // namespace p3dx::control
