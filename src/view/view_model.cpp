#include "p3dx/view/view_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "p3dx/telemetry/robot_channels.hpp"

namespace p3dx::view {
namespace {

using nlohmann::json;

// The kinds of a robot's channels the page draws.
constexpr const char* kKinds = "STATE|SONAR|PLAN|STATUS|REPLY|AVOIDANCE|SIM_TRUTH|PARTICLES";

// Millimetres and milliradians are all the page can show; rounding keeps frames short
// (nlohmann prints the shortest decimal that round-trips).
double r3(double v) {
  return std::isfinite(v) ? std::round(v * 1000.0) / 1000.0 : 0.0;
}

json pose(double x, double y, double theta) {
  return json::array({r3(x), r3(y), r3(theta)});
}

std::int64_t intervalUs(double hz, const char* what) {
  if (!(hz > 0.0) || !std::isfinite(hz)) {
    throw std::invalid_argument(std::string("view: ") + what + " must be positive");
  }
  return static_cast<std::int64_t>(1e6 / hz);
}

json planJson(const std::string& robot, const p3dx::plan_t& p) {
  json x = json::array(), y = json::array(), wx = json::array(), wy = json::array();
  for (int i = 0; i < p.n; ++i) {
    x.push_back(r3(p.x[i]));
    y.push_back(r3(p.y[i]));
  }
  for (int i = 0; i < p.n_waypoints; ++i) {
    wx.push_back(r3(p.waypoint_x[i]));
    wy.push_back(r3(p.waypoint_y[i]));
  }
  return {{"type", "plan"}, {"robot", robot}, {"x", x}, {"y", y}, {"wx", wx}, {"wy", wy}};
}

json statusJson(const std::string& robot, const p3dx::status_t& s) {
  return {{"type", "status"},
          {"robot", robot},
          {"mode", telemetry::modeName(s.mode)},
          {"fault", s.fault},
          {"last_rejection", s.last_rejection},
          {"progress", r3(s.progress)},
          {"period", s.period},
          {"lateness_p99", s.lateness_p99},
          {"lateness_max", s.lateness_max},
          {"compute_p99", s.compute_p99},
          {"overruns", s.overruns},
          {"telemetry_dropped", s.telemetry_dropped},
          {"telemetry_errors", s.telemetry_errors},
          {"cycles", s.cycles},
          {"mission_id", s.mission_id},
          {"commands_accepted", s.commands_accepted},
          {"commands_rejected", s.commands_rejected}};
}

json replyJson(const std::string& robot, const p3dx::reply_t& r) {
  return {{"type", "reply"},      {"robot", robot},
          {"command", r.command}, {"name", p3dx::telemetry::commandName(r.command)},
          {"seq", r.seq},         {"result", p3dx::telemetry::replyResultName(r.result)},
          {"reason", r.reason}};
}

// The avoidance step's codes as the page names them (lcmtypes/avoidance_t.lcm).
const char* avoidanceModeName(std::int8_t mode) {
  static const char* const kNames[] = {"clear",    "waiting", "replan due", "backing off",
                                       "planning", "blocked", "bump fault", "giving way"};
  constexpr int kCount = static_cast<int>(sizeof kNames / sizeof kNames[0]);
  return mode >= 0 && mode < kCount ? kNames[mode] : "unknown";
}

// Columns of equal length as one flat array, row after row: [x0, y0, x1, y1, ...] (the
// shortest column bounds the rows).
template <class T>
json columnsJson(std::initializer_list<const std::vector<T>*> columns) {
  json a = json::array();
  std::size_t n = SIZE_MAX;
  for (const auto* c : columns) n = std::min(n, c->size());
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto* c : columns) a.push_back(r3((*c)[i]));
  }
  return a;
}

json xyJson(const std::vector<double>& x, const std::vector<double>& y) {
  return columnsJson({&x, &y});
}

