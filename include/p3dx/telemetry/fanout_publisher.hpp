#pragma once
/// @file
/// A publisher that forwards every message to several others (e.g. LCM and a --record file).

#include <memory>
#include <vector>

#include "p3dx/telemetry/publisher.hpp"

namespace p3dx::telemetry {

/// Forwards each publish to every child, in order.
class FanoutPublisher final : public Publisher {
 public:
  /// Adds @p child (not null). Not thread-safe: add every child before publishing starts.
  void add(std::unique_ptr<Publisher> child);

  /// Publishes to every child (even after one fails); true only when all succeeded.
  bool publish(const std::string& channel, const void* data, std::size_t size) override;
  using Publisher::publish;

  /// Number of children.
  std::size_t size() const noexcept { return children_.size(); }

 private:
  std::vector<std::unique_ptr<Publisher>> children_;
};

}  // namespace p3dx::telemetry
