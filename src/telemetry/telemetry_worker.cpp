#include "p3dx/telemetry/telemetry_worker.hpp"

#include <chrono>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace p3dx::telemetry {
namespace {

// The loop's clock -> the Unix epoch (TelemetryWorkerOptions::utime_offset_us).
void shiftUtime(Message& message, std::int64_t offset_us) {
  if (offset_us == 0) return;
  std::visit(
      [offset_us](auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, p3dx::reply_t>) {
          return;  // the wall clock already
        } else {
          m.utime += offset_us;
          if constexpr (std::is_same_v<T, p3dx::sonar_t>) {
            for (std::int64_t& t : m.range_utime) {
              if (t >= 0) t += offset_us;  // < 0: never read
            }
          }
          if constexpr (std::is_same_v<T, p3dx::status_t>) m.loop_clock_offset_us = offset_us;
        }
      },
      message);
}

}  // namespace

TelemetryWorker::TelemetryWorker(Publisher& publisher, TelemetryWorkerOptions options)
    : publisher_(publisher),
      channels_(std::move(options.channels)),
      utime_offset_us_(options.utime_offset_us) {
  if (options.capacity == 0) {
    throw std::invalid_argument("TelemetryWorker: capacity must be at least 1");
  }
  slots_.resize(options.capacity);
  thread_ = std::thread([this] { run(); });
}

TelemetryWorker::~TelemetryWorker() {
  stop();
}

bool TelemetryWorker::offer(Message message) noexcept {
  offered_.fetch_add(1, std::memory_order_relaxed);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ || size_ == slots_.size()) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[(head_ + size_) % slots_.size()] = std::move(message);
    ++size_;
  }
  wake_.notify_one();
  return true;
}

bool TelemetryWorker::flush(double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  return drained_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                           [this] { return size_ == 0 && !busy_; });
}

void TelemetryWorker::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

TelemetryStats TelemetryWorker::stats() const noexcept {
  TelemetryStats s;
  s.offered = offered_.load(std::memory_order_relaxed);
  s.dropped = dropped_.load(std::memory_order_relaxed);
  s.published = published_.load(std::memory_order_relaxed);
  s.errors = errors_.load(std::memory_order_relaxed);
  return s;
}

const std::string& TelemetryWorker::channelOf(const Message& message) const noexcept {
  switch (message.index()) {
    case 0:
      return channels_.state;
    case 1:
      return channels_.sonar;
    case 2:
      return channels_.plan;
    case 3:
      return channels_.status;
    case 4:
      return channels_.reply;
    case 5:
      return channels_.avoidance;
    case 6:
      return channels_.sim_truth;
    default:
      return channels_.particles;
  }
}

void TelemetryWorker::run() {
  std::vector<std::uint8_t> buffer;  // reused: grows to the largest message once
  Message message;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      busy_ = false;
      if (size_ == 0) drained_.notify_all();
      wake_.wait(lock, [this] { return size_ > 0 || stopping_; });
      if (size_ == 0) return;  // stopping, and everything queued was published
      message = std::move(slots_[head_]);
      head_ = (head_ + 1) % slots_.size();
      --size_;
      busy_ = true;
    }
    shiftUtime(message, utime_offset_us_);
    bool ok = false;
    try {
      ok = encode(message, buffer) && publisher_.publish(channelOf(message), buffer);
    } catch (...) {
      ok = false;  // a publisher must not throw; count it as a failure and carry on
    }
    (ok ? published_ : errors_).fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace p3dx::telemetry
