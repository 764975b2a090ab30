#include "p3dx/telemetry/message_json.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "p3dx/telemetry/messages.hpp"

namespace p3dx::telemetry {

namespace {

/// Collects fields in order.
class Fields {
 public:
  explicit Fields(std::vector<DecodedField>& out) : out_(out) {}
  void num(const char* name, double v) { out_.push_back({name, jsonNumber(v)}); }
  void integer(const char* name, std::int64_t v) { out_.push_back({name, std::to_string(v)}); }
  void boolean(const char* name, bool v) { out_.push_back({name, v ? "true" : "false"}); }
  void str(const char* name, const std::string& v) { out_.push_back({name, jsonString(v)}); }
  template <class T>
  void numArray(const char* name, const T* v, std::size_t n) {
    std::string s = "[";
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0) s += ',';
      s += jsonNumber(static_cast<double>(v[i]));
    }
    s += ']';
    out_.push_back({name, std::move(s)});
  }
  template <class T>
  void intArray(const char* name, const T* v, std::size_t n) {
    std::string s = "[";
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0) s += ',';
      s += std::to_string(static_cast<std::int64_t>(v[i]));
    }
    s += ']';
    out_.push_back({name, std::move(s)});
  }
  void vec(const char* name, const std::vector<double>& v) { numArray(name, v.data(), v.size()); }
  void vec(const char* name, const std::vector<float>& v) { numArray(name, v.data(), v.size()); }

 private:
  std::vector<DecodedField>& out_;
};

void fieldsOf(const p3dx::state_t& m, Fields& f) {
  f.integer("utime", m.utime);
  f.num("odom_x", m.odom_x);
  f.num("odom_y", m.odom_y);
  f.num("odom_theta", m.odom_theta);
  f.num("pose_x", m.pose_x);
  f.num("pose_y", m.pose_y);
  f.num("pose_theta", m.pose_theta);
  f.boolean("has_truth", m.has_truth);
  f.num("true_x", m.true_x);
  f.num("true_y", m.true_y);
  f.num("true_theta", m.true_theta);
  f.boolean("has_estimate", m.has_estimate);
  f.num("est_std_x", m.est_std_x);
  f.num("est_std_y", m.est_std_y);
  f.num("est_std_theta", m.est_std_theta);
  f.integer("est_confidence", m.est_confidence);
  f.num("est_radius", m.est_radius);
  f.num("est_cluster_weight", m.est_cluster_weight);
  f.num("est_likelihood", m.est_likelihood);
  f.num("est_w_slow", m.est_w_slow);
  f.num("est_w_fast", m.est_w_fast);
  f.num("est_n_eff", m.est_n_eff);
  f.integer("est_particles", m.est_particles);
  f.num("speed_scale", m.speed_scale);
  f.num("ref_x", m.ref_x);
  f.num("ref_y", m.ref_y);
  f.num("ref_theta", m.ref_theta);
  f.integer("ref_index", m.ref_index);
  f.num("ref_s", m.ref_s);
  f.num("ref_t", m.ref_t);
  f.num("e_x", m.e_x);
  f.num("e_y", m.e_y);
  f.num("e_theta", m.e_theta);
  f.num("v_ref", m.v_ref);
  f.num("omega_ref", m.omega_ref);
  f.num("v_cmd", m.v_cmd);
  f.num("omega_cmd", m.omega_cmd);
  f.num("v_meas", m.v_meas);
  f.num("omega_meas", m.omega_meas);
  f.integer("danger_level", m.danger_level);
  f.num("sonar_adjust", m.sonar_adjust);
}

void fieldsOf(const p3dx::sonar_t& m, Fields& f) {
  f.integer("utime", m.utime);
  f.numArray("range", m.range, 8);
  f.intArray("range_utime", m.range_utime, 8);
  f.numArray("angle", m.angle, 8);
  f.intArray("danger", m.danger, 8);
  f.integer("danger_level", m.danger_level);
}

void fieldsOf(const p3dx::plan_t& m, Fields& f) {
  f.integer("utime", m.utime);
  f.integer("n", m.n);
  f.vec("t", m.t);
  f.vec("x", m.x);
  f.vec("y", m.y);
  f.vec("theta", m.theta);
  f.vec("v", m.v);
  f.vec("omega", m.omega);
  f.vec("s", m.s);
  f.integer("n_waypoints", m.n_waypoints);
  f.vec("waypoint_x", m.waypoint_x);
  f.vec("waypoint_y", m.waypoint_y);
}

