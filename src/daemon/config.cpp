#include "p3dx/daemon/config.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "p3dx/arcos/commands.hpp"
#include "p3dx/auth/command_auth.hpp"
#include "p3dx/io/files.hpp"
#include "p3dx/io/yaml_document.hpp"
#include "p3dx/robot/p3dx_params.hpp"
#include "p3dx/telemetry/robot_channels.hpp"
#include "yaml_section.hpp"

namespace p3dx::daemon {

using detail::render;
using detail::Section;

namespace {

constexpr double kInf = 1e300;

// Applies one `key.path=value` onto the tree; the value is YAML (a number, a list, a word).
void applyOverride(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + assignment + ": expected key.path=value");
  }
  const std::string path = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  std::vector<std::string> keys;
  std::stringstream ss(path);
  for (std::string k; std::getline(ss, k, '.');) {
    if (k.empty()) throw ConfigError("--set " + assignment + ": empty key in '" + path + "'");
    keys.push_back(k);
  }
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception&) {
    parsed = YAML::Node(value);
  }
  YAML::Node cur = root;
  std::string so_far;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    so_far += (i ? "." : "") + keys[i];
    YAML::Node next = cur[keys[i]];
    if (!next || next.IsNull()) {
      cur[keys[i]] = YAML::Node(YAML::NodeType::Map);
      next = cur[keys[i]];
    } else if (!next.IsMap()) {
      throw ConfigError("--set " + assignment + ": " + so_far + " (" + render(next) +
                        ") is not a map of keys");
    }
    cur.reset(next);  // reset(): plain assignment would overwrite the node's content
  }
  cur[keys.back()] = parsed;
}

std::string resolvePath(Section& s, const std::string& key, const std::string& base_dir) {
  std::string p;
  s.text(key, p);
  if (p.empty()) return p;
  std::filesystem::path fp(p);
  if (fp.is_relative()) fp = std::filesystem::path(base_dir) / fp;
  fp = fp.lexically_normal();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(fp, ec)) {
    s.fail(key, "'" + p + "' is not a readable file (" + fp.string() + ")");
  }
  return fp.string();
}

void readLimits(Section s, control::VelocityLimits& c) {
  s.number("v_max", c.v_max, 0.01, robot::kMaxVelocity);
  s.number("omega_max", c.omega_max, 0.01, robot::kMaxOmega);
  s.number("accel_max", c.accel_max, 0.01, 10.0);
  s.number("alpha_max", c.alpha_max, 0.01, 50.0);
  s.flag("preserve_curvature", c.preserve_curvature);
  s.finish();
}

void readPosture(Section s, control::PostureParams& p) {
  s.number("k_rho", p.k_rho, 0.001, 100.0);
  s.number("k_alpha", p.k_alpha, 0.001, 100.0);
  s.number("k_phi", p.k_phi, 0.0, 100.0);
  s.number("v_max", p.v_max, 0.01, robot::kMaxVelocity);
  s.flag("allow_reverse", p.allow_reverse);
  s.number("position_tolerance", p.position_tolerance, 0.0, 1.0);
  s.number("heading_gain", p.heading_gain, 0.0, 100.0);
  s.finish();
  if (p.k_alpha <= p.k_rho) {
    throw ConfigError(s.keyPath("k_alpha") + ": " + detail::formatNumber(p.k_alpha) +
                      " must exceed k_rho (" + detail::formatNumber(p.k_rho) + ") for stability");
  }
}

