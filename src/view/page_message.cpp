#include "p3dx/view/page_message.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

namespace p3dx::view {
namespace {

using nlohmann::json;

double finiteNumber(const json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number() || !std::isfinite(it->get<double>())) {
    throw PageMessageError(std::string("'") + key + "' must be a finite number");
  }
  return it->get<double>();
}

}  // namespace

PageMessage parsePageMessage(const std::string& text, const std::vector<std::string>& robots,
                             std::int64_t now_us) {
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) throw PageMessageError("not a JSON object");
  const auto type = j.find("type");
  if (type == j.end() || !type->is_string()) throw PageMessageError("no 'type'");
  PageMessage m;
  if (*type == "replay") {
    m.kind = PageMessage::Kind::kReplay;
    if (const auto p = j.find("play"); p != j.end()) {
      if (!p->is_boolean()) throw PageMessageError("'play' must be true or false");
      m.replay.play = p->get<bool>();
    }
    if (j.contains("speed")) {
      const double s = finiteNumber(j, "speed");
      if (s < 0.1 || s > 100.0) throw PageMessageError("'speed' must be in 0.1 .. 100");
      m.replay.speed = s;
    }
    if (j.contains("seek")) {
      const double t = finiteNumber(j, "seek");
      if (t < 0.0) throw PageMessageError("'seek' must be >= 0");
      m.replay.seek_s = t;
    }
    return m;
  }
  if (*type != "command") throw PageMessageError("unknown type");
  const auto name = j.find("command");
  if (name == j.end() || !name->is_string()) throw PageMessageError("no 'command'");
  p3dx::command_t& c = m.command;
  c.utime = now_us;
  c.seq = now_us;
  c.robot = robots.empty() ? std::string() : robots.front();
  if (const auto r = j.find("robot"); r != j.end() && !r->is_null()) {
    if (!r->is_string()) throw PageMessageError("'robot' must be a robot's name");
    if (std::find(robots.begin(), robots.end(), r->get<std::string>()) == robots.end()) {
      throw PageMessageError("robot '" + r->get<std::string>() + "' is not on this page");
    }
    c.robot = r->get<std::string>();
  }
  if (c.robot.empty()) throw PageMessageError("no robot to command");
  c.reason = "p3view";
  c.n = 0;
  c.std_xy = c.std_theta = 0.0;
  c.sig_len = 0;
  if (*name == "goto") {
    c.command = p3dx::command_t::CMD_GOTO;
    const double x = finiteNumber(j, "x"), y = finiteNumber(j, "y");
    double theta = std::numeric_limits<double>::quiet_NaN();  // any heading
    if (const auto t = j.find("theta"); t != j.end() && !t->is_null()) {
      theta = finiteNumber(j, "theta");
    }
    c.x = {x};
    c.y = {y};
    c.theta = {theta};
    c.n = 1;
  } else if (*name == "pause") {
    c.command = p3dx::command_t::CMD_PAUSE;
  } else if (*name == "resume") {
    c.command = p3dx::command_t::CMD_RESUME;
  } else if (*name == "cancel") {
    c.command = p3dx::command_t::CMD_CANCEL;
  } else if (*name == "stop") {
    c.command = p3dx::command_t::CMD_STOP;
  } else {
    throw PageMessageError("unknown command");
  }
  return m;
}

std::string errorFrame(const std::string& why) {
  return json{{"type", "error"}, {"error", why}}.dump();
}

}  // namespace p3dx::view
