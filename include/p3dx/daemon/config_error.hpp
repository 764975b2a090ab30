#pragma once
/// @file
/// The error of the configuration reader, on its own so that code that only reports it (the
/// programs' mains, the YAML helpers) need not include the whole configuration.

#include <stdexcept>

namespace p3dx::daemon {

/// A configuration problem; what() is one line naming the key path and the value.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace p3dx::daemon
