#include "p3dx/daemon/relocalization.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "p3dx/robot/p3dx_params.hpp"

namespace p3dx::daemon {

namespace {

constexpr double kStandingSpeed = 0.02;  // m/s: the robot stands below this ...
constexpr double kStandingOmega = 0.05;  // rad/s ... and this
constexpr double kFreshReading = 1.0;    // s: older sonar readings say nothing about now

void require(bool ok, const char* field, double value, const char* what) {
  if (!ok) {
    throw std::invalid_argument(std::string("RelocalizeOptions.") + field + " " + what + ", got " +
                                std::to_string(value));
  }
}

}  // namespace

void validate(const RelocalizeOptions& o) {
  require(o.lost_after_s >= 0.0, "lost_after_s", o.lost_after_s, "must be >= 0");
  require(o.uncertain_after_s >= 0.0, "uncertain_after_s", o.uncertain_after_s, "must be >= 0");
  require(o.turn_rate > 0.0 && o.turn_rate <= 2.0, "turn_rate", o.turn_rate,
          "must be in (0, 2] rad/s");
  require(o.clearance >= 0.0, "clearance", o.clearance, "must be >= 0");
  require(o.timeout_s > 0.0, "timeout_s", o.timeout_s, "must be > 0");
  require(o.max_sweeps >= 1, "max_sweeps", o.max_sweeps, "must be >= 1");
  require(o.drive_between >= 0.0, "drive_between", o.drive_between, "must be >= 0");
  require(o.localized_for_s >= 0.0, "localized_for_s", o.localized_for_s, "must be >= 0");
}

Relocalization::Relocalization(const RelocalizeOptions& options) : o_(options) {
  validate(o_);
}

bool Relocalization::clearToTurn(const robot::RobotState& state, double now_s) const {
  for (int i = 0; i < robot::kNumFrontSonars; ++i) {
    const robot::SonarReading& r = state.sonar[static_cast<std::size_t>(i)];
    if (r.stamp_s < 0.0 || now_s - r.stamp_s > kFreshReading) continue;
    if (!(r.range_m < robot::kSonarMaxRange)) continue;  // no echo
    const geometry::Pose2& m = robot::kFrontSonarMounts[static_cast<std::size_t>(i)];
    const double ex = m.x + r.range_m * std::cos(m.theta);
    const double ey = m.y + r.range_m * std::sin(m.theta);
    if (std::hypot(ex, ey) < o_.clearance) return false;
  }
  return true;
}

void Relocalization::fail(const char* why) {
  out_.phase = RelocalizePhase::kFailed;
  out_.active = true;
  out_.command = {};
  why_ = why;
}

const RelocalizeOutput& Relocalization::step(const localization::Health& health,
                                             const robot::RobotState& state, double now_s) {
  out_.request_sweep = false;
  out_.rejoin = false;
  out_.command = {};
  if (!o_.enabled || out_.phase == RelocalizePhase::kFailed) {
    out_.active = out_.phase == RelocalizePhase::kFailed;
    return out_;
  }
  if (have_odom_) driven_ += std::hypot(state.odom.x - last_odom_.x, state.odom.y - last_odom_.y);
  last_odom_ = state.odom;
  have_odom_ = true;
  const bool localized = health.confidence == localization::Confidence::kLocalized;
  const bool lost = health.confidence == localization::Confidence::kLost;
  if (out_.phase == RelocalizePhase::kIdle) {
    if (localized) {
      lost_since_ = unsure_since_ = -1.0;
      if (localized_since_ < 0.0) localized_since_ = now_s;
      if (now_s - localized_since_ >= o_.localized_for_s) in_a_row_ = 0;
      out_.active = false;
      return out_;
    }
    localized_since_ = -1.0;
    if (unsure_since_ < 0.0) unsure_since_ = now_s;
    if (!lost) lost_since_ = -1.0;
    if (lost && lost_since_ < 0.0) lost_since_ = now_s;
    const bool due = (lost && now_s - lost_since_ >= o_.lost_after_s) ||
                     now_s - unsure_since_ >= o_.uncertain_after_s;
    if (!due || health.sweeping || (swept_ && driven_ < o_.drive_between)) {
      out_.active = false;
      return out_;
    }
    if (in_a_row_ >= o_.max_sweeps) {
      fail("localization lost: the sweeps found nothing it could trust");
      return out_;
    }
    out_.phase = RelocalizePhase::kStopping;
    started_s_ = now_s;
  }
  out_.active = true;
  if (now_s - started_s_ > o_.timeout_s) {
    fail("localization lost: the relocalization sweep did not finish");
    return out_;
  }
  if (out_.phase == RelocalizePhase::kStopping) {
    const bool standing =
        std::abs(state.v) < kStandingSpeed && std::abs(state.omega) < kStandingOmega;
    if (!standing || !clearToTurn(state, now_s)) return out_;  // held (no room: until timeout)
    // Turn towards the side with more room (the front swings there).
    const robot::SonarReading& left = state.sonar.front();
    const robot::SonarReading& right = state.sonar.back();
    turn_sign_ = left.range_m >= right.range_m ? 1.0 : -1.0;
    out_.phase = RelocalizePhase::kTurning;
    out_.request_sweep = true;
    sweeps_before_ = health.sweeps;
    ++sweeps_;
    ++in_a_row_;
    return out_;
  }
  // kTurning: until the filter has answered.
  if (health.sweeps > sweeps_before_) {
    out_.phase = RelocalizePhase::kIdle;
    out_.active = false;
    out_.rejoin = true;
    swept_ = true;
    driven_ = 0.0;
    lost_since_ = unsure_since_ = localized_since_ = -1.0;
    return out_;
  }
  if (!clearToTurn(state, now_s)) return out_;  // something came near: stand (until timeout)
  out_.command = {0.0, turn_sign_ * o_.turn_rate};
  return out_;
}

}  // namespace p3dx::daemon
