#include "p3dx/telemetry/lcm_publisher.hpp"

#include <stdexcept>

namespace p3dx::telemetry {

LcmPublisher::LcmPublisher(const std::string& url)
    : owned_(std::make_unique<lcm::LCM>(url)), lcm_(owned_.get()) {
  if (!lcm_->good()) throw std::runtime_error("telemetry: cannot open LCM at '" + url + "'");
}

LcmPublisher::LcmPublisher(lcm::LCM& lcm) : lcm_(&lcm) {
  if (!lcm_->good()) throw std::runtime_error("telemetry: the LCM instance given is not good()");
}

bool LcmPublisher::publish(const std::string& channel, const void* data, std::size_t size) {
  if (size > static_cast<std::size_t>(INT32_MAX)) return false;
  return lcm_->publish(channel, data, static_cast<unsigned int>(size)) == 0;
}

}  // namespace p3dx::telemetry
