#include "p3dx/telemetry/robot_channels.hpp"

#include <cctype>

namespace p3dx::telemetry {

std::string robotNameError(const std::string& name) {
  if (name.empty() || name.size() > 32) return "a robot name has 1 to 32 characters";
  if (name[0] < 'a' || name[0] > 'z') return "a robot name starts with a lower-case letter";
  for (const char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) {
      return "a robot name has only lower-case letters, digits and '_'";
    }
  }
  return "";
}

std::string robotChannel(const std::string& name, const std::string& kind) {
  std::string channel;
  channel.reserve(name.size() + 1 + kind.size());
  for (const char c : name)
    channel += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  channel += '_';
  channel += kind;
  return channel;
}

Channels robotChannels(const std::string& name) {
  Channels c;
  c.state = robotChannel(name, "STATE");
  c.sonar = robotChannel(name, "SONAR");
  c.plan = robotChannel(name, "PLAN");
  c.status = robotChannel(name, "STATUS");
  c.reply = robotChannel(name, "REPLY");
  c.avoidance = robotChannel(name, "AVOIDANCE");
  c.sim_truth = robotChannel(name, "SIM_TRUTH");
  c.particles = robotChannel(name, "PARTICLES");
  return c;
}

std::string commandChannel(const std::string& name) {
  return robotChannel(name, "COMMAND");
}

}  // namespace p3dx::telemetry