json avoidanceJson(const std::string& robot, const p3dx::avoidance_t& a) {
  static const char* const kZones[] = {"free", "slow", "stop"};
  static const char* const kDetours[] = {"none", "round", "aside", "give way"};
  constexpr int kDetourCount = static_cast<int>(sizeof kDetours / sizeof kDetours[0]);
  json statics = json::array();
  for (std::int8_t c : a.cell_static) statics.push_back(c != 0 ? 1 : 0);
  return {{"type", "avoidance"},
          {"robot", robot},
          {"mode", avoidanceModeName(a.mode)},
          {"held_s", r3(a.held_s)},
          {"pose", pose(a.pose_x, a.pose_y, a.pose_theta)},
          {"footprint", {r3(a.footprint_front), r3(a.footprint_rear), r3(a.footprint_width)}},
          {"side_margin", r3(a.side_margin)},
          {"stop_distance", r3(a.stop_distance)},
          {"v_in", r3(a.v_in)},
          {"omega_in", r3(a.omega_in)},
          {"zone", a.zone >= 0 && a.zone < 3 ? kZones[a.zone] : "unknown"},
          {"travel_to_contact", r3(a.travel_to_contact)},
          {"wait_s", r3(a.wait_s)},
          {"replans", a.replans},
          {"detours", a.detours},
          {"bumps", a.bumps},
          {"returns", xyJson(a.return_x, a.return_y)},
          {"cell_size", r3(a.cell_size)},
          {"cells", xyJson(a.cell_x, a.cell_y)},
          {"static", statics},
          {"detour", a.detour >= 0 && a.detour < kDetourCount ? kDetours[a.detour] : "unknown"},
          {"detour_xy", xyJson(a.detour_x, a.detour_y)}};
}

// SIMULATION TRUTH: people [x, y, radius, ...], boxes [x, y, yaw, length, width, ...], discs
// [x, y, radius, ...] (flat: a few numbers each, many times a second).
json simJson(const std::string& robot, const p3dx::sim_truth_t& m) {
  return {{"type", "sim"},
          {"robot", robot},
          {"people", columnsJson({&m.person_x, &m.person_y, &m.person_radius})},
          {"boxes", columnsJson({&m.box_x, &m.box_y, &m.box_yaw, &m.box_length, &m.box_width})},
          {"discs", columnsJson({&m.disc_x, &m.disc_y, &m.disc_radius})}};
}

// The particle filter's thinned belief: [x, y, theta, ...] (flat), and the set's size.
json particlesJson(const std::string& robot, const p3dx::particles_t& m) {
  const json a = columnsJson({&m.x, &m.y, &m.theta});
  return {{"type", "particles"}, {"robot", robot}, {"total", m.total}, {"poses", a}};
}

template <class Msg>
bool decodeInto(const void* data, std::size_t size, std::optional<Msg>& slot) {
  Msg m{};
  if (!telemetry::decode(data, size, m)) return false;
  slot = std::move(m);
  return true;
}

}  // namespace

ViewModel::ViewModel(const std::string& robot, ViewModelOptions options)
    : options_(options),
      robot_(robot),
      state_throttle_(intervalUs(options.max_state_hz, "max_state_hz")),
      status_throttle_(intervalUs(options.max_status_hz, "max_status_hz")),
      plan_throttle_(intervalUs(options.max_plan_hz, "max_plan_hz")),
      reply_throttle_(intervalUs(options.max_status_hz, "max_status_hz")),
      avoidance_throttle_(intervalUs(options.max_avoidance_hz, "max_avoidance_hz")),
      sim_throttle_(intervalUs(options.max_sim_hz, "max_sim_hz")),
      particles_throttle_(intervalUs(options.max_particles_hz, "max_particles_hz")) {
  if (const std::string why = telemetry::robotNameError(robot); !why.empty()) {
    throw std::invalid_argument("view: robot '" + robot + "': " + why);
  }
  prefix_ = telemetry::robotChannel(robot, "");
  reset();
}

std::string ViewModel::channelRegex() const {
  return prefix_ + "(" + kKinds + ")";
}

