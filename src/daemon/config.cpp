#include "p3dx/daemon/config.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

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

void readLimits(Section s, LimitsConfig& c) {
  s.number("v_max", c.v_max, 0.01, 2.2);
  s.number("omega_max", c.omega_max, 0.01, 8.7);
  s.number("accel_max", c.accel_max, 0.01, 10.0);
  s.number("alpha_max", c.alpha_max, 0.01, 50.0);
  s.finish();
}

void readControl(Section s, ControlConfig& c) {
  s.number("rate_hz", c.rate_hz, 1, 100);
  s.number("v_ref", c.v_ref, 0.01, 2.2);
  s.number("b", c.b, 0.0, 1000.0);
  s.number("xi", c.xi, 0.0, 10.0);
  s.choice("law", c.law, {{"linear", LawKind::kLinear}, {"nonlinear", LawKind::kNonlinear}});
  s.flag("use_k1", c.use_k1);
  s.number("max_e_x", c.max_e_x, 0.0, 100.0);
  s.number("max_e_y", c.max_e_y, 0.0, 100.0);
  s.number("max_e_theta", c.max_e_theta, 0.0, geometry::kPi);
  s.number("turn_slowdown_omega", c.turn_slowdown_omega, 0.0, 10.0);
  s.number("turn_min_scale", c.turn_min_scale, 0.0, 1.0);
  s.number("omega_compensation", c.omega_compensation, 0.0, 2.0);
  s.integer("search_window", c.search_window, 1, 100000);
  s.number("goal_tolerance", c.goal_tolerance, 0.01, 5.0);
  s.flag("posture_regulation", c.posture_regulation);
  s.number("no_progress_timeout", c.no_progress_timeout, 0.1, 3600.0);
  readLimits(s.child("limits"), c.limits);
  s.finish();
}

void readPlanner(Section s, planning::MissionOptions& m, map::ConfigSpaceParams& cs) {
  s.choice("algorithm", m.planner,
           {{"quadtree", planning::PlannerKind::kQuadtree},
            {"rrtstar", planning::PlannerKind::kRrtStar},
            {"prm", planning::PlannerKind::kPrm},
            {"bitstar", planning::PlannerKind::kBitStar}});
  s.choice("interp", m.interp,
           {{"pchip", planning::InterpKind::kPchip}, {"spline", planning::InterpKind::kSpline}});
  s.integer("min_cell_px", m.min_cell_px, 1, 1000);
  s.flag("shorten", m.shorten);
  s.number("ompl_time_limit", m.ompl_time_limit, 0.01, 600.0);
  int seed = static_cast<int>(m.ompl_seed);
  s.integer("ompl_seed", seed, 0, 2000000000);
  m.ompl_seed = static_cast<unsigned>(seed);
  s.number("max_omega", m.max_omega, 0.01, 8.7);
  s.number("max_accel", m.max_accel, 0.01, 10.0);
  s.number("dt", m.dt, 0.001, 1.0);
  s.number("margin", cs.margin, 0.0, 2.0);
  s.finish();
}

void readSonar(Section s, SonarConfig& c) {
  s.flag("enabled", c.enabled);
  s.number("level1_mm", c.level1_mm, 100.0, 5000.0);
  s.number("level2_side_mm", c.level2_side_mm, 100.0, 5000.0);
  s.number("level2_front_mm", c.level2_front_mm, 100.0, 5000.0);
  s.number("gain", c.gain, 0.0, 1.0);
  s.finish();
  if (c.level2_side_mm > c.level1_mm || c.level2_front_mm > c.level1_mm) {
    throw ConfigError(s.path() + ": level-2 distances (" + render(YAML::Node(c.level2_side_mm)) +
                      ", " + render(YAML::Node(c.level2_front_mm)) +
                      " mm) must not exceed level1_mm (" + render(YAML::Node(c.level1_mm)) +
                      " mm)");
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
      s.fail("alpha", render(YAML::Node(a)) + " is out of range [0, 10]");
    }
  }
  m.motion = {alpha[0], alpha[1], alpha[2], alpha[3]};
  s.number("update_min_d", m.update_min_d, 0.0, 10.0);
  s.number("update_min_a", m.update_min_a, 0.0, geometry::kPi);
  s.number("sigma_hit", m.field.sigma_hit, 0.001, 5.0);
  s.number("max_dist", m.field.max_dist, 0.01, 20.0);
  s.number("z_hit", m.z_hit, 0.0, 1.0);
  s.number("z_rand", m.z_rand, 0.0, 1.0);
  s.number("max_usable_range", m.max_usable_range, 0.1, 5.0);
  s.integer("cone_rays", m.cone_rays, 1, 51);
  s.integer("beams", m.max_beams, 1, 8);
  s.number("beam_exponent", m.beam_exponent, 0.0, 1.0);
  s.number("resample_threshold", m.resample_threshold, 0.0, 1.0);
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

