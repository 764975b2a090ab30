/// p3view: the robot on its map, live in a browser, or a recorded run replayed (docs/view.md).
///
///   p3view [--url URL] [--robot NAME[,NAME...]] [--map MAP.yaml] [--listen 127.0.0.1:8080]
///          [--key FILE] [--token SECRET] [--log FILE] [--duration S]
///
/// Serves one page (share/p3view/index.html) and streams each robot's state, sonar, plan and
/// status to it over a WebSocket, at most 20 frames a second per robot and kind. With --key the
/// page can send goals and pause / resume / cancel / stop, signed as p3cmd signs them; without, it
/// is view-only. Listening on a non-loopback address needs --token. Exit: 0 on SIGINT / SIGTERM or
/// after --duration; 1 when a file, the URL or the address cannot be used; 2 a usage error.

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "common/cli.hpp"
#include "p3dx/auth/command_auth.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/telemetry/lcm_subscriber.hpp"
#include "p3dx/telemetry/log_file.hpp"
#include "p3dx/telemetry/messages.hpp"
#include "p3dx/telemetry/robot_channels.hpp"
#include "p3dx/view/log_replay.hpp"
#include "p3dx/view/map_image.hpp"
#include "p3dx/view/page_message.hpp"
#include "p3dx/view/view_fleet.hpp"
#include "p3dx/view/view_model.hpp"
#include "p3dx/view/view_server.hpp"

