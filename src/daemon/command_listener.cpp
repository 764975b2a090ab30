#include "p3dx/daemon/command_listener.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "p3dx/mission/waypoints.hpp"
#include "p3dx/telemetry/log_file.hpp"
#include "p3dx/telemetry/udpm_filter.hpp"

namespace p3dx::daemon {

CommandListener::CommandListener(lcm::LCM& lcm, CommandHandlers handlers,
                                 CommandListenerOptions options)
    : lcm_(lcm),
      handlers_(std::move(handlers)),
      options_(std::move(options)),
      verifier_(options_.keys, options_.verifier) {
  if (!(options_.plan_min_interval_s >= 0.0)) {
    throw std::invalid_argument("command listener: plan_min_interval_s must be >= 0");
  }
  if (options_.poll_timeout_ms < 1) {
    throw std::invalid_argument("command listener: poll_timeout_ms " +
                                std::to_string(options_.poll_timeout_ms) + " < 1");
  }
  if (!lcm_.good()) throw std::runtime_error("command listener: the LCM instance is not good");
  subscription_ = std::make_unique<telemetry::LcmSubscription>(
      lcm_, options_.channel,
      [this](const std::string&, const void* data, std::size_t size, std::int64_t) {
        onMessage(data, size);
      });
  if (!options_.lcm_url.empty() && telemetry::parseUdpmUrl(options_.lcm_url) &&
      telemetry::restrictUdpmReceivers(options_.lcm_url) < 1) {
    throw std::runtime_error("command listener: no udpm receive socket to filter for '" +
                             options_.lcm_url + "'");
  }
}

CommandListener::~CommandListener() {
  stop();
}

void CommandListener::start() {
  if (started_ || stopped_) return;
  started_ = true;
  thread_ = std::thread([this] { run(); });
}

void CommandListener::stop() {
  if (stopped_) return;
  stopping_.store(true);
  if (thread_.joinable()) thread_.join();
  handlePending();
  stopped_ = true;
  subscription_.reset();
}

int CommandListener::handlePending() {
  if (thread_.joinable() || stopped_) return 0;
  int handled = 0;
  while (lcm_.handleTimeout(0) > 0) ++handled;
  return handled;
}

void CommandListener::run() {
  while (!stopping_.load()) {
    if (lcm_.handleTimeout(options_.poll_timeout_ms) < 0) {
      // An LCM error: do not spin; try again after one period.
      std::this_thread::sleep_for(std::chrono::milliseconds(options_.poll_timeout_ms));
    }
  }
}

namespace {

bool allFinite(const std::vector<double>& v) {
  for (const double d : v) {
    if (!std::isfinite(d)) return false;
  }
  return true;
}

// Why the points of @p cmd do not make the command it claims to be, or "".
std::string pointsError(const p3dx::command_t& cmd) {
  const auto n = static_cast<std::size_t>(cmd.n);
  if (!allFinite(cmd.x) || !allFinite(cmd.y)) return "a point is not finite";
  for (const double t : cmd.theta) {
    if (std::isinf(t)) return "a heading is infinite";
  }
  switch (cmd.command) {
    case p3dx::command_t::CMD_GOTO:
      return n == 1 ? "" : "goto takes one point, not " + std::to_string(n);
    case p3dx::command_t::CMD_MISSION:
      if (n < 1) return "a mission has at least one waypoint";
      return n <= mission::kMaxWaypoints
                 ? ""
                 : "a mission has at most " + std::to_string(mission::kMaxWaypoints) + " waypoints";
    case p3dx::command_t::CMD_SET_POSE:
      if (n > 1) return "set_pose takes one pose or none, not " + std::to_string(n);
      if (n == 1 && std::isnan(cmd.theta[0])) return "set_pose needs a heading";
      if (!std::isfinite(cmd.std_xy) || !std::isfinite(cmd.std_theta) || cmd.std_xy < 0.0 ||
          cmd.std_theta < 0.0) {
        return "set_pose spreads must be finite and >= 0";
      }
      return "";
    default:
      return n == 0 ? "" : "this command takes no points";
  }
}

}  // namespace

std::string CommandListener::check(const p3dx::command_t& cmd) {
  const bool harmless =
      cmd.command == p3dx::command_t::CMD_STOP || cmd.command == p3dx::command_t::CMD_PUBLISH_PLAN;
  if (harmless && options_.unsigned_stop && cmd.sig_len == 0) return "";
  if (cmd.command < p3dx::command_t::CMD_PUBLISH_PLAN ||
      cmd.command > p3dx::command_t::CMD_SET_POSE) {
    return "unknown command " + std::to_string(cmd.command);
  }
  if (options_.keys.empty()) return "no keys configured: signed commands only, and none accepted";
  const std::int64_t now =
      options_.wall_clock_us ? options_.wall_clock_us() : telemetry::wallClockUs();
  const auth::Verdict v = verifier_.check(cmd, now);
  if (v != auth::Verdict::kAccepted) return auth::verdictName(v);
  return pointsError(cmd);
}

void CommandListener::reject(const p3dx::command_t& cmd, const std::string& why) {
  rejected_.fetch_add(1);
  {
    const std::lock_guard<std::mutex> lock(reason_mutex_);
    last_rejection_ = why;
  }
  if (handlers_.answered) handlers_.answered(cmd, why);
}

void CommandListener::onMessage(const void* data, std::size_t size) {
  received_.fetch_add(1);
  p3dx::command_t cmd{};
  if (!telemetry::decode(data, size, cmd)) {
    malformed_.fetch_add(1);
    return;
  }
  if (cmd.robot != options_.robot) {
    other_robot_.fetch_add(1);
    return;
  }
  if (cmd.command < p3dx::command_t::CMD_PUBLISH_PLAN ||
      cmd.command > p3dx::command_t::CMD_SET_POSE) {
    unknown_.fetch_add(1);
    reject(cmd, "unknown command " + std::to_string(cmd.command));
    return;
  }
  const std::string why = check(cmd);
  if (!why.empty()) {
    reject(cmd, why);
    return;
  }
  switch (cmd.command) {
    case p3dx::command_t::CMD_PUBLISH_PLAN: {
      const auto now = std::chrono::steady_clock::now();
      if (plan_published_ && std::chrono::duration<double>(now - last_plan_time_).count() <
                                 options_.plan_min_interval_s) {
        rate_limited_.fetch_add(1);
        break;
      }
      plan_published_ = true;
      last_plan_time_ = now;
      plan_requests_.fetch_add(1);
      accepted_.fetch_add(1);
      if (handlers_.publish_plan) handlers_.publish_plan();
      if (handlers_.answered) handlers_.answered(cmd, "");
      break;
    }
    case p3dx::command_t::CMD_STOP: {
      {
        const std::lock_guard<std::mutex> lock(reason_mutex_);
        last_stop_reason_ = cmd.reason;
      }
      stop_requests_.fetch_add(1);
      accepted_.fetch_add(1);
      if (handlers_.stop) handlers_.stop(cmd.reason);
      if (handlers_.answered) handlers_.answered(cmd, "");
      break;
    }
    default:
      accepted_.fetch_add(1);
      if (handlers_.command) {
        handlers_.command(cmd);
      } else {
        accepted_.fetch_sub(1);
        reject(cmd, "this daemon runs its configured mission and takes no goals (--once)");
      }
      break;
  }
}

CommandStats CommandListener::stats() const noexcept {
  CommandStats s;
  s.received = received_.load();
  s.plan_requests = plan_requests_.load();
  s.stop_requests = stop_requests_.load();
  s.unknown = unknown_.load();
  s.malformed = malformed_.load();
  s.rate_limited = rate_limited_.load();
  s.other_robot = other_robot_.load();
  s.accepted = accepted_.load();
  s.rejected = rejected_.load();
  return s;
}

std::string CommandListener::lastStopReason() const {
  const std::lock_guard<std::mutex> lock(reason_mutex_);
  return last_stop_reason_;
}

std::string CommandListener::lastRejection() const {
  const std::lock_guard<std::mutex> lock(reason_mutex_);
  return last_rejection_;
}

}  // namespace p3dx::daemon