void readControl(Section s, ControlConfig& c) {
  s.number("rate_hz", c.rate_hz, 1, 100);
  s.number("v_ref", c.v_ref, 0.01, robot::kMaxVelocity);
  control::TrackingLawParams& law = c.law;
  s.number("b", law.b, 1e-6, 1000.0);
  s.number("xi", law.xi, 1e-6, 0.999999);
  s.choice("law", law.form,
           {{"linear", control::LawForm::kLinear}, {"nonlinear", control::LawForm::kNonlinear}});
  s.flag("use_k1", law.k1_enabled);
  s.number("max_e_x", law.max_e_x, 0.0, 100.0);
  s.number("max_e_y", law.max_e_y, 0.0, 100.0);
  s.number("max_e_theta", law.max_e_theta, 0.0, geometry::kPi);
  s.number("turn_slowdown_omega", law.turn_slowdown_omega, 0.0, 10.0);
  s.number("turn_min_scale", law.turn_min_scale, 0.01, 1.0);
  s.number("omega_compensation", law.omega_compensation, 0.0, 2.0);
  s.number("omega_compensation_min", law.omega_compensation_min, 0.0, 10.0);
  int window = static_cast<int>(c.search.window_samples);
  s.integer("search_window", window, 1, 100000);
  c.search.window_samples = static_cast<std::size_t>(window);
  s.number("search_distance", c.search.window_distance, 0.0, 1000.0);
  s.number("goal_tolerance", c.goal_tolerance, 0.01, 5.0);
  s.number("stop_tolerance", c.stop_tolerance, 0.001, 5.0);
  s.number("settle_time", c.settle_time, 0.0, 600.0);
  s.number("end_decel", c.end_decel, 0.01, 10.0);
  s.number("v_min", c.v_min, 0.0, 1.0);
  s.number("pivot_min_angle", c.pivot_min_angle, 0.0, geometry::kPi);
  s.number("pivot_tolerance", c.pivot_tolerance, 0.001, 1.0);
  s.number("pivot_gain", c.pivot_gain, 0.01, 100.0);
  s.flag("posture_regulation", c.posture_regulation);
  s.number("no_progress_timeout", c.no_progress_timeout, 0.1, 3600.0);
  s.number("link_timeout", c.link_timeout, 0.05, 3600.0);
  s.integer("realtime_priority", c.realtime_priority, 0, 99);
  s.integer("timer_slack_ns", c.timer_slack_ns, 1, 50'000'000);
  s.integer("wake_spin_us", c.wake_spin_us, 0, 2000);
  s.flag("lock_memory", c.lock_memory);
  const long cpus = sysconf(_SC_NPROCESSORS_CONF);
  s.integer("cpu", c.cpu, -1, cpus > 0 ? static_cast<int>(cpus) - 1 : 1023);
  readLimits(s.child("limits"), c.limits);
  readPosture(s.child("posture"), c.posture);
  s.finish();
  if (c.stop_tolerance > c.goal_tolerance) {
    throw ConfigError(s.keyPath("stop_tolerance") + ": " + detail::formatNumber(c.stop_tolerance) +
                      " exceeds goal_tolerance (" + detail::formatNumber(c.goal_tolerance) + ")");
  }
}

void readPlanner(Section s, mission::MissionOptions& m, map::ConfigSpaceParams& cs) {
  s.choice("algorithm", m.planner, planning::plannerNames());
  s.choice("interp", m.interp, mission::interpNames());
  s.integer("min_cell_px", m.min_cell_px, 1, 1000);
  s.flag("shorten", m.shorten);
  s.number("ompl_time_limit", m.ompl_time_limit, 0.01, 600.0);
  int seed = static_cast<int>(m.ompl_seed);
  s.integer("ompl_seed", seed, 0, 2000000000);
  m.ompl_seed = static_cast<unsigned>(seed);
  s.number("max_omega", m.max_omega, 0.01, robot::kMaxOmega);
  s.number("max_accel", m.max_accel, 0.01, 10.0);
  s.number("dt", m.dt, 0.001, 1.0);
  s.number("margin", cs.margin, 0.0, 2.0);
  s.finish();
}

void readSonar(Section s, SonarConfig& c) {
  control::SonarParams& p = c.params;
  s.flag("enabled", c.enabled);
  s.number("level1_mm", p.level1_mm, 100.0, 5000.0);
  s.number("level2_side_mm", p.level2_side_mm, 100.0, 5000.0);
  s.number("level2_front_mm", p.level2_front_mm, 100.0, 5000.0);
  s.number("gain", p.gain, 0.0, 1.0);
  s.number("level1_v_factor", p.level1_v_factor, 0.0, 1.0);
  s.number("level2_v_factor", p.level2_v_factor, 0.0, 1.0);
  s.number("max_age", c.max_age, 0.01, 10.0);
  s.finish();
  if (p.level2_side_mm > p.level1_mm || p.level2_front_mm > p.level1_mm) {
    throw ConfigError(s.path() + ": level-2 distances (" + detail::formatNumber(p.level2_side_mm) +
                      ", " + detail::formatNumber(p.level2_front_mm) +
                      " mm) must not exceed level1_mm (" + detail::formatNumber(p.level1_mm) +
                      " mm)");
  }
}

