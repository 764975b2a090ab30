#include "p3dx/daemon/run_messages.hpp"

#include <cmath>

#include "p3dx/localization/localization_runner.hpp"
#include "p3dx/telemetry/log_file.hpp"

namespace p3dx::daemon {

std::int64_t toUtime(double t_s) {
  return static_cast<std::int64_t>(std::llround(t_s * 1e6));
}

p3dx::state_t makeState(double now_s, const robot::RobotState& state,
                        const geometry::Pose2& odom_world, const geometry::Pose2& pose,
                        const geometry::Pose2* truth,
                        const localization::LocalizationSnapshot* estimate,
                        const control::TrackOutput& out, double speed_scale) {
  p3dx::state_t m{};
  m.utime = toUtime(now_s);
  m.odom_x = odom_world.x;
  m.odom_y = odom_world.y;
  m.odom_theta = odom_world.theta;
  m.pose_x = pose.x;
  m.pose_y = pose.y;
  m.pose_theta = pose.theta;
  m.has_truth = truth != nullptr;
  if (truth != nullptr) {
    m.true_x = truth->x;
    m.true_y = truth->y;
    m.true_theta = truth->theta;
  }
  m.has_estimate = estimate != nullptr;
  if (estimate != nullptr) {
    m.est_std_x = estimate->spread.std_x;
    m.est_std_y = estimate->spread.std_y;
    m.est_std_theta = estimate->spread.std_theta;
    const localization::Health& h = estimate->health;
    m.est_confidence = static_cast<std::int8_t>(h.confidence);
    m.est_radius = estimate->spread.position_radius;
    m.est_cluster_weight = h.cluster_weight;
    m.est_likelihood = h.likelihood;
    m.est_w_slow = h.w_slow;
    m.est_w_fast = h.w_fast;
    m.est_n_eff = h.n_eff_fraction;
    m.est_particles = estimate->spread.particles;
  }
  m.speed_scale = speed_scale;
  m.ref_x = out.ref.x;
  m.ref_y = out.ref.y;
  m.ref_theta = out.ref.theta;
  m.ref_index = static_cast<std::int32_t>(out.ref_index);
  m.ref_s = out.ref.s;
  m.ref_t = out.ref.t;
  m.e_x = out.e_x;
  m.e_y = out.e_y;
  m.e_theta = out.e_theta;
  m.v_ref = out.v_ref;
  m.omega_ref = out.omega_ref;
  m.v_cmd = out.command.v;
  m.omega_cmd = out.command.omega;
  m.v_meas = state.v;
  m.omega_meas = state.omega;
  m.danger_level = static_cast<std::int8_t>(out.danger_level);
  m.sonar_adjust = out.sonar_adjust;
  return m;
}

p3dx::reply_t makeReply(const std::string& robot, const p3dx::command_t& cmd, std::int8_t result,
                        const std::string& reason) {
  p3dx::reply_t m{};
  m.utime = telemetry::wallClockUs();
  m.robot = robot;
  for (int i = 0; i < 8; ++i) m.key_id[i] = cmd.key_id[i];
  m.seq = cmd.seq;
  m.command = cmd.command;
  m.result = result;
  m.reason = reason;
  return m;
}

p3dx::sonar_t makeSonar(double now_s, const robot::RobotState& state,
                        const control::TrackOutput& out) {
  p3dx::sonar_t m{};
  m.utime = toUtime(now_s);
  for (int i = 0; i < robot::kNumFrontSonars; ++i) {
    m.range[i] = state.sonar[i].range_m;
    m.range_utime[i] = state.sonar[i].stamp_s < 0.0 ? -1 : toUtime(state.sonar[i].stamp_s);
    m.angle[i] = robot::kFrontSonarMounts[i].theta;
    m.danger[i] = out.danger[i];
  }
  m.danger_level = static_cast<std::int8_t>(out.danger_level);
  return m;
}

p3dx::status_t makeStatus(double now_s, const StatusFields& fields, const LoopFigures& loop) {
  p3dx::status_t m{};
  m.utime = toUtime(now_s);
  m.mode = fields.mode;
  m.fault = fields.fault;
  m.progress = fields.progress;
  m.period = loop.period_s;
  m.lateness_p50 = loop.lateness_p50_s;
  m.lateness_p99 = loop.lateness_p99_s;
  m.lateness_max = loop.lateness_max_s;
  m.compute_p99 = loop.compute_p99_s;
  m.overruns = static_cast<std::int64_t>(loop.overruns);
  m.telemetry_dropped = static_cast<std::int64_t>(fields.telemetry_dropped);
  m.telemetry_errors = static_cast<std::int64_t>(fields.telemetry_errors);
  m.cycles = static_cast<std::int64_t>(loop.cycles);
  return m;
}

p3dx::plan_t makePlan(const trajectory::Trajectory& reference,
                      const std::vector<Eigen::Vector2d>& waypoints, std::int64_t utime) {
  p3dx::plan_t plan;
  plan.utime = utime;
  plan.n = static_cast<std::int32_t>(reference.size());
  for (const auto& s : reference) {
    plan.t.push_back(s.t);
    plan.x.push_back(s.x);
    plan.y.push_back(s.y);
    plan.theta.push_back(s.theta);
    plan.v.push_back(s.v);
    plan.omega.push_back(s.omega);
    plan.s.push_back(s.s);
  }
  plan.n_waypoints = static_cast<std::int32_t>(waypoints.size());
  for (const auto& w : waypoints) {
    plan.waypoint_x.push_back(w.x());
    plan.waypoint_y.push_back(w.y());
  }
  return plan;
}

}  // namespace p3dx::daemon
