#include "p3dx/telemetry/memory_publisher.hpp"

namespace p3dx::telemetry {

bool MemoryPublisher::publish(const std::string& channel, const void* data, std::size_t size) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (failing_) return false;
  const auto* p = static_cast<const std::uint8_t*>(data);
  messages_.push_back({channel, std::vector<std::uint8_t>(p, p + size)});
  return true;
}

void MemoryPublisher::setFailing(bool failing) {
  std::lock_guard<std::mutex> lock(mutex_);
  failing_ = failing;
}

std::vector<RecordedMessage> MemoryPublisher::messages() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return messages_;
}

std::size_t MemoryPublisher::count(const std::string& channel) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t n = 0;
  for (const auto& m : messages_) n += (m.channel == channel) ? 1 : 0;
  return n;
}

std::size_t MemoryPublisher::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return messages_.size();
}

void MemoryPublisher::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  messages_.clear();
}

}  // namespace p3dx::telemetry
