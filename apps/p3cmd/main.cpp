/// p3cmd: commands a running p3dxd (docs/service.md) and prints its answer.
///
///   p3cmd keygen FILE                    a key pair: FILE (secret, 0600) and FILE.pub
///   p3cmd goto X Y [THETA]               drive to (X, Y) [and face THETA rad]
///   p3cmd mission FILE                   drive through the waypoints of FILE (p3plan's format)
///   p3cmd pause | resume | cancel        the running mission
///   p3cmd pose X Y THETA [--std S --std-theta S]   "the robot is here": re-initialize MCL
///   p3cmd pose --global                  global localization (MCL over the whole map)
///   p3cmd stop [--reason TEXT]           safe stop of the running mission (unsigned by default)
///   p3cmd plan                           publish the plan again
///
/// Common options: --robot NAME (robot.name, default p3dx), --key FILE (the secret key that
/// signs; motion and pose commands need one), --url URL, --timeout S (for the answer), --wait
/// (until a goal or mission is done), --no-wait (send only). Exit: 0 when accepted (with --wait:
/// done); 1 rejected, failed, no answer or an LCM error; 2 a usage error.

#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "common/cli.hpp"
#include "p3dx/auth/command_auth.hpp"
#include "p3dx/mission/waypoints.hpp"
#include "p3dx/telemetry/lcm_subscriber.hpp"
#include "p3dx/telemetry/log_file.hpp"
#include "p3dx/telemetry/message_json.hpp"
#include "p3dx/telemetry/messages.hpp"
#include "p3dx/telemetry/robot_channels.hpp"

