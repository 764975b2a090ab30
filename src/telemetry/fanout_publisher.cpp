#include "p3dx/telemetry/fanout_publisher.hpp"

#include <stdexcept>

namespace p3dx::telemetry {

void FanoutPublisher::add(std::unique_ptr<Publisher> child) {
  if (!child) throw std::invalid_argument("FanoutPublisher::add: null publisher");
  children_.push_back(std::move(child));
}

bool FanoutPublisher::publish(const std::string& channel, const void* data, std::size_t size) {
  bool ok = true;
  for (auto& child : children_) ok = child->publish(channel, data, size) && ok;
  return ok;
}

}  // namespace p3dx::telemetry