void readLayer(Section s, avoidance::LocalLayerParams& l) {
  s.number("size", l.size, 2.0, 50.0);
  s.number("resolution", l.resolution, 0.02, 0.5);
  s.number("fade_time", l.fade_time, 0.1, 60.0);
  s.number("static_time", l.static_time, 0.1, 600.0);
  s.number("clear_range", l.clear_range, 0.0, robot::kSonarMaxRange);
  s.number("map_tolerance", l.map_tolerance, 0.0, 1.0);
  s.number("max_range", l.max_range, 0.3, robot::kSonarMaxRange);
  s.finish();
  if (l.resolution * 10.0 > l.size) {
    throw ConfigError(s.keyPath("resolution") + ": " + detail::formatNumber(l.resolution) +
                      " m is too coarse for size " + detail::formatNumber(l.size) +
                      " m (at least 10 cells a side)");
  }
}

void readAvoidance(Section s, AvoidanceConfig& a) {
  control::CollisionMonitorParams& m = a.monitor;
  s.flag("enabled", a.enabled);
  s.number("stop_distance", m.stop_distance, 0.01, 2.0);
  s.number("slow_time", m.slow_time, 0.0, 10.0);
  s.number("v_creep", m.v_creep, 0.001, 0.3);
  s.number("side_margin", m.side_margin, 0.0, 0.5);
  s.number("horizon", m.horizon, 0.5, robot::kSonarMaxRange);
  s.number("turn_margin", m.turn_margin, 0.0, 0.5);
  s.number("turn_lookahead", m.turn_lookahead, 0.0, 5.0);
  s.number("sonar_max_age", a.sonar_max_age, 0.01, 10.0);
  s.number("stop_decel", a.stop_decel, 0.0, robot::kTransAccTop);
  s.number("beside_speed", a.beside_speed, 0.0, robot::kMaxVelocity);
  s.number("beside_width", a.beside_width, 0.0, 2.0);
  s.number("beside_ahead", a.beside_ahead, 0.0, robot::kSonarMaxRange);
  s.number("beside_time", a.beside_time, 0.0, 10.0);
  s.number("detour_after", a.detour_after, 0.0, 600.0);
  s.number("detour_max_extra", a.detour_max_extra, 0.0, 1000.0);
  s.number("wait_timeout", a.wait_timeout, 0.0, 600.0);
  s.integer("max_replans", a.max_replans, 0, 100);
  s.number("replan_memory", a.replan_memory, 0.0, 1e6);
  s.number("backoff_distance", a.backoff_distance, 0.0, 1.0);
  s.number("backoff_speed", a.backoff_speed, 0.01, 0.5);
  s.integer("max_bumps", a.max_bumps, 1, 100);
  s.number("bump_radius", a.bump_radius, 0.01, 10.0);
  s.flag("give_way", a.give_way);
  s.number("give_way_after", a.give_way_after, 0.0, 600.0);
  s.number("give_way_wait", a.give_way_wait, 0.0, 600.0);
  s.number("give_way_range", a.give_way_range, 0.5, 50.0);
  s.number("give_way_offset", a.give_way_offset, 0.3, 5.0);
  readLayer(s.child("layer"), a.layer);
  s.finish();
  if (m.horizon <= m.stop_distance) {
    throw ConfigError(s.keyPath("horizon") + ": " + detail::formatNumber(m.horizon) +
                      " m must exceed stop_distance (" + detail::formatNumber(m.stop_distance) +
                      " m)");
  }
}