namespace {

constexpr int kExitFailure = 1;

int fail(const std::string& what) {
  std::cerr << "p3view: " << what << "\n";
  return kExitFailure;
}

std::int64_t steadyUs() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// The page: --share DIR, else share/p3view beside the installed binary's prefix, else the
// source tree's copy (running from a build tree).
std::string findPage(const std::string& share_dir) {
  std::vector<std::string> dirs;
  if (!share_dir.empty()) {
    dirs.push_back(share_dir);
  } else {
    char exe[4096];
    const ssize_t n = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
    if (n > 0) {
      std::string bin(exe, static_cast<std::size_t>(n));
      bin = bin.substr(0, bin.rfind('/'));
      dirs.push_back(bin + "/../share/p3view");
    }
    dirs.push_back(P3VIEW_SOURCE_SHARE);
  }
  for (const std::string& d : dirs) {
    std::ifstream in(d + "/index.html", std::ios::binary);
    if (in) {
      std::ostringstream s;
      s << in.rdbuf();
      return s.str();
    }
  }
  throw std::runtime_error("index.html not found in " + dirs.front() +
                           (dirs.size() > 1 ? " nor " + dirs.back() : ""));
}

std::string robotList(const std::vector<std::string>& robots) {
  std::string out;
  for (const std::string& r : robots) out += (out.empty() ? "" : ", ") + r;
  return out;
}

// SIGINT / SIGTERM are blocked in every thread (the mask is inherited by the threads started
// after it) and polled by the main loop: no handler and no global are needed.
class SignalMask {
 public:
  SignalMask() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set_, nullptr);
  }
  bool pending() const {
    const timespec zero{0, 0};
    return sigtimedwait(&set_, nullptr, &zero) > 0;
  }

 private:
  sigset_t set_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"p3view: the robot on its map, live in a browser (or a log replayed)"};
  std::vector<std::string> robots{p3dx::telemetry::kDefaultRobotName};
  std::string url = p3dx::telemetry::kDefaultLcmUrl, map_path, listen = "127.0.0.1:8080", key_path,
              token, log_path, share_dir;
  double duration_s = 0.0;
  app.add_option("--url", url, "LCM URL (the daemon's telemetry.lcm_url)")->capture_default_str();
  app.add_option("--robot", robots, "the daemons' robot.name (several: a,b or repeated)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--map", map_path, "occupancy map drawn under the robot (ROS YAML or image)");
  app.add_option("--listen", listen, "HOST:PORT to serve on (port 0: any free one)")
      ->capture_default_str();
  app.add_option("--key", key_path, "secret key that signs the page's commands (p3cmd keygen)");
  app.add_option("--token", token, "secret every request must carry (?token= or Bearer)");
  app.add_option("--log", log_path, "replay this LCM log instead of listening live");
  app.add_option("--share", share_dir, "folder holding index.html (default: found beside)");
  app.add_option("--duration", duration_s, "exit after S seconds (0: run until a signal)")
      ->check(CLI::NonNegativeNumber);
  p3dx::apps::addVersion(app, "p3view");
  if (const int rc = p3dx::apps::parseCommandLine(app, "p3view", argc, argv); rc >= 0) return rc;

  for (std::size_t i = 0; i < robots.size(); ++i) {
    std::string why = p3dx::telemetry::robotNameError(robots[i]);
    if (why.empty() && std::find(robots.begin(), robots.begin() + static_cast<std::ptrdiff_t>(i),
                                 robots[i]) != robots.begin() + static_cast<std::ptrdiff_t>(i)) {
      why = "given twice";
    }
    if (!why.empty()) {
      std::cerr << "p3view: --robot '" << robots[i] << "': " << why << "\n";
      return p3dx::apps::kExitUsage;
    }
  }
  p3dx::view::ViewServerOptions server_options;
  try {
    p3dx::view::parseListen(listen, server_options.address, server_options.port);
  } catch (const std::invalid_argument& e) {
    std::cerr << "p3view: --listen: " << e.what() << "\n";
    return p3dx::apps::kExitUsage;
  }
  if (!p3dx::view::isLoopbackAddress(server_options.address) && token.empty()) {
    std::cerr << "p3view: --listen " << listen << " is reachable from other hosts: give --token\n";
    return p3dx::apps::kExitUsage;
  }
  if (!log_path.empty() && !key_path.empty()) {
    std::cerr << "p3view: --key: a replay has no robot to command\n";
    return p3dx::apps::kExitUsage;
  }
  server_options.token = token;

  p3dx::view::ViewHello hello;
  hello.robots = robots;
  hello.replay = !log_path.empty();
  std::optional<p3dx::auth::SecretKey> key;
  try {
    server_options.index_html = findPage(share_dir);
    if (!map_path.empty()) {
      const p3dx::map::OccupancyGrid grid = p3dx::map::loadMap(map_path);
      server_options.map_png = p3dx::view::mapPng(grid);
      hello.map = p3dx::view::mapInfo(grid);
    }
    if (!key_path.empty()) key = p3dx::auth::readSecretKey(key_path);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  hello.commands = key.has_value();

  const SignalMask signals;  // before any thread starts
  p3dx::view::ViewFleet fleet(robots);
  std::unique_ptr<p3dx::view::LogReplay> replay;
  std::unique_ptr<lcm::LCM> lcm;
  if (!log_path.empty()) {
    try {
      replay = std::make_unique<p3dx::view::LogReplay>(log_path, fleet);
    } catch (const std::exception& e) {
      return fail(e.what());
    }
    if (!replay->warning().empty()) std::cerr << "p3view: " << replay->warning() << "\n";
  } else {
    lcm = std::make_unique<lcm::LCM>(url);
    if (!lcm->good()) return fail("cannot open LCM URL '" + url + "'");
  }

  std::int64_t last_seq = 0;  // only the server's thread sends
  auto snapshot = [&] {
    std::vector<std::string> frames = fleet.snapshot(hello);
    if (replay) frames.push_back(replay->positionFrame());
    return frames;
  };
  auto on_message = [&](const std::string& text, bool allowed) -> std::vector<std::string> {
    try {
      p3dx::view::PageMessage m =
          p3dx::view::parsePageMessage(text, robots, p3dx::telemetry::wallClockUs());
      if (m.kind == p3dx::view::PageMessage::Kind::kReplay) {
        if (!replay) return {p3dx::view::errorFrame("live view: nothing to replay")};
        replay->control(m.replay);
        return {};
      }
      if (replay) return {p3dx::view::errorFrame("replay: no robot to command")};
      if (!key || !allowed) {
        return {p3dx::view::errorFrame("view-only: p3view was started without --key")};
      }
      p3dx::command_t& cmd = m.command;
      cmd.seq = std::max(cmd.seq, last_seq + 1);  // strictly increasing, even within a us
      last_seq = cmd.seq;
      p3dx::auth::sign(cmd, *key);
      const std::vector<std::uint8_t> bytes = p3dx::telemetry::encode(cmd);
      const std::string command_channel = p3dx::telemetry::commandChannel(cmd.robot);
      if (bytes.empty() ||
          lcm->publish(command_channel, bytes.data(), static_cast<unsigned>(bytes.size())) != 0) {
        return {p3dx::view::errorFrame("cannot publish on " + command_channel)};
      }
      // Robot and command names are [a-z0-9_]: nothing to escape.
      return {"{\"type\":\"sent\",\"robot\":\"" + cmd.robot +
              "\",\"command\":" + std::to_string(cmd.command) + ",\"name\":\"" +
              p3dx::telemetry::commandName(cmd.command) + "\",\"seq\":" + std::to_string(cmd.seq) +
              "}"};
    } catch (const p3dx::view::PageMessageError& e) {
      return {p3dx::view::errorFrame(e.what())};
    } catch (const p3dx::auth::AuthError& e) {
      return {p3dx::view::errorFrame(e.what())};
    }
  };

  std::unique_ptr<p3dx::view::ViewServer> server;
  try {
    server = std::make_unique<p3dx::view::ViewServer>(server_options, snapshot, on_message);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  std::cout << "p3view: http://" << listen.substr(0, listen.rfind(':')) << ":" << server->port()
            << "/" << (token.empty() ? "" : "?token=...") << " robot"
            << (robots.size() > 1 ? "s " : " ") << robotList(robots) << ", "
            << (replay ? "replay of " + log_path : "live on " + url) << ", "
            << (key ? "commands signed by key " +
                          p3dx::auth::keyIdHex(p3dx::auth::keyIdOf(p3dx::auth::publicKeyOf(*key)))
                    : std::string("view-only"))
            << std::endl;

  std::unique_ptr<p3dx::telemetry::LcmSubscription> subscription;
  if (lcm) {
    subscription = std::make_unique<p3dx::telemetry::LcmSubscription>(
        *lcm, fleet.channelRegex(),
        [&fleet](const std::string& channel, const void* data, std::size_t size, std::int64_t) {
          fleet.ingest(channel, data, size);
        });
  }
  p3dx::view::Throttle position_throttle(250000);  // the replay slider, 4 Hz
  const std::int64_t start_us = steadyUs();
  std::int64_t last_us = start_us;
  while (!signals.pending()) {
    const std::int64_t now_us = steadyUs();
    if (duration_s > 0 && static_cast<double>(now_us - start_us) * 1e-6 >= duration_s) break;
    if (lcm) {
      if (lcm->handleTimeout(10) < 0) return fail("LCM receive failed on '" + url + "'");
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (replay->advance(static_cast<double>(now_us - last_us) * 1e-6)) {
        for (const std::string& f : snapshot()) server->broadcast(f);
      }
      if (position_throttle.allow(now_us)) server->broadcast(replay->positionFrame());
    }
    last_us = now_us;
    for (const std::string& f : fleet.due(steadyUs())) server->broadcast(f);
  }
  server->stop();
  const p3dx::view::ViewServerStats s = server->stats();
  std::cerr << "p3view: " << s.frames_queued << " frames queued, " << s.frames_dropped
            << " dropped for slow clients, " << s.http_errors << " bad requests, "
            << fleet.badMessages() << " undecodable messages\n";
  return 0;
}
