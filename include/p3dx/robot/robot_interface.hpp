#pragma once
/// @file
/// The one narrow interface between the control loop and a robot (the simulator, the ARCOS
/// serial/TCP driver, or a test fake). Modelled on ros2_control's SystemInterface lifecycle.
///
/// Real-time contract: read() and write() never block on I/O; they exchange the latest
/// snapshot with whatever owns the hardware. They never throw.

#include <array>
#include <string>

#include "p3dx/geometry/pose2.hpp"
#include "p3dx/robot/p3dx_params.hpp"
#include "p3dx/robot/velocity_command.hpp"

namespace p3dx::robot {

/// Result of an interface call.
enum class Status {
  kOk,
  kError,     ///< the call failed; the loop must command a safe stop
  kNotReady,  ///< no data yet (e.g. before the first SIP); not a failure by itself
};

/// One sonar's latest reading.
struct SonarReading {
  double range_m = kSonarMaxRange;  ///< kSonarMaxRange means no echo
  double stamp_s = -1.0;            ///< when it was taken (robot clock, s); < 0: never
};

/// What the robot reports.
struct RobotState {
  double stamp_s = 0.0;  ///< time of the odometry sample, s (the loop's clock)
  geometry::Pose2 odom;  ///< pose in the odometry frame (0, 0, 0 at power-up / connect)
  double v = 0.0;        ///< measured forward velocity, m/s
  double omega = 0.0;    ///< measured yaw rate, rad/s
  std::array<SonarReading, kNumFrontSonars> sonar{};  ///< front ring, index 0 = +90 deg
  bool motors_enabled = true;
  bool stop_button = false;  ///< latched red STOP button
  bool stalled = false;      ///< a wheel stall (pushing against something)
  bool bumped = false;       ///< a bumper pressed (bump_front || bump_rear)
  bool bump_front = false;   ///< a front bumper segment pressed
  bool bump_rear = false;    ///< a rear bumper segment pressed
};

/// The robot. Lifecycle: configure -> activate -> (read/write)* -> deactivate.
class RobotInterface {
 public:
  virtual ~RobotInterface() = default;
  /// Prepare (open ports, build the world); may block. Not called from the loop.
  virtual Status configure() = 0;
  /// Start (handshake, enable motors); may block. Not called from the loop.
  virtual Status activate() = 0;
  /// Latest state; non-blocking. kError when the link or the data is lost or stale.
  virtual Status read(RobotState& state) = 0;
  /// Command velocities; non-blocking.
  virtual Status write(const VelocityCommand& command) = 0;
  /// Stop the robot and release it (motors off, link closed); may block.
  virtual Status deactivate() = 0;
  /// Short name for logs ("sim", "serial:/dev/ttyUSB0").
  virtual std::string name() const = 0;
  /// Why the last call failed (configure, activate, a lost link), for the operator; empty when
  /// nothing failed. May be called from any thread that also calls the lifecycle methods.
  virtual std::string lastError() const { return {}; }
};

}  // namespace p3dx::robot