void fieldsOf(const p3dx::status_t& m, Fields& f) {
  f.integer("utime", m.utime);
  f.integer("mode", m.mode);
  f.str("mode_name", modeName(m.mode));  // derived, for readers
  f.str("fault", m.fault);
  f.str("last_rejection", m.last_rejection);
  f.num("progress", m.progress);
  f.num("period", m.period);
  f.num("lateness_p50", m.lateness_p50);
  f.num("lateness_p99", m.lateness_p99);
  f.num("lateness_max", m.lateness_max);
  f.num("compute_p99", m.compute_p99);
  f.integer("overruns", m.overruns);
  f.integer("telemetry_dropped", m.telemetry_dropped);
  f.integer("telemetry_errors", m.telemetry_errors);
  f.integer("cycles", m.cycles);
  f.integer("mission_id", m.mission_id);
  f.integer("commands_accepted", m.commands_accepted);
  f.integer("commands_rejected", m.commands_rejected);
}

void fieldsOf(const p3dx::command_t& m, Fields& f) {
  f.integer("utime", m.utime);
  f.str("robot", m.robot);
  f.integer("command", m.command);
  f.str("reason", m.reason);
  f.integer("seq", m.seq);
  f.integer("n", m.n);
  f.vec("x", m.x);
  f.vec("y", m.y);
  f.vec("theta", m.theta);
  f.num("std_xy", m.std_xy);
  f.num("std_theta", m.std_theta);
  f.intArray("key_id", m.key_id, 8);
  f.integer("sig_len", m.sig_len);
}

void fieldsOf(const p3dx::reply_t& m, Fields& f) {
  f.integer("utime", m.utime);
  f.str("robot", m.robot);
  f.intArray("key_id", m.key_id, 8);
  f.integer("seq", m.seq);
  f.integer("command", m.command);
  f.integer("result", m.result);
  f.str("reason", m.reason);
}

void fieldsOf(const p3dx::avoidance_t& m, Fields& f) {
  f.integer("utime", m.utime);
  f.integer("mode", m.mode);
  f.num("held_s", m.held_s);
  f.num("pose_x", m.pose_x);
  f.num("pose_y", m.pose_y);
  f.num("pose_theta", m.pose_theta);
  f.num("footprint_front", m.footprint_front);
  f.num("footprint_rear", m.footprint_rear);
  f.num("footprint_width", m.footprint_width);
  f.num("side_margin", m.side_margin);
  f.num("stop_distance", m.stop_distance);
  f.num("v_in", m.v_in);
  f.num("omega_in", m.omega_in);
  f.integer("zone", m.zone);
  f.num("travel_to_contact", m.travel_to_contact);
  f.num("wait_s", m.wait_s);
  f.integer("replans", m.replans);
  f.integer("detours", m.detours);
  f.integer("bumps", m.bumps);
  f.integer("n_returns", m.n_returns);
  f.vec("return_x", m.return_x);
  f.vec("return_y", m.return_y);
  f.num("cell_size", m.cell_size);
  f.integer("n_cells", m.n_cells);
  f.vec("cell_x", m.cell_x);
  f.vec("cell_y", m.cell_y);
  f.intArray("cell_static", m.cell_static.data(), m.cell_static.size());
  f.integer("detour", m.detour);
  f.integer("n_detour", m.n_detour);
  f.vec("detour_x", m.detour_x);
  f.vec("detour_y", m.detour_y);
}

void fieldsOf(const p3dx::sim_truth_t& m, Fields& f) {
  f.integer("utime", m.utime);
  f.integer("n_people", m.n_people);
  f.vec("person_x", m.person_x);
  f.vec("person_y", m.person_y);
  f.vec("person_radius", m.person_radius);
  f.integer("n_boxes", m.n_boxes);
  f.vec("box_x", m.box_x);
  f.vec("box_y", m.box_y);
  f.vec("box_yaw", m.box_yaw);
  f.vec("box_length", m.box_length);
  f.vec("box_width", m.box_width);
  f.integer("n_discs", m.n_discs);
  f.vec("disc_x", m.disc_x);
  f.vec("disc_y", m.disc_y);
  f.vec("disc_radius", m.disc_radius);
}

void fieldsOf(const p3dx::particles_t& m, Fields& f) {
  f.integer("utime", m.utime);
  f.integer("total", m.total);
  f.integer("n", m.n);
  f.vec("x", m.x);
  f.vec("y", m.y);
  f.vec("theta", m.theta);
  f.vec("weight", m.weight);
}