void readMcl(Section s, localization::McLParams& m) {
  s.integer("particles", m.num_particles, 10, 100000);
  s.number("init_std_x", m.init_std_x, 0.0, 10.0);
  s.number("init_std_y", m.init_std_y, 0.0, 10.0);
  s.number("init_std_theta", m.init_std_theta, 0.0, geometry::kPi);
  std::vector<double> alpha{m.motion.alpha1, m.motion.alpha2, m.motion.alpha3, m.motion.alpha4};
  s.numbers("alpha", alpha, 4);
  for (double a : alpha) {
    if (a < 0.0 || a > 10.0) {
      s.fail("alpha", detail::formatNumber(a) + " is out of range [0, 10]");
    }
  }
  m.motion = {alpha[0], alpha[1], alpha[2], alpha[3]};
  s.number("update_min_d", m.update_min_d, 0.0, 10.0);
  s.number("update_min_a", m.update_min_a, 0.0, geometry::kPi);
  s.number("sigma_hit", m.field.sigma_hit, 0.001, 5.0);
  s.number("max_dist", m.field.max_dist, 0.01, 20.0);
  s.flag("unknown_reflects", m.field.unknown_reflects);
  s.number("unknown_weight", m.field.unknown_weight, 0.001, 1.0);
  s.number("z_hit", m.z_hit, 0.0, 1.0);
  s.number("z_rand", m.z_rand, 0.0, 1.0);
  s.number("max_usable_range", m.max_usable_range, 0.1, 5.0);
  s.integer("cone_rays", m.cone_rays, 1, 51);
  s.integer("beams", m.max_beams, 1, 8);
  s.number("beam_exponent", m.beam_exponent, 0.0, 1.0);
  s.flag("beam_skip", m.beam_skip);
  s.number("beam_skip_distance", m.beam_skip_distance, 0.01, 5.0);
  s.number("beam_skip_threshold", m.beam_skip_threshold, 0.0, 1.0);
  s.number("beam_skip_error_threshold", m.beam_skip_error_threshold, 0.0, 1.0);
  s.number("resample_threshold", m.resample_threshold, 0.0, 1.0);
  s.number("recovery_alpha_slow", m.recovery_alpha_slow, 0.0, 1.0);
  s.number("recovery_alpha_fast", m.recovery_alpha_fast, 0.0, 1.0);
  s.number("recovery_ratio", m.recovery_ratio, 0.001, 1.0);
  s.number("recovery_weight", m.recovery_weight, 0.001, 1.0);
  s.number("lost_injection", m.lost_injection, 0.0, 1.0);
  s.integer("recovery_candidates", m.recovery_candidates, 1, 100);
  s.number("recovery_local_fraction", m.recovery_local_fraction, 0.0, 1.0);
  s.number("recovery_local_std", m.recovery_local_std, 0.01, 1000.0);
  s.number("recovery_local_std_theta", m.recovery_local_std_theta, 0.001, 10.0);
  s.number("recovery_clearance", m.recovery_clearance, 0.0, 0.99 * m.field.max_dist);
  s.integer("global_particles", m.global_particles, 10, 100000);
  s.number("cluster_radius", m.cluster_radius, 0.05, 100.0);
  s.number("cluster_switch", m.cluster_switch, 1.0, 1000.0);
  localization::ConfidenceParams& c = m.confidence;
  s.number("uncertain_radius", c.uncertain_radius, 0.01, 100.0);
  s.number("uncertain_weight", c.uncertain_weight, 0.0, 1.0);
  s.number("lost_weight", c.lost_weight, 0.0, c.uncertain_weight);
  s.number("uncertain_ratio", c.uncertain_ratio, 0.0, 1.0);
  s.number("lost_ratio", c.lost_ratio, 0.0, c.uncertain_ratio);
  const bool no_recovery = m.recovery_alpha_slow == 0.0 && m.recovery_alpha_fast == 0.0;
  if (!no_recovery &&
      !(m.recovery_alpha_slow > 0.0 && m.recovery_alpha_fast > m.recovery_alpha_slow)) {
    s.fail("recovery_alpha_fast",
           detail::formatNumber(m.recovery_alpha_fast) + " must exceed recovery_alpha_slow (" +
               detail::formatNumber(m.recovery_alpha_slow) + ") > 0, or both 0 (no recovery)");
  }
  s.number("sweep_turn", m.sweep_turn, 0.1, 4.0 * geometry::kPi);
  s.number("sweep_radius", m.sweep_radius, -1.0, 10000.0);
  s.number("sweep_step", m.sweep_step, 0.01, 2.0);
  s.number("sweep_heading_step", m.sweep_heading_step, 0.005, geometry::kPi / 2.0);
  s.number("sweep_sigma", m.sweep_sigma, 0.01, 2.0);
  s.integer("sweep_readings", m.sweep_readings, 1, 1024);
  s.integer("sweep_refine", m.sweep_refine, 1, 1000);
  s.integer("sweep_modes", m.sweep_modes, 1, 100);
  s.number("sweep_min_weight", m.sweep_min_weight, 1e-12, 1.0);
  s.flag("path_check", m.path_check);
  s.flag("path_unmapped", m.path_unmapped);
  s.number("path_window", m.path_window, 0.5, 50.0);
  s.number("path_min_window", m.path_min_window, 0.0, 50.0);
  s.number("path_check_every", m.path_check_every, 0.05, 100.0);
  s.number("path_search_every", m.path_search_every, 0.05, 100.0);
  s.number("path_drop", m.path_drop, 0.0, 1e6);
  s.integer("path_drop_checks", m.path_drop_checks, 1, 100);
  s.number("path_radius", m.path_radius, -1.0, 10000.0);
  s.integer("path_readings", m.path_readings, 2, 1024);
  s.integer("path_refine", m.path_refine, 1, 1000);
  s.number("path_margin", m.path_margin, 0.0, 1e6);
  s.integer("path_confirm", m.path_confirm, 1, 100);
  s.number("path_clearance", m.path_clearance, 0.0, 0.99);
  s.number("path_check_delay", m.path_check_delay, 0.0, 60.0);
  s.flag("kld", m.kld);
  s.integer("min_particles", m.min_particles, 10, 100000);
  s.integer("max_particles", m.max_particles, 10, 100000);
  s.finish();
  try {
    localization::validate(m);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(s.path() + ": " + e.what());
  }
}