void readLocalization(Section s, LocalizationConfig& c) {
  s.choice("mode", c.mode,
           {{"odometry", LocalizationMode::kOdometry}, {"mcl", LocalizationMode::kMcl}});
  int seed = static_cast<int>(c.seed);
  s.integer("seed", seed, 0, 2000000000);
  c.seed = static_cast<unsigned>(seed);
  s.flag("threaded", c.threaded);
  readMcl(s.child("mcl"), c.mcl);
  s.finish();
}

void readObstacle(Section s, ObstacleConfig& o) {
  s.number("x", o.x, -kInf, kInf);
  s.number("y", o.y, -kInf, kInf);
  s.number("yaw", o.yaw, -10.0, 10.0);
  s.number("width", o.width, 0.0, 100.0);
  s.number("depth", o.depth, 0.0, 100.0);
  s.number("radius", o.radius, 0.0, 100.0);
  s.finish();
  if (o.radius <= 0.0 && (o.width <= 0.0 || o.depth <= 0.0)) {
    throw ConfigError(s.path() + ": needs radius > 0 (disc) or width and depth > 0 (box)");
  }
}

void readPerson(Section s, PersonConfig& p) {
  const YAML::Node path = s.take("path");
  const std::string key = s.keyPath("path");
  if (!path) throw ConfigError(key + ": missing (a list of [x, y] points)");
  if (!path.IsSequence() || path.size() < 2) {
    throw ConfigError(key + ": " + render(path) + " is not a list of at least 2 [x, y] points");
  }
  for (const auto& pt : path) {
    if (!pt.IsSequence() || pt.size() != 2) {
      throw ConfigError(key + ": " + render(pt) + " is not an [x, y] point");
    }
    try {
      p.path.push_back({pt[0].as<double>(), pt[1].as<double>(), 0.0});
    } catch (const YAML::Exception&) {
      throw ConfigError(key + ": " + render(pt) + " is not an [x, y] point");
    }
  }
  s.number("speed", p.speed, 0.0, 5.0);
  s.number("radius", p.radius, 0.05, 2.0);
  s.number("start_time", p.start_time, 0.0, 1e6);
  s.flag("loop", p.loop);
  s.finish();
}

void readSim(Section s, SimConfig& c) {
  s.flag("realtime", c.realtime);
  int seed = static_cast<int>(c.seed);
  s.integer("seed", seed, 0, 2000000000);
  c.seed = static_cast<unsigned>(seed);
  s.choice("odometry_error", c.odometry_error,
           {{"none", OdometryError::kNone},
            {"nominal", OdometryError::kNominal},
            {"field", OdometryError::kField}});
  s.flag("sonar_noise", c.sonar_noise);
  const YAML::Node obstacles = s.take("obstacles");
  if (obstacles) {
    if (!obstacles.IsSequence()) {
      s.fail("obstacles", render(obstacles) + " is not a list");
    }
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      ObstacleConfig o;
      readObstacle(Section(obstacles[i], s.keyPath("obstacles") + "[" + std::to_string(i) + "]"),
                   o);
      c.obstacles.push_back(o);
    }
  }
  const YAML::Node people = s.take("people");
  if (people) {
    if (!people.IsSequence()) s.fail("people", render(people) + " is not a list");
    for (std::size_t i = 0; i < people.size(); ++i) {
      PersonConfig p;
      readPerson(Section(people[i], s.keyPath("people") + "[" + std::to_string(i) + "]"), p);
      c.people.push_back(p);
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
      s.fail("initial_pose", render(s.take("initial_pose")) + ": theta is out of range [-10, 10] rad");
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
    const int bauds[] = {9600, 19200, 38400, 57600, 115200};
    bool ok = false;
    for (int b : bauds) ok = ok || b == c.serial.baud;
    if (!ok) {
      ser.fail("baud", std::to_string(c.serial.baud) + " is not one of 9600|19200|38400|57600|115200");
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
  readLocalization(s.child("localization"), c.localization);
  readSim(s.child("sim"), c.sim);
  readTelemetry(s.child("telemetry"), c.telemetry);
  s.finish();

  if (c.map.empty()) throw ConfigError("map: missing (the occupancy map, a ROS map YAML)");
  if (c.waypoints.empty() == c.trajectory.empty()) {
    throw ConfigError(c.waypoints.empty()
                          ? "waypoints: missing (give waypoints or trajectory)"
                          : "trajectory: give either waypoints or trajectory, not both");
  }
  c.planner.speed = c.control.v_ref;
  return c;
}

}  // namespace

DaemonConfig defaultConfig() {
  DaemonConfig c;
  c.planner.speed = c.control.v_ref;
  return c;
}

DaemonConfig parseConfig(const std::string& yaml_text, const std::string& base_dir,
                         const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("config: YAML syntax error at line " + std::to_string(e.mark.line + 1) +
                      ": " + e.msg);
  }
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError("config: the top level is not a map of keys");
  for (const auto& o : overrides) applyOverride(root, o);
  return parseTree(root, base_dir);
}

DaemonConfig loadConfig(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw ConfigError("--config: cannot read '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  try {
    return parseConfig(text.str(), dir.string(), overrides);
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  }
}

}  // namespace p3dx::daemon
