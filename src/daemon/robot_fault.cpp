#include "p3dx/daemon/robot_fault.hpp"

namespace p3dx::daemon {

const char* readFault(robot::Status status) {
  switch (status) {
    case robot::Status::kOk:
      return nullptr;
    case robot::Status::kError:
      return "link";
    case robot::Status::kNotReady:
      return "no data";
  }
  return "link";
}

const char* robotFault(const robot::RobotState& state, bool bumps_handled) {
  if (state.stop_button) return "stop button";
  if (state.bumped && !bumps_handled) return "bumper";
  if (state.stalled && !bumps_handled) return "stall";
  if (!state.motors_enabled) return "motors disabled";
  return nullptr;
}

}  // namespace p3dx::daemon
