// validate(DriverParams): every key checked in one place, each error naming its key.
#include <stdexcept>
#include <string>

#include "p3dx/arcos/arcos_robot.hpp"
#include "p3dx/arcos/commands.hpp"

namespace p3dx::arcos {

void validate(const DriverParams& p) {
  auto bad = [](const std::string& key, const std::string& value, const std::string& why) {
    throw std::invalid_argument("arcos driver: " + key + " = " + value + ": " + why);
  };
  if (p.link == LinkKind::kSerial) {
    if (p.serial_port.empty()) bad("serial.port", "''", "must name a device");
    if (hostBaudCode(p.serial_baud) < 0) {
      bad("serial.baud", std::to_string(p.serial_baud), "must be one of " + baudRateList(", "));
    }
    if (p.switch_baud != 0 && hostBaudCode(p.switch_baud) < 0) {
      bad("switch_baud", std::to_string(p.switch_baud), "must be 0 or a HOSTBAUD rate");
    }
  } else {
    if (p.tcp_host.empty()) bad("tcp.host", "''", "must name a host");
    if (p.tcp_port <= 0 || p.tcp_port > 65535) {
      bad("tcp.port", std::to_string(p.tcp_port), "must be in 1..65535");
    }
  }
  auto positive = [&](const char* key, double v) {
    if (!(v > 0.0)) bad(key, std::to_string(v), "must be > 0");
  };
  positive("sync_timeout_s", p.sync_timeout_s);
  positive("config_timeout_s", p.config_timeout_s);
  positive("sip_timeout_s", p.sip_timeout_s);
  positive("link_timeout_s", p.link_timeout_s);
  positive("reconnect_delay_s", p.reconnect_delay_s);
  positive("min_send_period_s", p.min_send_period_s);
  positive("command_timeout_s", p.command_timeout_s);
  positive("max_v", p.max_v);
  positive("max_omega", p.max_omega);
  if (p.sync_attempts < 3) bad("sync_attempts", std::to_string(p.sync_attempts), "must be >= 3");
  if (!(p.refresh_period_s > 0.0 && p.refresh_period_s <= 0.5)) {
    bad("refresh_period_s", std::to_string(p.refresh_period_s),
        "must be in (0, 0.5] to keep the robot's 2 s watchdog fed");
  }
  const std::string sequence = robot::sonarSequenceError(p.sonar_sequence);
  if (!sequence.empty()) {
    bad("robot.sonar_sequence", robot::formatSonarSequence(p.sonar_sequence), sequence);
  }
  if (p.link_timeout_s < p.sip_timeout_s) {
    bad("link_timeout_s", std::to_string(p.link_timeout_s), "must be >= sip_timeout_s");
  }
}

}  // namespace p3dx::arcos