void readRelocalize(Section s, RelocalizeOptions& r) {
  s.flag("enabled", r.enabled);
  s.number("lost_after", r.lost_after_s, 0.0, 3600.0);
  s.number("uncertain_after", r.uncertain_after_s, 0.0, 3600.0);
  s.number("turn_rate", r.turn_rate, 0.01, 2.0);
  s.number("clearance", r.clearance, 0.0, 5.0);
  s.number("timeout", r.timeout_s, 1.0, 3600.0);
  s.integer("max_sweeps", r.max_sweeps, 1, 1000);
  s.number("localized_for", r.localized_for_s, 0.0, 3600.0);
  s.number("drive_between", r.drive_between, 0.0, 1000.0);
  s.finish();
}

void readLocalization(Section s, LocalizationConfig& c) {
  s.choice("mode", c.mode,
           {{"odometry", LocalizationMode::kOdometry}, {"mcl", LocalizationMode::kMcl}});
  int seed = static_cast<int>(c.seed);
  s.integer("seed", seed, 0, 2000000000);
  c.seed = static_cast<unsigned>(seed);
  s.flag("threaded", c.threaded);
  s.flag("global_start", c.global_start);
  s.number("cloud_period", c.cloud_period_s, 0.0, 60.0);
  s.number("uncertain_speed_scale", c.speed_scales.uncertain, 0.0, 1.0);
  s.number("lost_speed_scale", c.speed_scales.lost, 0.0, c.speed_scales.uncertain);
  readMcl(s.child("mcl"), c.mcl);
  readRelocalize(s.child("relocalize"), c.relocalize);
  s.finish();
}

Eigen::Vector2d readPoint(Section& s, const std::string& key, bool required) {
  std::vector<double> p;
  if (required && !s.has(key)) s.fail(key, "missing (an [x, y] point, m)");
  s.numbers(key, p, 2);
  return p.empty() ? Eigen::Vector2d::Zero() : Eigen::Vector2d(p[0], p[1]);
}

