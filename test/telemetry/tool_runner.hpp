#pragma once
/// @file
/// The programs the tool tests run, and the runner they use (test/support/subprocess.hpp).

#include <string>

#include "support/subprocess.hpp"

namespace p3dx::telemetry::test {

using ToolResult = test_support::CommandResult;
using test_support::readText;
using test_support::tempPath;

/// Runs @p command with /bin/sh; stdout and stderr are captured apart.
inline ToolResult runTool(const std::string& command) {
  return test_support::run(command);
}

inline const std::string kP3spy = P3DX_BINARY_DIR "/apps/p3spy/p3spy";
inline const std::string kP3report = P3DX_BINARY_DIR "/apps/p3report/p3report";
inline const std::string kFakeRun = P3DX_BINARY_DIR "/test/telemetry/p3dx_fake_run";

}  // namespace p3dx::telemetry::test
