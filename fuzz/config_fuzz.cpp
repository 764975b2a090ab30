// libFuzzer target: the daemon's configuration reader on arbitrary YAML text (the file's
// content as loadConfig hands it over). Properties: the only exception is ConfigError, no
// crash / UB / leak / stack overflow / hang (yaml-cpp's LoadAll spun on a lone ','). Seeds:
// fuzz/seeds/config (the shipped configs).
#include <cstddef>
#include <cstdint>
#include <string>

#include "p3dx/daemon/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Relative paths resolve against the repository (the fuzzer runs from its top), so the
  // seeds' maps/... exist and the whole reader is reached.
  try {
    p3dx::daemon::parseConfig(text, ".");
  } catch (const p3dx::daemon::ConfigError&) {
  }
  return 0;
}