void ViewModel::reset() {
  std::lock_guard<std::mutex> lock(mutex_);
  state_.reset();
  sonar_.reset();
  plan_.reset();
  status_.reset();
  reply_.reset();
  avoidance_.reset();
  sim_.reset();
  particles_.reset();
  state_new_ = plan_new_ = status_new_ = reply_new_ = avoidance_new_ = sim_new_ = false;
  particles_new_ = false;
  has_first_utime_ = false;
  for (Trace* t : {&odom_, &pose_, &truth_}) {
    t->xy.clear();
    t->spacing = options_.trace_spacing;
  }
}

void ViewModel::addPoint(Trace& trace, double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) return;
  const std::size_t n = trace.xy.size();
  if (n >= 2) {
    const double dx = x - trace.xy[n - 2], dy = y - trace.xy[n - 1];
    if (dx * dx + dy * dy < trace.spacing * trace.spacing) return;
  }
  if (n / 2 >= options_.max_trace_points) {
    // Halve the trace: it keeps its whole extent at half the detail, in bounded memory.
    std::size_t w = 0;
    for (std::size_t i = 0; i + 1 < n; i += 4) {
      trace.xy[w++] = trace.xy[i];
      trace.xy[w++] = trace.xy[i + 1];
    }
    trace.xy.resize(w);
    trace.spacing *= 2.0;
  }
  trace.xy.push_back(static_cast<float>(x));
  trace.xy.push_back(static_cast<float>(y));
}

bool ViewModel::ingest(const std::string& channel, const void* data, std::size_t size) {
  if (channel.compare(0, prefix_.size(), prefix_) != 0) return false;
  const std::string kind = channel.substr(prefix_.size());
  std::lock_guard<std::mutex> lock(mutex_);
  bool ok = false;
  if (kind == "STATE") {
    ok = decodeInto(data, size, state_);
    if (ok) {
      state_new_ = true;
      // A daemon's loop clock starts anywhere (steady time in real time); a clock that runs
      // back is a restarted daemon.
      if (!has_first_utime_ || state_->utime < first_utime_) first_utime_ = state_->utime;
      has_first_utime_ = true;
      addPoint(odom_, state_->odom_x, state_->odom_y);
      addPoint(pose_, state_->pose_x, state_->pose_y);
      if (state_->has_truth) addPoint(truth_, state_->true_x, state_->true_y);
    }
  } else if (kind == "SONAR") {
    ok = decodeInto(data, size, sonar_);
    state_new_ = state_new_ || ok;
  } else if (kind == "PLAN") {
    ok = decodeInto(data, size, plan_);
    plan_new_ = plan_new_ || ok;
  } else if (kind == "STATUS") {
    ok = decodeInto(data, size, status_);
    status_new_ = status_new_ || ok;
  } else if (kind == "REPLY") {
    ok = decodeInto(data, size, reply_);
    reply_new_ = reply_new_ || ok;
  } else if (kind == "AVOIDANCE") {
    ok = decodeInto(data, size, avoidance_);
    avoidance_new_ = avoidance_new_ || ok;
  } else if (kind == "SIM_TRUTH") {
    ok = decodeInto(data, size, sim_);
    sim_new_ = sim_new_ || ok;
  } else if (kind == "PARTICLES") {
    ok = decodeInto(data, size, particles_);
    particles_new_ = particles_new_ || ok;
  } else {
    return false;
  }
  if (!ok) ++bad_messages_;
  return true;
}

