// Unit tests of the configuration loader: defaults, every section's keys, and every kind of
// error naming the key path and the value.
#include "p3dx/daemon/config.hpp"

#include <unistd.h>

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace p3dx::daemon {
namespace {

const std::string kBase = P3DX_SOURCE_DIR;
const std::string kMinimal =
    "map: maps/fifth_floor.yaml\n"
    "waypoints: maps/fifth_floor_mission.txt\n";

DaemonConfig parse(const std::string& extra, const std::vector<std::string>& overrides = {}) {
  return parseConfig(kMinimal + extra, kBase, overrides);
}

// The error message of a config that must be refused.
std::string errorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parseConfig(text, kBase, overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<accepted>";
}

TEST(Config, MinimalConfigGetsDefaultsAndAbsolutePaths) {
  const DaemonConfig c = parse("");
  EXPECT_EQ(c.map, kBase + "/maps/fifth_floor.yaml");
  EXPECT_EQ(c.waypoints, kBase + "/maps/fifth_floor_mission.txt");
  EXPECT_TRUE(c.trajectory.empty());
  EXPECT_FALSE(c.initial_pose.has_value());
  EXPECT_EQ(c.driver, DriverKind::kSim);
  EXPECT_DOUBLE_EQ(c.control.rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(c.control.goal_tolerance, 0.15);
  EXPECT_EQ(c.telemetry.lcm_url, "udpm://239.255.76.67:7667?ttl=0");
  EXPECT_DOUBLE_EQ(c.sonar.params.level1_mm, 450.0);
  EXPECT_DOUBLE_EQ(c.sonar.params.level2_side_mm, 250.0);
  EXPECT_DOUBLE_EQ(c.sonar.params.level2_front_mm, 350.0);
  EXPECT_DOUBLE_EQ(c.planner.speed, c.control.v_ref);
}

TEST(Config, EverySectionIsRead) {
  const DaemonConfig c = parse(
      "initial_pose: [10.5, 9, -1.5708]\n"
      "driver: tcp\n"
      "tcp: {host: localhost, port: 8102}\n"
      "serial: {port: /dev/ttyS1, baud: 38400}\n"
      "control: {rate_hz: 50, v_ref: 0.4, b: 5, xi: 0.9, law: nonlinear, use_k1: true,\n"
      "          limits: {v_max: 0.5, omega_max: 1.0}, goal_tolerance: 0.1}\n"
      "planner: {algorithm: rrtstar, interp: spline, min_cell_px: 8, margin: 0.1}\n"
      "sonar: {level1_mm: 500, gain: 0.001, enabled: false}\n"
      "localization: {mode: mcl, seed: 7, mcl: {particles: 300, alpha: [0.1, 0.2, 0.3, 0.4]}}\n"
      "sim: {realtime: false, seed: 3, odometry_error: field,\n"
      "      obstacles: [{at: [20, 19.5], length: 1.2, width: 0.4}, {at: [3, 4], radius: 0.3}],\n"
      "      people: [{from: [20, 18], to: [20, 21], speed: 1.2}]}\n"
      "telemetry: {enabled: false, lcm_url: 'memq://', queue_size: 16}\n");
  ASSERT_TRUE(c.initial_pose.has_value());
  EXPECT_DOUBLE_EQ(c.initial_pose->theta, -1.5708);
  EXPECT_EQ(c.driver, DriverKind::kTcp);
  EXPECT_EQ(c.tcp.host, "localhost");
  EXPECT_EQ(c.tcp.port, 8102);
  EXPECT_EQ(c.serial.baud, 38400);
  EXPECT_DOUBLE_EQ(c.control.rate_hz, 50.0);
  EXPECT_EQ(c.control.law.form, control::LawForm::kNonlinear);
  EXPECT_TRUE(c.control.law.k1_enabled);
  EXPECT_DOUBLE_EQ(c.control.law.b, 5.0);
  EXPECT_DOUBLE_EQ(c.control.limits.v_max, 0.5);
  EXPECT_DOUBLE_EQ(c.planner.speed, 0.4);
  EXPECT_EQ(c.planner.planner, planning::PlannerKind::kRrtStar);
  EXPECT_EQ(c.planner.interp, mission::InterpKind::kSpline);
  EXPECT_DOUBLE_EQ(c.cspace.margin, 0.1);
  EXPECT_FALSE(c.sonar.enabled);
  EXPECT_EQ(c.localization.mode, LocalizationMode::kMcl);
  EXPECT_EQ(c.localization.mcl.num_particles, 300);
  EXPECT_DOUBLE_EQ(c.localization.mcl.motion.alpha4, 0.4);
  EXPECT_FALSE(c.sim.realtime);
  EXPECT_EQ(c.sim.odometry_error, sim::OdometryErrorKind::kField);
  EXPECT_EQ(c.sim.params.seed, 3u);
  ASSERT_EQ(c.sim.params.boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(c.sim.params.boxes[0].length, 1.2);
  ASSERT_EQ(c.sim.params.discs.size(), 1u);
  EXPECT_DOUBLE_EQ(c.sim.params.discs[0].radius, 0.3);
  ASSERT_EQ(c.sim.params.people.size(), 1u);
  EXPECT_DOUBLE_EQ(c.sim.params.people[0].b.y(), 21.0);
  EXPECT_GT(c.sim.params.odometry.wheelbase_error + c.sim.params.odometry.turn_slip +
                c.sim.params.odometry.left_radius_error,
            0.0);
  EXPECT_FALSE(c.telemetry.enabled);
  EXPECT_EQ(c.telemetry.queue_size, 16);
}

TEST(Config, OverridesApplyBeforeValidation) {
  const DaemonConfig c = parse("control: {rate_hz: 20}\n",
                               {"control.rate_hz=50", "sim.seed=9", "initial_pose=[1, 2, 0.5]",
                                "telemetry.lcm_url=udpm://239.255.76.67:7667?ttl=0"});
  EXPECT_DOUBLE_EQ(c.control.rate_hz, 50.0);
  EXPECT_EQ(c.sim.params.seed, 9u);
  ASSERT_TRUE(c.initial_pose.has_value());
  EXPECT_DOUBLE_EQ(c.initial_pose->y, 2.0);
  EXPECT_EQ(c.telemetry.lcm_url, "udpm://239.255.76.67:7667?ttl=0");
  // The health and recovery keys.
  const DaemonConfig h = parse(
      "localization: {global_start: true, uncertain_speed_scale: 0.7, lost_speed_scale: 0.3,\n"
      "  mcl: {recovery_alpha_slow: 0.002, recovery_alpha_fast: 0.2, recovery_ratio: 0.7,\n"
      "        recovery_candidates: 4, global_particles: 1500, lost_ratio: 0.2, path_confirm: 3}}\n"
      "sim: {kidnap: {at_s: 30, to: [18, 5.5, 0.5]}}\n");
  EXPECT_TRUE(h.localization.global_start);
  EXPECT_DOUBLE_EQ(h.localization.speed_scales.uncertain, 0.7);
  EXPECT_DOUBLE_EQ(h.localization.speed_scales.lost, 0.3);
  EXPECT_DOUBLE_EQ(h.localization.mcl.recovery_alpha_fast, 0.2);
  EXPECT_DOUBLE_EQ(h.localization.mcl.recovery_ratio, 0.7);
  EXPECT_EQ(h.localization.mcl.recovery_candidates, 4);
  EXPECT_EQ(h.localization.mcl.global_particles, 1500);
  EXPECT_DOUBLE_EQ(h.localization.mcl.confidence.lost_ratio, 0.2);
  EXPECT_EQ(h.localization.mcl.path_confirm, 3);
  // The path check is on by default, and leaves out what an unmapped obstacle gives.
  EXPECT_TRUE(parse("").localization.mcl.path_check);
  EXPECT_TRUE(parse("").localization.mcl.path_unmapped);
  EXPECT_FALSE(parse("localization: {mcl: {path_check: false, path_unmapped: off}}\n")
                   .localization.mcl.path_unmapped);
  // Beside the updates by default; 0: inside them.
  EXPECT_DOUBLE_EQ(parse("").localization.mcl.path_check_delay, 0.5);
  EXPECT_DOUBLE_EQ(
      parse("localization: {mcl: {path_check_delay: 0}}\n").localization.mcl.path_check_delay, 0.0);
  EXPECT_DOUBLE_EQ(h.sim.params.kidnap.at_s, 30.0);
  EXPECT_DOUBLE_EQ(h.sim.params.kidnap.to.theta, 0.5);
  EXPECT_LT(parse("").sim.params.kidnap.at_s, 0.0);  // no kidnapping by default
  // An override creates missing sections.
  EXPECT_EQ(parse("", {"localization.mcl.particles=200"}).localization.mcl.num_particles, 200);
}

struct BadCase {
  std::string text;      // appended to the minimal config (or the whole config, see below)
  std::string expected;  // substring of the message
};

TEST(Config, EveryBadKeyOrValueIsNamed) {
  const std::vector<BadCase> cases = {
      {"control: {rate_hz: 500}\n", "control.rate_hz: 500 is out of range [1, 100]"},
      {"control: {timer_slack_ns: 0}\n", "control.timer_slack_ns: 0 is out of range"},
      {"control: {wake_spin_us: 5000}\n", "control.wake_spin_us: 5000 is out of range [0, 2000]"},
      {"control: {lock_memory: maybe}\n", "control.lock_memory: 'maybe' is not a boolean"},
      {"control: {cpu: 4096}\n", "control.cpu: 4096 is out of range [-1, "},
      {"control: {rate_hz: fast}\n", "control.rate_hz: 'fast' is not a number"},
      {"control: {rate_hz: [1, 2]}\n", "control.rate_hz: '[1, 2]' is not a number"},
      {"control: {v_ref: -0.1}\n", "control.v_ref: -0.1 is out of range"},
      {"control: {law: fancy}\n", "control.law: 'fancy' is not one of linear|nonlinear"},
      {"control: {use_k1: maybe}\n", "control.use_k1: 'maybe' is not a boolean"},
      {"control: {search_window: 2.5}\n", "control.search_window: '2.5' is not an integer"},
      {"control: {limits: {v_max: 3}}\n", "control.limits.v_max: 3 is out of range [0.01, 2.2]"},
      {"control: {limits: {vmax: 1}}\n", "control.limits.vmax: unknown key"},
      {"control: {gain: 1}\n", "control.gain: unknown key"},
      {"control: 5\n", "control: 5 is not a map of keys"},
      {"contrl: {rate_hz: 10}\n", "contrl: unknown key"},
      {"driver: usb\n", "driver: 'usb' is not one of sim|serial|tcp"},
      {"serial: {baud: 12345}\n", "serial.baud: 12345 is not one of"},
      {"tcp: {port: 70000}\n", "tcp.port: 70000 is out of range [1, 65535]"},
      {"initial_pose: [1, 2]\n", "initial_pose: [1, 2] is not a list of 3 numbers"},
      {"initial_pose: [1, 2, x]\n", "initial_pose: [1, 2, x] is not a list of 3 numbers"},
      {"planner: {algorithm: dijkstra}\n", "planner.algorithm: 'dijkstra' is not one of"},
      {"planner: {margin: -1}\n", "planner.margin: -1 is out of range"},
      {"sonar: {level1_mm: 50}\n", "sonar.level1_mm: 50 is out of range"},
      {"sonar: {level1_mm: 300}\n", "must not exceed level1_mm"},
      {"control: {xi: 1.5}\n", "control.xi: 1.5 is out of range"},
      {"control: {stop_tolerance: 0.3}\n", "control.stop_tolerance: 0.3 exceeds goal_tolerance"},
      {"control: {posture: {k_alpha: 0.1}}\n", "control.posture.k_alpha: 0.1 must exceed k_rho"},
      {"sim: {initial_pose_offset: [0.3]}\n", "sim.initial_pose_offset: [0.3] is not a list of 3"},
      {"sim: {sonar: {rays: 0}}\n", "sim.sonar.rays: 0 is out of range"},
      {"localization: {mode: gps}\n", "localization.mode: 'gps' is not one of odometry|mcl"},
      {"localization: {mcl: {alpha: [1, 2, 3]}}\n", "localization.mcl.alpha:"},
      {"localization: {mcl: {particles: 5}}\n", "localization.mcl.particles: 5 is out of range"},
      {"sim: {odometry_error: bad}\n",
       "sim.odometry_error: 'bad' is not one of none|nominal|field"},
      {"sim: {obstacles: [{at: [1, 2]}]}\n", "sim.obstacles[0]: needs radius"},
      {"sim: {obstacles: [{at: [1, 2], radius: 0.2, colour: red}]}\n",
       "sim.obstacles[0].colour: unknown key"},
      {"sim: {people: [{from: [1, 2]}]}\n", "sim.people[0].to: missing"},
      {"sim: {people: [{from: [1, 2], to: [3, 4], speed: -1}]}\n",
       "sim.people[0].speed: -1 is out of range"},
      {"sim: {people: [{from: [1, 2], to: [3, 4], behavior: rude}]}\n",
       "sim.people[0].behavior: 'rude' is not one of yielding|blind"},
      {"avoidance: {enabled: sometimes}\n", "avoidance.enabled: 'sometimes' is not a boolean"},
      {"avoidance: {stop_distance: 0}\n", "avoidance.stop_distance: 0 is out of range"},
      {"avoidance: {stop_distance: 1.5, horizon: 1}\n",
       "avoidance.horizon: 1 m must exceed stop_distance (1.5 m)"},
      {"avoidance: {max_bumps: 0}\n", "avoidance.max_bumps: 0 is out of range [1, 100]"},
      {"avoidance: {give_way_offset: 0.1}\n", "avoidance.give_way_offset: 0.1 is out of range"},
      {"avoidance: {beside_speed: -0.1}\n", "avoidance.beside_speed: -0.1 is out of range"},
      {"avoidance: {beside_width: 3}\n", "avoidance.beside_width: 3 is out of range"},
      {"avoidance: {stop_zone: 1}\n", "avoidance.stop_zone: unknown key"},
      {"avoidance: {layer: {resolution: 0.5, size: 3}}\n",
       "avoidance.layer.resolution: 0.5 m is too coarse for size 3 m"},
      {"avoidance: {layer: {fade: 2}}\n", "avoidance.layer.fade: unknown key"},
      {"localization: {mcl: {recovery_alpha_slow: 0.2, recovery_alpha_fast: 0.1}}\n",
       "localization.mcl.recovery_alpha_fast: 0.1 must exceed recovery_alpha_slow (0.2)"},
      {"localization: {mcl: {recovery_alpha_fast: 2}}\n",
       "localization.mcl.recovery_alpha_fast: 2 is out of range [0, 1]"},
      {"localization: {mcl: {path_confirm: 0}}\n",
       "localization.mcl.path_confirm: 0 is out of range [1, 100]"},
      {"localization: {mcl: {path_check_delay: -0.5}}\n",
       "localization.mcl.path_check_delay: -0.5 is out of range [0, 60]"},
      {"localization: {mcl: {path_unmapped: sometimes}}\n",
       "localization.mcl.path_unmapped: 'sometimes' is not a boolean"},
      {"localization: {mcl: {lost_ratio: 0.9}}\n",
       "localization.mcl.lost_ratio: 0.9 is out of range"},
      {"localization: {lost_speed_scale: 0.9}\n",
       "localization.lost_speed_scale: 0.9 is out of range [0, 0.5]"},
      {"localization: {global_start: sometimes}\n",
       "localization.global_start: 'sometimes' is not a boolean"},
      {"initial_pose: [1, 2, 0]\nlocalization: {global_start: true}\n",
       "localization.global_start: true, but initial_pose is set"},
      {"sim: {kidnap: {at_s: 10}}\n", "sim.kidnap: needs at_s"},
      {"sim: {kidnap: {at_s: -1, to: [1, 2, 0]}}\n", "sim.kidnap.at_s: -1 is out of range"},
      {"sim: {kidnap: {at_s: 1, to: [1, 2]}}\n", "sim.kidnap.to: [1, 2] is not a list of 3"},
      {"sim: {kidnap: {at_s: 1, to: [1, 2, 0], when: now}}\n", "sim.kidnap.when: unknown key"},
      {"telemetry: {lcm_url: nowhere}\n", "telemetry.lcm_url: 'nowhere' is not an LCM URL"},
      // Before: accepted (also by --check), and the run failed at start with exit 1.
      {"telemetry: {lcm_url: 'udmp://239.255.76.67:7667'}\n",
       "telemetry.lcm_url: 'udmp://239.255.76.67:7667': LCM has no provider 'udmp' "
       "(udpm|mpudpm|memq|file|tcpq)"},
      {"telemetry: {queue_size: 0}\n", "telemetry.queue_size: 0 is out of range"},
      {"trajectory: maps/fifth_floor.yaml\n", "trajectory: give either waypoints or trajectory"},
  };
  for (const auto& bc : cases) {
    const std::string message = errorOf(kMinimal + bc.text);
    EXPECT_NE(message.find(bc.expected), std::string::npos)
        << "config: " << bc.text << "message: " << message;
  }
}

TEST(Config, AvoidanceIsOnByDefaultAndEveryKeyIsRead) {
  const DaemonConfig d = parse("");
  EXPECT_TRUE(d.avoidance.enabled);
  EXPECT_DOUBLE_EQ(d.avoidance.monitor.stop_distance, 0.25);
  const DaemonConfig c = parse(
      "avoidance:\n"
      "  enabled: false\n"
      "  stop_distance: 0.3\n"
      "  slow_time: 2\n"
      "  v_creep: 0.05\n"
      "  side_margin: 0.08\n"
      "  horizon: 2.5\n"
      "  turn_margin: 0.04\n"
      "  turn_lookahead: 0.6\n"
      "  sonar_max_age: 0.4\n"
      "  wait_timeout: 5\n"
      "  max_replans: 2\n"
      "  backoff_distance: 0.2\n"
      "  backoff_speed: 0.08\n"
      "  max_bumps: 4\n"
      "  bump_radius: 0.6\n"
      "  give_way: false\n"
      "  give_way_after: 5\n"
      "  give_way_wait: 2\n"
      "  give_way_range: 6\n"
      "  give_way_offset: 1.2\n"
      "  beside_speed: 0.1\n"
      "  beside_width: 0.5\n"
      "  beside_ahead: 1.0\n"
      "  layer: {size: 8, resolution: 0.05, fade_time: 3, static_time: 4, clear_range: 2,\n"
      "          map_tolerance: 0.15, max_range: 3.5}\n");
  const AvoidanceConfig& a = c.avoidance;
  EXPECT_FALSE(a.enabled);
  EXPECT_DOUBLE_EQ(a.monitor.stop_distance, 0.3);
  EXPECT_DOUBLE_EQ(a.monitor.slow_time, 2.0);
  EXPECT_DOUBLE_EQ(a.monitor.v_creep, 0.05);
  EXPECT_DOUBLE_EQ(a.monitor.side_margin, 0.08);
  EXPECT_DOUBLE_EQ(a.monitor.horizon, 2.5);
  EXPECT_DOUBLE_EQ(a.monitor.turn_margin, 0.04);
  EXPECT_DOUBLE_EQ(a.monitor.turn_lookahead, 0.6);
  EXPECT_DOUBLE_EQ(a.sonar_max_age, 0.4);
  EXPECT_DOUBLE_EQ(a.wait_timeout, 5.0);
  EXPECT_EQ(a.max_replans, 2);
  EXPECT_DOUBLE_EQ(a.backoff_distance, 0.2);
  EXPECT_DOUBLE_EQ(a.backoff_speed, 0.08);
  EXPECT_EQ(a.max_bumps, 4);
  EXPECT_DOUBLE_EQ(a.bump_radius, 0.6);
  EXPECT_FALSE(a.give_way);
  EXPECT_DOUBLE_EQ(a.give_way_after, 5.0);
  EXPECT_DOUBLE_EQ(a.give_way_wait, 2.0);
  EXPECT_DOUBLE_EQ(a.give_way_range, 6.0);
  EXPECT_DOUBLE_EQ(a.give_way_offset, 1.2);
  EXPECT_DOUBLE_EQ(a.beside_speed, 0.1);
  EXPECT_DOUBLE_EQ(a.beside_width, 0.5);
  EXPECT_DOUBLE_EQ(a.beside_ahead, 1.0);
  EXPECT_DOUBLE_EQ(a.layer.size, 8.0);
  EXPECT_DOUBLE_EQ(a.layer.resolution, 0.05);
  EXPECT_DOUBLE_EQ(a.layer.fade_time, 3.0);
  EXPECT_DOUBLE_EQ(a.layer.static_time, 4.0);
  EXPECT_DOUBLE_EQ(a.layer.clear_range, 2.0);
  EXPECT_DOUBLE_EQ(a.layer.map_tolerance, 0.15);
  EXPECT_DOUBLE_EQ(a.layer.max_range, 3.5);
  EXPECT_FALSE(parse("", {"avoidance.enabled=false"}).avoidance.enabled);
}

TEST(Config, MissingOrUnreadableFilesAreNamed) {
  EXPECT_NE(errorOf("waypoints: maps/fifth_floor_mission.txt\n").find("map: missing"),
            std::string::npos);
  EXPECT_NE(errorOf("map: maps/fifth_floor.yaml\n").find("initial_pose: missing"),
            std::string::npos);
  EXPECT_NE(errorOf("map: maps/nowhere.yaml\nwaypoints: maps/fifth_floor_mission.txt\n")
                .find("map: 'maps/nowhere.yaml' is not a readable file"),
            std::string::npos);
  EXPECT_NE(errorOf("map: [\n").find("YAML syntax error"), std::string::npos);
}

// The loop thread's set-up: defaults, and a CPU only when this machine has it.
TEST(Config, TheLoopThreadKeys) {
  DaemonConfig c = parse("");
  EXPECT_EQ(c.control.timer_slack_ns, 1);
  EXPECT_TRUE(c.control.lock_memory);
  EXPECT_EQ(c.control.cpu, -1);
  EXPECT_EQ(c.control.wake_spin_us, 0);
  c = parse("control: {timer_slack_ns: 50000, wake_spin_us: 300, lock_memory: false, cpu: 0}\n");
  EXPECT_EQ(c.control.timer_slack_ns, 50000);
  EXPECT_EQ(c.control.wake_spin_us, 300);
  EXPECT_FALSE(c.control.lock_memory);
  EXPECT_EQ(c.control.cpu, 0);
  const long cpus = sysconf(_SC_NPROCESSORS_CONF);
  EXPECT_NE(errorOf(kMinimal + "control: {cpu: " + std::to_string(cpus) + "}\n")
                .find("control.cpu: " + std::to_string(cpus) + " is out of range [-1, " +
                      std::to_string(cpus - 1) + "]"),
            std::string::npos);
}

TEST(Config, BadOverridesAreNamed) {
  EXPECT_NE(errorOf(kMinimal, {"control.rate_hz"}).find("expected key.path=value"),
            std::string::npos);
  EXPECT_NE(errorOf(kMinimal, {"control..rate_hz=3"}).find("empty key"), std::string::npos);
  EXPECT_NE(errorOf(kMinimal, {"map.x=3"}).find("map (maps/fifth_floor.yaml) is not a map of keys"),
            std::string::npos);
  EXPECT_NE(errorOf(kMinimal, {"control.rate_hz=0"}).find("control.rate_hz: 0 is out of range"),
            std::string::npos);
  EXPECT_NE(errorOf(kMinimal, {"control.bogus=1"}).find("control.bogus: unknown key"),
            std::string::npos);
}

TEST(Config, TheSonarSequenceIsReadAndABadOneIsRefusedNamingTheKey) {
  EXPECT_EQ(parse("").robot.sonar_sequence, (robot::SonarSequence{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(parse("robot: {sonar_sequence: [1, 6, 1, 6, 3, 4]}\n").robot.sonar_sequence,
            (robot::SonarSequence{1, 6, 1, 6, 3, 4}));
  auto error = [](const std::string& value) {
    return errorOf(kMinimal + "robot: {sonar_sequence: " + value + "}\n");
  };
  EXPECT_NE(error("[]").find("robot.sonar_sequence: [] is empty"), std::string::npos)
      << error("[]");
  EXPECT_NE(error("[0, 8]").find("robot.sonar_sequence: [0, 8] names sonar 8"), std::string::npos)
      << error("[0, 8]");
  EXPECT_NE(error("[-1]").find("names sonar -1"), std::string::npos) << error("[-1]");
  EXPECT_NE(error("[1.5]").find("robot.sonar_sequence: [1.5] is not a list of sonar numbers"),
            std::string::npos)
      << error("[1.5]");
  EXPECT_NE(error("3").find("robot.sonar_sequence: 3 is not a list"), std::string::npos)
      << error("3");
  const std::string seventeen = "[0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3, 4, 5, 6, 7, 0]";
  EXPECT_NE(error(seventeen).find("has 17 firings (at most 16)"), std::string::npos)
      << error(seventeen);
}

TEST(Config, LoadConfigNamesTheFile) {
  try {
    loadConfig("/nonexistent/p3dx.yaml");
    FAIL() << "accepted a missing file";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/p3dx.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace p3dx::daemon
