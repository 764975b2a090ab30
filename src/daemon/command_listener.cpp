#include "p3dx/daemon/command_listener.hpp"

#include <chrono>
#include <stdexcept>
#include <utility>

#include "p3dx/telemetry/udpm_filter.hpp"

namespace p3dx::daemon {

CommandListener::CommandListener(lcm::LCM& lcm, CommandHandlers handlers,
                                 CommandListenerOptions options)
    : lcm_(lcm), handlers_(std::move(handlers)), options_(std::move(options)) {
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

void CommandListener::onMessage(const void* data, std::size_t size) {
  received_.fetch_add(1);
  p3dx::command_t cmd{};
  if (!telemetry::decode(data, size, cmd)) {
    malformed_.fetch_add(1);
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
      if (handlers_.publish_plan) handlers_.publish_plan();
      break;
    }
    case p3dx::command_t::CMD_STOP: {
      {
        const std::lock_guard<std::mutex> lock(reason_mutex_);
        last_stop_reason_ = cmd.reason;
      }
      stop_requests_.fetch_add(1);
      if (handlers_.stop) handlers_.stop(cmd.reason);
      break;
    }
    default:
      unknown_.fetch_add(1);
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
  return s;
}

std::string CommandListener::lastStopReason() const {
  const std::lock_guard<std::mutex> lock(reason_mutex_);
  return last_stop_reason_;
}

}  // namespace p3dx::daemon
