#pragma once
/// @file
/// The real publisher: LCM (udpm:// multicast on the host, memq:// in-process for tests).

#include <memory>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "p3dx/telemetry/publisher.hpp"

namespace p3dx::telemetry {

/// Publishes through an lcm::LCM instance.
///
/// Thread safety: publish() may be called from one thread while another thread handles
/// (subscribes on) the same lcm::LCM; liblcm serialises them internally.
class LcmPublisher final : public Publisher {
 public:
  /// Opens LCM at @p url (default kDefaultLcmUrl: udpm with ttl=0, nothing leaves the host).
  /// Throws std::runtime_error naming the URL when LCM cannot be initialised.
  explicit LcmPublisher(const std::string& url = kDefaultLcmUrl);

  /// Publishes through @p lcm, which the caller owns and which must outlive this publisher. Use
  /// it to publish on memq:// and subscribe on the same instance (memq is per instance).
  /// Throws std::runtime_error when @p lcm is not good().
  explicit LcmPublisher(lcm::LCM& lcm);

  /// Returns false when lcm_publish fails. Does not throw.
  bool publish(const std::string& channel, const void* data, std::size_t size) override;
  using Publisher::publish;

  /// The LCM instance published through (owned or borrowed).
  lcm::LCM& lcm() noexcept { return *lcm_; }

 private:
  std::unique_ptr<lcm::LCM> owned_;
  lcm::LCM* lcm_ = nullptr;
};

}  // namespace p3dx::telemetry