template <class Msg>
bool decodeAs(const void* data, std::size_t size, DecodedMessage& out) {
  Msg msg{};
  if (!decode(data, size, msg)) return false;
  out.type = Msg::getTypeName();
  out.type.insert(0, "p3dx.");
  out.fields.clear();
  Fields f(out.fields);
  fieldsOf(msg, f);
  return true;
}

}  // namespace

const char* p3dxTypeName(const void* data, std::size_t size) noexcept {
  const std::int64_t fp = fingerprintOf(data, size);
  if (size < 8) return nullptr;
  if (fp == p3dx::state_t::getHash()) return "p3dx.state_t";
  if (fp == p3dx::sonar_t::getHash()) return "p3dx.sonar_t";
  if (fp == p3dx::plan_t::getHash()) return "p3dx.plan_t";
  if (fp == p3dx::status_t::getHash()) return "p3dx.status_t";
  if (fp == p3dx::command_t::getHash()) return "p3dx.command_t";
  if (fp == p3dx::reply_t::getHash()) return "p3dx.reply_t";
  if (fp == p3dx::avoidance_t::getHash()) return "p3dx.avoidance_t";
  if (fp == p3dx::sim_truth_t::getHash()) return "p3dx.sim_truth_t";
  if (fp == p3dx::particles_t::getHash()) return "p3dx.particles_t";
  return nullptr;
}

bool decodeFields(const void* data, std::size_t size, DecodedMessage& out) {
  const std::int64_t fp = fingerprintOf(data, size);
  if (size < 8) return false;
  if (fp == p3dx::state_t::getHash()) return decodeAs<p3dx::state_t>(data, size, out);
  if (fp == p3dx::sonar_t::getHash()) return decodeAs<p3dx::sonar_t>(data, size, out);
  if (fp == p3dx::plan_t::getHash()) return decodeAs<p3dx::plan_t>(data, size, out);
  if (fp == p3dx::status_t::getHash()) return decodeAs<p3dx::status_t>(data, size, out);
  if (fp == p3dx::command_t::getHash()) return decodeAs<p3dx::command_t>(data, size, out);
  if (fp == p3dx::reply_t::getHash()) return decodeAs<p3dx::reply_t>(data, size, out);
  if (fp == p3dx::avoidance_t::getHash()) return decodeAs<p3dx::avoidance_t>(data, size, out);
  if (fp == p3dx::sim_truth_t::getHash()) return decodeAs<p3dx::sim_truth_t>(data, size, out);
  if (fp == p3dx::particles_t::getHash()) return decodeAs<p3dx::particles_t>(data, size, out);
  return false;
}

std::string fieldsToJson(const std::vector<DecodedField>& fields) {
  std::string s = "{";
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) s += ',';
    s += jsonString(fields[i].name);
    s += ':';
    s += fields[i].json;
  }
  s += '}';
  return s;
}

std::string jsonString(const std::string& text) {
  std::string s = "\"";
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '"':
        s += "\\\"";
        break;
      case '\\':
        s += "\\\\";
        break;
      case '\n':
        s += "\\n";
        break;
      case '\r':
        s += "\\r";
        break;
      case '\t':
        s += "\\t";
        break;
      default:
        if (u < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", u);
          s += buf;
        } else {
          s += c;
        }
    }
  }
  s += '"';
  return s;
}

std::string jsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  char buf[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof(buf), "%.*g", precision, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

std::string messageJsonLine(const std::string& channel, std::int64_t t_us, const void* data,
                            std::size_t size) {
  std::string line = "{\"channel\":" + jsonString(channel) +
                     ",\"timestamp_us\":" + std::to_string(t_us) + ",\"type\":";
  DecodedMessage decoded;
  if (decodeFields(data, size, decoded)) {
    line += jsonString(decoded.type) + ",\"msg\":" + fieldsToJson(decoded.fields);
  } else if (const char* type = p3dxTypeName(data, size)) {
    line += jsonString(type) + ",\"error\":\"does not decode\",\"size\":" + std::to_string(size);
  } else {
    char fp[24];
    std::snprintf(fp, sizeof(fp), "0x%016llx",
                  static_cast<unsigned long long>(fingerprintOf(data, size)));
    line += "null,\"fingerprint\":\"" + std::string(fp) + "\",\"size\":" + std::to_string(size);
  }
  line += '}';
  return line;
}

std::string printable(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\\') {
      out += "\\\\";
    } else if (c >= 0x20 && c < 0x7f) {
      out.push_back(ch);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

}  // namespace p3dx::telemetry
