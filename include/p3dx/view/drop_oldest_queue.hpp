#pragma once
/// @file
/// A bounded FIFO that never blocks its producer: when full, the oldest entry makes room.
/// p3view keeps one per browser so that a slow client loses old frames instead of holding up
/// the thread that receives telemetry (docs/view.md).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <stdexcept>

namespace p3dx::view {

/// Not thread-safe: the owner locks.
template <class T>
class DropOldestQueue {
 public:
  /// @throws std::invalid_argument when @p capacity is 0.
  explicit DropOldestQueue(std::size_t capacity) : capacity_(capacity) {
    if (capacity == 0) throw std::invalid_argument("DropOldestQueue: capacity 0");
  }
  /// Appends @p value; when full, drops the oldest entry first (counted in dropped()).
  void push(T value) {
    if (items_.size() == capacity_) {
      items_.pop_front();
      ++dropped_;
    }
    items_.push_back(std::move(value));
  }
  /// The oldest entry, removed; nothing when empty.
  std::optional<T> pop() {
    if (items_.empty()) return std::nullopt;
    T v = std::move(items_.front());
    items_.pop_front();
    return v;
  }
  std::size_t size() const noexcept { return items_.size(); }
  std::size_t capacity() const noexcept { return capacity_; }
  std::int64_t dropped() const noexcept { return dropped_; }

 private:
  std::size_t capacity_;
  std::deque<T> items_;
  std::int64_t dropped_ = 0;
};

}  // namespace p3dx::view
