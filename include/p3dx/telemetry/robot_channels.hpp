#pragma once
/// @file
/// The channel names of a named robot, so that several daemons share one LCM network
/// (docs/telemetry.md, "Several robots"). A robot named `alpha` publishes ALPHA_STATE,
/// ALPHA_SONAR, ALPHA_PLAN, ALPHA_STATUS, ALPHA_REPLY and ALPHA_AVOIDANCE, and listens on
/// ALPHA_COMMAND: the name in upper case, an underscore, the kind. The default name `p3dx` gives
/// the historical P3DX_* names. Names are lower case so that two names never map to one prefix.

#include <string>

#include "p3dx/telemetry/telemetry_worker.hpp"

namespace p3dx::telemetry {

/// The default robot.name.
inline constexpr const char* kDefaultRobotName = "p3dx";

/// Why @p name is not a robot name (1 to 32 characters of [a-z0-9_], starting with a letter),
/// or empty when it is one.
std::string robotNameError(const std::string& name);

/// The channel of kind @p kind ("STATE", "COMMAND", ...) of robot @p name: NAME_KIND.
std::string robotChannel(const std::string& name, const std::string& kind);

/// The channels a daemon named @p name publishes on.
Channels robotChannels(const std::string& name);

/// The channel a daemon named @p name listens for commands on.
std::string commandChannel(const std::string& name);

}  // namespace p3dx::telemetry