void readObstacle(Section s, sim::SimParams& c) {
  const Eigen::Vector2d at = readPoint(s, "at", true);
  if (s.has("radius")) {
    sim::DiscObstacle d;
    d.center = at;
    s.number("radius", d.radius, 0.01, 100.0);
    s.finish();
    c.discs.push_back(d);
    return;
  }
  sim::BoxObstacle b;
  b.pose = {at.x(), at.y(), 0.0};
  s.number("yaw", b.pose.theta, -10.0, 10.0);
  if (!s.has("length") || !s.has("width")) {
    throw ConfigError(s.path() + ": needs radius (a disc) or length and width (a box), m");
  }
  s.number("length", b.length, 0.01, 100.0);
  s.number("width", b.width, 0.01, 100.0);
  s.finish();
  c.boxes.push_back(b);
}

void readPerson(Section s, sim::Person& p) {
  p.a = readPoint(s, "from", true);
  p.b = readPoint(s, "to", true);
  s.number("speed", p.speed, 0.0, 5.0);
  s.number("radius", p.radius, 0.05, 2.0);
  s.number("start_delay", p.start_delay, 0.0, 1e6);
  s.flag("back_and_forth", p.back_and_forth);
  s.choice("behavior", p.behavior,
           {{"yielding", sim::PersonBehavior::kYielding}, {"blind", sim::PersonBehavior::kBlind}});
  s.number("duration", p.duration, 0.0, 1e6);
  s.finish();
}

void readSimSonar(Section s, sim::SonarParams& p) {
  s.number("half_angle", p.half_angle, 0.0, 1.5);
  s.integer("rays", p.rays, 1, 101);
  s.number("noise_sigma", p.noise_sigma, 0.0, 1.0);
  s.number("noise_relative", p.noise_relative, 0.0, 1.0);
  s.number("max_incidence", p.max_incidence, 0.0, geometry::kPi / 2.0);
  s.number("dropout", p.dropout, 0.0, 1.0);
  s.finish();
}

void readSim(Section s, SimConfig& c) {
  sim::SimParams& p = c.params;
  s.flag("realtime", c.realtime);
  int seed = static_cast<int>(p.seed);
  s.integer("seed", seed, 0, 2000000000);
  p.seed = static_cast<std::uint64_t>(seed);
  s.choice("odometry_error", c.odometry_error,
           {{"none", sim::OdometryErrorKind::kNone},
            {"nominal", sim::OdometryErrorKind::kNominal},
            {"field", sim::OdometryErrorKind::kField}});
  p.odometry = sim::odometryErrorPreset(c.odometry_error);
  if (s.has("initial_pose_offset")) {
    std::vector<double> o;
    s.numbers("initial_pose_offset", o, 3);
    c.initial_pose_offset = {o[0], o[1], o[2]};
  } else {
    s.take("initial_pose_offset");
  }
  readSimSonar(s.child("sonar"), p.sonar);
  if (s.has("kidnap")) {
    Section k = s.child("kidnap");
    if (!k.has("at_s") || !k.has("to")) {
      throw ConfigError(k.path() + ": needs at_s (s after start) and to ([x, y, theta])");
    }
    k.number("at_s", p.kidnap.at_s, 0.0, 1e6);
    std::vector<double> to;
    k.numbers("to", to, 3);
    p.kidnap.to = {to[0], to[1], to[2]};
    k.finish();
  } else {
    s.take("kidnap");
  }
  const YAML::Node obstacles = s.take("obstacles");
  if (obstacles) {
    if (!obstacles.IsSequence()) s.fail("obstacles", render(obstacles) + " is not a list");
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      readObstacle(Section(obstacles[i], s.keyPath("obstacles") + "[" + std::to_string(i) + "]"),
                   p);
    }
  }
  const YAML::Node people = s.take("people");
  if (people) {
    if (!people.IsSequence()) s.fail("people", render(people) + " is not a list");
    for (std::size_t i = 0; i < people.size(); ++i) {
      sim::Person person;
      readPerson(Section(people[i], s.keyPath("people") + "[" + std::to_string(i) + "]"), person);
      p.people.push_back(person);
    }
  }
  s.finish();
}

