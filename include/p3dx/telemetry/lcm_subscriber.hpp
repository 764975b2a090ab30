#pragma once
/// @file
/// Subscribing on an lcm::LCM instance without LCM 1.3.1's C++ subscribe() templates: their
/// callbacks trip UBSan's vptr check (-fsanitize=undefined aborts), so tools and tests subscribe
/// through the C API here.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "p3dx/telemetry/memory_publisher.hpp"

namespace p3dx::telemetry {

/// Calls a function for every message on the channels matching a regex (LCM subscription
/// syntax: the whole channel name must match). Callbacks run in the thread that calls
/// lcm.handle() / handleTimeout().
class LcmSubscription {
 public:
  /// The callback: channel, message bytes, receive time (us).
  using Callback = std::function<void(const std::string& channel, const void* data,
                                      std::size_t size, std::int64_t recv_utime)>;

  /// Subscribes to @p channel_regex on @p lcm (which must outlive this object). Throws
  /// std::runtime_error when the subscription fails.
  LcmSubscription(lcm::LCM& lcm, const std::string& channel_regex, Callback callback);
  /// Unsubscribes.
  ~LcmSubscription();
  LcmSubscription(const LcmSubscription&) = delete;
  LcmSubscription& operator=(const LcmSubscription&) = delete;

  /// Messages whose callback threw; each was dropped and the subscription goes on.
  std::int64_t handlerErrors() const noexcept { return handler_errors_.load(); }

 private:
  static void onMessage(const lcm_recv_buf_t* rbuf, const char* channel, void* user);

  lcm::LCM& lcm_;
  Callback callback_;
  lcm_subscription_t* subscription_ = nullptr;
  std::atomic<std::int64_t> handler_errors_{0};
};

/// Records every message received on the matching channels into a MemoryPublisher, for
/// in-process tests over memq:// (publish and subscribe on the same lcm::LCM).
class LcmRecorder {
 public:
  /// Subscribes to @p channel_regex on @p lcm (which must outlive this object).
  explicit LcmRecorder(lcm::LCM& lcm, const std::string& channel_regex = ".*");

  /// What was received so far (count(), decoded<T>(), messages()).
  const MemoryPublisher& received() const noexcept { return memory_; }

 private:
  MemoryPublisher memory_;
  LcmSubscription subscription_;
};

}  // namespace p3dx::telemetry
