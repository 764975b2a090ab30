#include "p3dx/telemetry/lcm_subscriber.hpp"

#include <stdexcept>

namespace p3dx::telemetry {

LcmSubscription::LcmSubscription(lcm::LCM& lcm, const std::string& channel_regex, Callback callback)
    : lcm_(lcm), callback_(std::move(callback)) {
  lcm_t* c = lcm_.getUnderlyingLCM();
  if (c != nullptr) subscription_ = lcm_subscribe(c, channel_regex.c_str(), &onMessage, this);
  if (subscription_ == nullptr) {
    throw std::runtime_error("telemetry: cannot subscribe to '" + channel_regex + "'");
  }
}

LcmSubscription::~LcmSubscription() {
  if (subscription_ != nullptr) lcm_unsubscribe(lcm_.getUnderlyingLCM(), subscription_);
}

void LcmSubscription::onMessage(const lcm_recv_buf_t* rbuf, const char* channel, void* user) {
  auto* self = static_cast<LcmSubscription*>(user);
  // This is called from LCM's C code: an exception must not unwind through it. A handler
  // that throws on one message (a malformed datagram, say) loses that message, nothing else.
  try {
    self->callback_(channel, rbuf->data, rbuf->data_size, rbuf->recv_utime);
  } catch (...) {
    self->handler_errors_.fetch_add(1, std::memory_order_relaxed);
  }
}

LcmRecorder::LcmRecorder(lcm::LCM& lcm, const std::string& channel_regex)
    : subscription_(lcm, channel_regex,
                    [this](const std::string& channel, const void* data, std::size_t size,
                           std::int64_t) { memory_.publish(channel, data, size); }) {}

}  // namespace p3dx::telemetry