std::string ViewModel::stateJson() const {
  json j = {{"type", "state"}, {"robot", robot_}};
  if (state_) {
    const p3dx::state_t& s = *state_;
    j["t"] = static_cast<double>(s.utime) * 1e-6;
    j["elapsed"] = r3(static_cast<double>(s.utime - first_utime_) * 1e-6);
    j["pose"] = pose(s.pose_x, s.pose_y, s.pose_theta);
    j["odom"] = pose(s.odom_x, s.odom_y, s.odom_theta);
    j["ref"] = pose(s.ref_x, s.ref_y, s.ref_theta);
    j["truth"] = s.has_truth ? pose(s.true_x, s.true_y, s.true_theta) : json(nullptr);
    j["std"] = s.has_estimate ? pose(s.est_std_x, s.est_std_y, s.est_std_theta) : json(nullptr);
    j["v"] = r3(s.v_meas);
    j["omega"] = r3(s.omega_meas);
    j["v_cmd"] = r3(s.v_cmd);
    j["omega_cmd"] = r3(s.omega_cmd);
    j["e_y"] = r3(s.e_y);
    j["danger"] = s.danger_level;
  }
  if (sonar_) {
    json range = json::array(), angle = json::array(), danger = json::array();
    for (int i = 0; i < 8; ++i) {
      range.push_back(r3(sonar_->range[i]));
      angle.push_back(r3(sonar_->angle[i]));
      danger.push_back(sonar_->danger[i]);
    }
    j["sonar"] = {{"range", range}, {"angle", angle}, {"danger", danger}};
  }
  return j.dump();
}

std::string ViewModel::traceJson() const {
  auto pts = [](const Trace& t) {
    json a = json::array();
    for (float v : t.xy) a.push_back(r3(v));
    return a;
  };
  return json{{"type", "trace"},
              {"robot", robot_},
              {"odom", pts(odom_)},
              {"pose", pts(pose_)},
              {"truth", pts(truth_)}}
      .dump();
}

std::vector<std::string> ViewModel::due(std::int64_t now_us) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  if (plan_new_ && plan_ && plan_throttle_.allow(now_us)) {
    out.push_back(planJson(robot_, *plan_).dump());
    plan_new_ = false;
  }
  if (status_new_ && status_ && status_throttle_.allow(now_us)) {
    out.push_back(statusJson(robot_, *status_).dump());
    status_new_ = false;
  }
  if (reply_new_ && reply_ && reply_throttle_.allow(now_us)) {
    out.push_back(replyJson(robot_, *reply_).dump());
    reply_new_ = false;
  }
  if (avoidance_new_ && avoidance_ && avoidance_throttle_.allow(now_us)) {
    out.push_back(avoidanceJson(robot_, *avoidance_).dump());
    avoidance_new_ = false;
  }
  if (sim_new_ && sim_ && sim_throttle_.allow(now_us)) {
    out.push_back(simJson(robot_, *sim_).dump());
    sim_new_ = false;
  }
  if (particles_new_ && particles_ && particles_throttle_.allow(now_us)) {
    out.push_back(particlesJson(robot_, *particles_).dump());
    particles_new_ = false;
  }
  if (state_new_ && state_throttle_.allow(now_us)) {
    out.push_back(stateJson());
    state_new_ = false;
  }
  return out;
}

std::string helloFrame(const ViewHello& hello) {
  json h = {{"type", "hello"},
            {"robots", hello.robots},
            {"commands", hello.commands},
            {"replay", hello.replay}};
  if (hello.map) {
    const MapInfo& m = *hello.map;
    h["map"] = {{"url", "map.png"},
                {"width", m.width},
                {"height", m.height},
                {"resolution", m.resolution},
                {"origin", {m.origin_x, m.origin_y}}};
  } else {
    h["map"] = nullptr;
  }
  return h.dump();
}

std::vector<std::string> ViewModel::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  if (plan_) out.push_back(planJson(robot_, *plan_).dump());
  if (status_) out.push_back(statusJson(robot_, *status_).dump());
  if (avoidance_) out.push_back(avoidanceJson(robot_, *avoidance_).dump());
  if (sim_) out.push_back(simJson(robot_, *sim_).dump());
  if (particles_) out.push_back(particlesJson(robot_, *particles_).dump());
  out.push_back(traceJson());
  if (state_ || sonar_) out.push_back(stateJson());
  return out;
}

std::int64_t ViewModel::badMessages() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bad_messages_;
}

}  // namespace p3dx::view