void readTelemetry(Section s, TelemetryConfig& c) {
  s.flag("enabled", c.enabled);
  s.text("lcm_url", c.lcm_url);
  s.integer("queue_size", c.queue_size, 1, 1000000);
  s.finish();
  const auto colon = c.lcm_url.find("://");
  if (colon == std::string::npos || colon == 0) {
    throw ConfigError(s.keyPath("lcm_url") + ": '" + c.lcm_url +
                      "' is not an LCM URL (provider://address)");
  }
  // The providers of Debian 12's liblcm1 (1.3.1): an unknown one fails only when the run starts.
  const std::string provider = c.lcm_url.substr(0, colon);
  const char* const kProviders[] = {"udpm", "mpudpm", "memq", "file", "tcpq"};
  if (std::find(std::begin(kProviders), std::end(kProviders), provider) == std::end(kProviders)) {
    throw ConfigError(s.keyPath("lcm_url") + ": '" + c.lcm_url + "': LCM has no provider '" +
                      provider + "' (udpm|mpudpm|memq|file|tcpq)");
  }
}

void readSonarSequence(Section& s, robot::SonarSequence& out) {
  const std::string key = "sonar_sequence";
  if (!s.has(key)) return;
  const YAML::Node n = s.take(key);
  robot::SonarSequence sequence;
  if (!n.IsSequence() || n.size() > 0) {  // numbers() refuses what is not a list of numbers
    std::vector<double> v;
    s.numbers(key, v, 0);
    for (const double x : v) {
      if (x != std::floor(x)) s.fail(key, render(n) + " is not a list of sonar numbers (0..7)");
      sequence.push_back(static_cast<int>(std::clamp(x, -1e6, 1e6)));
    }
  }
  const std::string why = robot::sonarSequenceError(sequence);
  if (!why.empty()) s.fail(key, render(n) + " " + why);
  out = sequence;
}

void readRobot(Section s, RobotConfig& c) {
  s.text("name", c.name);
  readSonarSequence(s, c.sonar_sequence);
  s.finish();
  const std::string why = telemetry::robotNameError(c.name);
  if (!why.empty()) s.fail("name", "'" + c.name + "': " + why);
}

void readCommands(Section s, const std::string& base_dir, CommandsConfig& c) {
  const YAML::Node keys = s.take("keys");
  if (keys && !keys.IsNull()) {
    if (!keys.IsSequence()) s.fail("keys", render(keys) + " is not a list of public key files");
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const std::string key = s.keyPath("keys") + "[" + std::to_string(i) + "]";
      if (!keys[i].IsScalar()) throw ConfigError(key + ": " + render(keys[i]) + " is not a path");
      std::filesystem::path fp(keys[i].Scalar());
      if (fp.is_relative()) fp = std::filesystem::path(base_dir) / fp;
      fp = fp.lexically_normal();
      try {
        c.keys.push_back(auth::readPublicKey(fp.string()));
      } catch (const auth::AuthError& e) {
        throw ConfigError(key + ": " + e.what());
      }
      c.key_files.push_back(fp.string());
    }
  }
  s.flag("unsigned_stop", c.unsigned_stop);
  s.number("max_clock_skew", c.max_clock_skew_s, 0.1, 3600.0);
  s.finish();
}

void readService(Section s, const std::string& base_dir, ServiceConfig& c) {
  s.text("summary_log", c.summary_log);
  if (!c.summary_log.empty()) {
    std::filesystem::path fp(c.summary_log);
    if (fp.is_relative()) fp = std::filesystem::path(base_dir) / fp;
    c.summary_log = fp.lexically_normal().string();
  }
  s.number("progress_period", c.progress_period_s, 0.0, 3600.0);
  s.finish();
}

