/// p3cmd: sends one p3dx::command_t to a running p3dxd on P3DX_COMMAND.
///
///   p3cmd plan [--url URL]                  publish P3DX_PLAN again (CMD_PUBLISH_PLAN)
///   p3cmd stop [--reason TEXT] [--url URL]  safe stop of the run, as SIGTERM (CMD_STOP)
///
/// Prints the message sent as one JSON line. Exit status: 0 when sent; 1 on a usage error or
/// an LCM URL that cannot be opened or published on.

#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "p3dx/telemetry/log_file.hpp"
#include "p3dx/telemetry/message_json.hpp"
#include "p3dx/telemetry/messages.hpp"

int main(int argc, char** argv) {
  CLI::App app{"p3cmd: send a command to p3dxd on P3DX_COMMAND"};
  std::string command, reason = "p3cmd", url = p3dx::telemetry::kDefaultLcmUrl;
  app.add_option("command", command, "plan | stop")
      ->required()
      ->check(CLI::IsMember({"plan", "stop"}));
  app.add_option("--reason", reason, "free text kept in the run summary on stop");
  app.add_option("--url", url, "LCM URL (the daemon's telemetry.lcm_url)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }

  p3dx::command_t cmd{};
  cmd.utime = p3dx::telemetry::wallClockUs();
  cmd.command = command == "plan" ? p3dx::command_t::CMD_PUBLISH_PLAN : p3dx::command_t::CMD_STOP;
  cmd.reason = reason;
  const std::vector<std::uint8_t> bytes = p3dx::telemetry::encode(cmd);

  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::cerr << "p3cmd: cannot open LCM URL '" << url << "'\n";
    return 1;
  }
  if (bytes.empty() || lcm.publish(p3dx::telemetry::kCommandChannel, bytes.data(),
                                   static_cast<unsigned>(bytes.size())) != 0) {
    std::cerr << "p3cmd: cannot publish on '" << url << "'\n";
    return 1;
  }
  p3dx::telemetry::DecodedMessage m;
  p3dx::telemetry::decodeFields(bytes.data(), bytes.size(), m);
  std::cout << "{\"channel\":\"" << p3dx::telemetry::kCommandChannel << "\",\"type\":\"" << m.type
            << "\",\"msg\":" << p3dx::telemetry::fieldsToJson(m.fields) << "}\n";
  return 0;
}
