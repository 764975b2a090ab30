#pragma once
/// @file
/// A publisher that blocks every publish until release(): a subscriber that stopped reading.

#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <string>

#include "p3dx/telemetry/publisher.hpp"

namespace p3dx::test_support {

class BlockingPublisher final : public telemetry::Publisher {
 public:
  bool publish(const std::string&, const void*, std::size_t) override {
    std::unique_lock<std::mutex> lock(mutex_);
    ++entered_;
    entered_cv_.notify_all();
    cv_.wait(lock, [this] { return released_; });
    return true;
  }
  /// Waits until a publish has started (and is blocked).
  void waitEntered() {
    std::unique_lock<std::mutex> lock(mutex_);
    entered_cv_.wait(lock, [this] { return entered_ > 0; });
  }
  /// Lets every blocked and later publish return.
  void release() {
    std::lock_guard<std::mutex> lock(mutex_);
    released_ = true;
    cv_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::condition_variable entered_cv_;
  int entered_ = 0;
  bool released_ = false;
};

}  // namespace p3dx::test_support
