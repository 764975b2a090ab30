#include "p3dx/daemon/run_messages.hpp"

#include <cmath>

#include "p3dx/daemon/avoidance_step.hpp"
#include "p3dx/daemon/control_loop.hpp"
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

namespace {

std::int8_t avoidanceMode(const AvoidanceOutput& out) {
  switch (out.mode) {
    case AvoidanceMode::kPlanning:
      return p3dx::avoidance_t::MODE_PLANNING;
    case AvoidanceMode::kBlocked:
      return p3dx::avoidance_t::MODE_BLOCKED;
    case AvoidanceMode::kBumpFault:
      return p3dx::avoidance_t::MODE_BUMP_FAULT;
    case AvoidanceMode::kGivingWay:
      return p3dx::avoidance_t::MODE_GIVING_WAY;
    case AvoidanceMode::kGuard:
    case AvoidanceMode::kNewPlan:
      break;
  }
  switch (out.guard.mode) {
    case avoidance::GuardMode::kWaiting:
      return p3dx::avoidance_t::MODE_WAITING;
    case avoidance::GuardMode::kReplanDue:
      return p3dx::avoidance_t::MODE_REPLAN_DUE;
    case avoidance::GuardMode::kBackingOff:
      return p3dx::avoidance_t::MODE_BACKING_OFF;
    case avoidance::GuardMode::kBumpFault:
      return p3dx::avoidance_t::MODE_BUMP_FAULT;
    case avoidance::GuardMode::kClear:
      break;
  }
  return p3dx::avoidance_t::MODE_CLEAR;
}

std::int8_t zoneOf(control::MonitorState state) {
  switch (state) {
    case control::MonitorState::kSlow:
      return p3dx::avoidance_t::ZONE_SLOW;
    case control::MonitorState::kStop:
      return p3dx::avoidance_t::ZONE_STOP;
    case control::MonitorState::kFree:
      break;
  }
  return p3dx::avoidance_t::ZONE_FREE;
}

std::int8_t detourKind(const AvoidanceStep& step) {
  const AvoidancePlan* d = step.activeDetour();
  if (d == nullptr) return p3dx::avoidance_t::DETOUR_NONE;
  if (d->give_way) return p3dx::avoidance_t::DETOUR_GIVE_WAY;
  return d->aside ? p3dx::avoidance_t::DETOUR_ASIDE : p3dx::avoidance_t::DETOUR_ROUND;
}

}  // namespace

p3dx::avoidance_t makeAvoidance(double now_s, const AvoidanceStep& step) {
  p3dx::avoidance_t m{};
  const AvoidanceOutput& out = step.output();
  const avoidance::AvoidanceParams& params = step.guard().params();
  const geometry::Pose2& pose = step.lastPose();
  m.utime = toUtime(now_s);
  m.mode = avoidanceMode(out);
  m.held_s = step.heldSeconds();
  m.pose_x = pose.x;
  m.pose_y = pose.y;
  m.pose_theta = pose.theta;
  m.footprint_front = params.monitor.footprint.front;
  m.footprint_rear = params.monitor.footprint.rear;
  m.footprint_width = params.monitor.footprint.width;
  m.side_margin = params.monitor.side_margin;
  m.stop_distance = params.monitor.stop_distance;
  m.v_in = step.lastInput().v;
  m.omega_in = step.lastInput().omega;
  m.zone = zoneOf(out.guard.monitor);
  // The monitor reports its horizon (or more) when nothing is in reach.
  m.travel_to_contact =
      out.guard.travel_to_contact < params.monitor.horizon ? out.guard.travel_to_contact : -1.0;
  m.wait_s = step.waitedSeconds();
  m.replans = static_cast<std::int32_t>(step.replans());
  m.detours = static_cast<std::int32_t>(step.detours());
  m.bumps = static_cast<std::int32_t>(step.bumps());

  std::vector<Eigen::Vector2d> points;
  step.guard().recentReturns(pose, points);
  m.n_returns = static_cast<std::int32_t>(points.size());
  for (const Eigen::Vector2d& p : points) {
    m.return_x.push_back(p.x());
    m.return_y.push_back(p.y());
  }

  const avoidance::LocalLayer& layer = step.guard().layer();
  m.cell_size = layer.params().resolution;
  layer.occupiedCells(now_s, points);
  m.n_cells = static_cast<std::int32_t>(points.size());
  for (const Eigen::Vector2d& p : points) {
    m.cell_x.push_back(p.x());
    m.cell_y.push_back(p.y());
    m.cell_static.push_back(layer.fresh(p, now_s) ? 0 : 1);
  }

  m.detour = detourKind(step);
  if (const AvoidancePlan* d = step.activeDetour()) {
    m.n_detour = static_cast<std::int32_t>(d->detour_path.size());
    for (const Eigen::Vector2d& p : d->detour_path) {
      m.detour_x.push_back(p.x());
      m.detour_y.push_back(p.y());
    }
  }
  return m;
}

std::int8_t avoidanceKey(const AvoidanceStep& step) {
  return static_cast<std::int8_t>(avoidanceMode(step.output()) * 3 + detourKind(step));
}

p3dx::particles_t makeParticles(const localization::ParticleCloud& cloud) {
  p3dx::particles_t m;
  m.utime = toUtime(cloud.stamp_s);
  m.total = cloud.total;
  m.n = static_cast<std::int32_t>(cloud.count);
  m.x.resize(cloud.count);
  m.y.resize(cloud.count);
  m.theta.resize(cloud.count);
  m.weight.resize(cloud.count);
  for (std::size_t i = 0; i < cloud.count; ++i) {
    const localization::ParticleSample& p = cloud.samples[i];
    m.x[i] = static_cast<float>(p.x);
    m.y[i] = static_cast<float>(p.y);
    m.theta[i] = static_cast<float>(p.theta);
    m.weight[i] = static_cast<float>(p.weight);
  }
  return m;
}

void offerSimTruth(telemetry::TelemetryWorker& telemetry, const GroundTruth* truth, double now_s,
                   StatusSchedule& schedule) {
  if (truth == nullptr || !schedule.due(now_s, 0)) return;
  p3dx::sim_truth_t m;
  if (truth->simTruth(now_s, m)) telemetry.offer(std::move(m));
  schedule.sent(now_s, 0);
}

}  // namespace p3dx::daemon