namespace {

constexpr int kExitFailure = 1;

int fail(const std::string& what) {
  std::cerr << "p3cmd: " << what << "\n";
  return kExitFailure;
}

// A coordinate is a finite number: "nan" or "inf" parse as doubles, and the daemon would only
// refuse them after the round trip.
const CLI::Validator kFinite(
    [](std::string& text) {
      double v = 0.0;
      return p3dx::apps::parseFiniteNumber(text, v) ? std::string()
                                                    : "'" + text + "' is not a finite number";
    },
    "FINITE");

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"p3cmd: command a running p3dxd and print its answer"};
  app.require_subcommand(1);
  app.fallthrough();  // the common options also after the subcommand
  std::string robot = p3dx::telemetry::kDefaultRobotName, key_path,
              url = p3dx::telemetry::kDefaultLcmUrl, reason = "p3cmd";
  double timeout_s = 5.0;
  bool wait = false, no_wait = false;
  app.add_option("--robot", robot, "the daemon's robot.name")->capture_default_str();
  app.add_option("--key", key_path, "secret key file that signs the command (p3cmd keygen)");
  app.add_option("--url", url, "LCM URL (the daemon's telemetry.lcm_url)")->capture_default_str();
  app.add_option("--timeout", timeout_s, "seconds to wait for the answer")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();
  app.add_flag("--wait", wait, "goto/mission: wait until done or failed (no time limit)");
  app.add_flag("--no-wait", no_wait, "send, print the message sent as JSON, do not wait");
  app.add_option("--reason", reason, "free text kept by the daemon (the summary's stop reason)");

  std::string keygen_path;
  CLI::App* keygen = app.add_subcommand("keygen", "write a key pair: FILE and FILE.pub");
  keygen->add_option("file", keygen_path, "secret key file (created 0600)")->required();

  std::vector<double> goto_args;
  CLI::App* go = app.add_subcommand("goto", "drive to X Y [THETA]");
  go->add_option("point", goto_args, "X Y [THETA] (m, m, rad)")
      ->required()
      ->expected(2, 3)
      ->check(kFinite);

  std::string mission_path;
  CLI::App* mission = app.add_subcommand("mission", "drive through the waypoints of FILE");
  mission->add_option("file", mission_path, "waypoints file")->required();

  std::vector<double> pose_args;
  double std_xy = 0.0, std_theta = 0.0;
  bool global = false;
  CLI::App* pose = app.add_subcommand("pose", "set the robot's pose: X Y THETA, or --global");
  pose->add_option("pose", pose_args, "X Y THETA (m, m, rad)")->expected(3)->check(kFinite);
  pose->add_option("--std", std_xy, "position spread, m (0: the daemon's default)")
      ->check(CLI::NonNegativeNumber);
  pose->add_option("--std-theta", std_theta, "heading spread, rad")->check(CLI::NonNegativeNumber);
  pose->add_flag("--global", global, "no pose: localize over the whole map");

  CLI::App* pause = app.add_subcommand("pause", "hold the running mission");
  CLI::App* resume = app.add_subcommand("resume", "go on with the paused mission");
  CLI::App* cancel = app.add_subcommand("cancel", "end the running mission");
  CLI::App* stop = app.add_subcommand("stop", "safe stop (unsigned unless the daemon says so)");
  CLI::App* plan = app.add_subcommand("plan", "publish the plan again");

  p3dx::apps::addVersion(app, "p3cmd");
  if (const int rc = p3dx::apps::parseCommandLine(app, "p3cmd", argc, argv); rc >= 0) return rc;
  if (const std::string why = p3dx::telemetry::robotNameError(robot); !why.empty()) {
    std::cerr << "p3cmd: --robot '" << robot << "': " << why << "\n";
    return p3dx::apps::kExitUsage;
  }

  if (keygen->parsed()) {
    try {
      const p3dx::auth::KeyPair k = p3dx::auth::generateKeyPair();
      p3dx::auth::writeKeyFiles(keygen_path, k);
      std::cout << "wrote " << keygen_path << " and " << keygen_path << ".pub (key id "
                << p3dx::auth::keyIdHex(p3dx::auth::keyIdOf(k.public_key)) << ")\n";
    } catch (const p3dx::auth::AuthError& e) {
      return fail(e.what());
    }
    return 0;
  }

  p3dx::command_t cmd{};
  cmd.utime = p3dx::telemetry::wallClockUs();
  cmd.seq = cmd.utime;  // strictly increasing per sender without a state file
  cmd.robot = robot;
  cmd.reason = reason;
  cmd.n = 0;
  const double free_heading = std::numeric_limits<double>::quiet_NaN();
  auto point = [&cmd](double x, double y, double theta) {
    cmd.x.push_back(x);
    cmd.y.push_back(y);
    cmd.theta.push_back(theta);
    cmd.n = static_cast<std::int32_t>(cmd.x.size());
  };
  if (go->parsed()) {
    cmd.command = p3dx::command_t::CMD_GOTO;
    point(goto_args[0], goto_args[1], goto_args.size() > 2 ? goto_args[2] : free_heading);
  } else if (mission->parsed()) {
    cmd.command = p3dx::command_t::CMD_MISSION;
    try {
      for (const Eigen::Vector2d& w : p3dx::mission::readWaypoints(mission_path)) {
        point(w.x(), w.y(), free_heading);
      }
    } catch (const std::exception& e) {
      return fail(std::string("mission: ") + e.what());
    }
  } else if (pose->parsed()) {
    cmd.command = p3dx::command_t::CMD_SET_POSE;
    if (global == !pose_args.empty()) {
      std::cerr << "p3cmd: pose: give X Y THETA or --global\n";
      return p3dx::apps::kExitUsage;
    }
    if (!global) point(pose_args[0], pose_args[1], pose_args[2]);
    cmd.std_xy = std_xy;
    cmd.std_theta = std_theta;
  } else if (pause->parsed()) {
    cmd.command = p3dx::command_t::CMD_PAUSE;
  } else if (resume->parsed()) {
    cmd.command = p3dx::command_t::CMD_RESUME;
  } else if (cancel->parsed()) {
    cmd.command = p3dx::command_t::CMD_CANCEL;
  } else if (stop->parsed()) {
    cmd.command = p3dx::command_t::CMD_STOP;
  } else if (plan->parsed()) {
    cmd.command = p3dx::command_t::CMD_PUBLISH_PLAN;
  }
  cmd.sig_len = 0;
  if (!key_path.empty()) {
    try {
      p3dx::auth::sign(cmd, p3dx::auth::readSecretKey(key_path));
    } catch (const p3dx::auth::AuthError& e) {
      return fail(std::string("--key: ") + e.what());
    }
  }

  lcm::LCM lcm(url);
  if (!lcm.good()) return fail("cannot open LCM URL '" + url + "'");
  // Subscribe before sending: the answer can come back within a millisecond.
  std::optional<p3dx::reply_t> answer, final_answer;
  const p3dx::command_t& sent = cmd;
  p3dx::telemetry::LcmSubscription replies(
      lcm, p3dx::telemetry::robotChannel(robot, "REPLY"),
      [&](const std::string&, const void* data, std::size_t size, std::int64_t) {
        p3dx::reply_t r{};
        if (!p3dx::telemetry::decode(data, size, r) || r.seq != sent.seq ||
            r.command != sent.command) {
          return;
        }
        for (int i = 0; i < 8; ++i) {
          if (r.key_id[i] != sent.key_id[i]) return;
        }
        if (r.result == p3dx::reply_t::ACCEPTED || r.result == p3dx::reply_t::REJECTED) {
          answer = r;
        } else {
          final_answer = r;
        }
      });
  const std::vector<std::uint8_t> bytes = p3dx::telemetry::encode(cmd);
  const std::string channel = p3dx::telemetry::commandChannel(robot);
  if (bytes.empty() ||
      lcm.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size())) != 0) {
    return fail("cannot publish on '" + url + "'");
  }

  if (no_wait) {
    p3dx::telemetry::DecodedMessage m;
    p3dx::telemetry::decodeFields(bytes.data(), bytes.size(), m);
    std::cout << "{\"channel\":\"" << channel << "\",\"type\":\"" << m.type
              << "\",\"msg\":" << p3dx::telemetry::fieldsToJson(m.fields) << "}\n";
    return 0;
  }
  const bool goal =
      cmd.command == p3dx::command_t::CMD_GOTO || cmd.command == p3dx::command_t::CMD_MISSION;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  auto print = [](const p3dx::reply_t& r) {
    std::cout << p3dx::telemetry::replyResultName(r.result);
    if (!r.reason.empty()) std::cout << ": " << r.reason;
    std::cout << "\n";
  };
  while (!answer && !final_answer && std::chrono::steady_clock::now() < deadline) {
    lcm.handleTimeout(50);
  }
  if (!answer && !final_answer) {
    return fail("no answer from robot '" + robot + "' on " + channel + " within " +
                std::to_string(timeout_s) + " s");
  }
  if (answer) print(*answer);
  if (answer && answer->result == p3dx::reply_t::REJECTED) return kExitFailure;
  if (!(wait && goal)) return 0;
  while (!final_answer) lcm.handleTimeout(200);
  print(*final_answer);
  return final_answer->result == p3dx::reply_t::DONE ? 0 : kExitFailure;
}