DaemonConfig parseTree(const YAML::Node& root, const std::string& base_dir) {
  DaemonConfig c = defaultConfig();
  Section s(root, "");
  c.map = resolvePath(s, "map", base_dir);
  c.waypoints = resolvePath(s, "waypoints", base_dir);
  c.trajectory = resolvePath(s, "trajectory", base_dir);
  if (s.has("initial_pose")) {
    std::vector<double> p;
    s.numbers("initial_pose", p, 3);
    if (p[2] < -10.0 || p[2] > 10.0) {
      s.fail("initial_pose",
             render(s.take("initial_pose")) + ": theta is out of range [-10, 10] rad");
    }
    c.initial_pose = geometry::Pose2{p[0], p[1], p[2]};
  } else {
    s.take("initial_pose");
  }
  s.choice("driver", c.driver,
           {{"sim", DriverKind::kSim}, {"serial", DriverKind::kSerial}, {"tcp", DriverKind::kTcp}});
  {
    Section ser = s.child("serial");
    ser.text("port", c.serial.port);
    ser.integer("baud", c.serial.baud, 1200, 115200);
    ser.finish();
    if (arcos::hostBaudCode(c.serial.baud) < 0) {
      ser.fail("baud",
               std::to_string(c.serial.baud) + " is not one of " + arcos::baudRateList("|"));
    }
  }
  {
    Section tcp = s.child("tcp");
    tcp.text("host", c.tcp.host);
    tcp.integer("port", c.tcp.port, 1, 65535);
    tcp.finish();
  }
  readControl(s.child("control"), c.control);
  readPlanner(s.child("planner"), c.planner, c.cspace);
  readSonar(s.child("sonar"), c.sonar);
  readAvoidance(s.child("avoidance"), c.avoidance);
  readLocalization(s.child("localization"), c.localization);
  readSim(s.child("sim"), c.sim);
  readTelemetry(s.child("telemetry"), c.telemetry);
  readRobot(s.child("robot"), c.robot);
  readCommands(s.child("commands"), base_dir, c.commands);
  readService(s.child("service"), base_dir, c.service);
  s.finish();

  if (c.map.empty()) throw ConfigError("map: missing (the occupancy map, a ROS map YAML)");
  if (!c.waypoints.empty() && !c.trajectory.empty()) {
    throw ConfigError("trajectory: give either waypoints or trajectory, not both");
  }
  // Without a mission the daemon serves goals (docs/service.md) and must know where it starts.
  if (!c.hasMission() && !c.initial_pose) {
    throw ConfigError(
        "initial_pose: missing (a daemon without waypoints or trajectory waits for goals and "
        "needs the robot's start pose)");
  }
  if (c.localization.global_start && c.initial_pose) {
    throw ConfigError(
        "localization.global_start: true, but initial_pose is set (global localization is for "
        "an unknown start; remove one)");
  }
  c.planner.speed = c.control.v_ref;
  return c;
}

}  // namespace

DaemonConfig defaultConfig() {
  DaemonConfig c;
  if (c.localization.global_start && c.initial_pose) {
    throw ConfigError(
        "localization.global_start: true, but initial_pose is set (global localization is for "
        "an unknown start; remove one)");
  }
  c.planner.speed = c.control.v_ref;
  return c;
}

DaemonConfig parseConfig(const std::string& yaml_text, const std::string& base_dir,
                         const std::vector<std::string>& overrides) {
  if (yaml_text.size() > kMaxConfigBytes) {
    throw ConfigError("config: larger than the limit of " + std::to_string(kMaxConfigBytes) +
                      " bytes");
  }
  YAML::Node root;
  try {
    root = io::loadOneYamlDocument(yaml_text);
  } catch (const io::YamlDocumentError& e) {
    throw ConfigError(std::string("config: ") + e.what());
  }
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError("config: the top level is not a map of keys");
  for (const auto& o : overrides) applyOverride(root, o);
  return parseTree(root, base_dir);
}

DaemonConfig loadConfig(const std::string& path, const std::vector<std::string>& overrides) {
  std::string text;
  try {
    text = io::readFile(path, kMaxConfigBytes);
  } catch (const io::FileError& e) {
    throw ConfigError(std::string("--config: ") + e.what());
  }
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  try {
    return parseConfig(text, dir.string(), overrides);
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  }
}

}  // namespace p3dx::daemon
