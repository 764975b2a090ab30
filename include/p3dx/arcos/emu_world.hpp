#pragma once
/// @file
/// The emulator's physical world: what moves when the emulated controller drives (true pose,
/// the firmware's odometry, sonar ranges, contact). SimCoreWorld (sim_world.hpp) puts the
/// project's simulator behind it; UnicycleWorld is the small stand-in the emulator uses when
/// no world is given (driver tests that need exact, noise-free motion).

#include <vector>

#include "p3dx/geometry/pose2.hpp"

namespace p3dx::arcos {

/// Where the robot touches something: the bumper rings it presses (by which half of the body
/// touches, ahead of or behind the wheel axle) and whether a motion was cut at contact.
struct EmuContact {
  bool front = false;    ///< the front bumper ring
  bool rear = false;     ///< the rear bumper ring
  bool stalled = false;  ///< the wheels pushed against it
};

/// The emulator's physical world. Called from the emulator thread only.
class EmuWorld {
 public:
  virtual ~EmuWorld() = default;
  /// Advances the world by dt (s) with the robot driving at forward speed v (m/s) and yaw
  /// rate omega (rad/s), both already limited by the controller.
  virtual void step(double v, double omega, double dt) = 0;
  /// The true pose in the world frame.
  virtual geometry::Pose2 truePose() const = 0;
  /// Wheel odometry as the firmware integrates it (frame: pose at start); theta may be
  /// wrapped or not.
  virtual geometry::Pose2 odometry() const = 0;
  /// Range of front sonar i (0..7) from the current pose, metres; >= 5 m means no echo.
  virtual double sonarRange(int i) const = 0;
  /// Where the robot touches something now (sets the SIP's bumper and stall bits).
  virtual EmuContact contact() const { return {}; }
};

/// Stand-in physics: exact unicycle integration, perfect odometry, sonar against optional
/// wall segments (the rays hit the nearest segment; nothing else in the world).
class UnicycleWorld final : public EmuWorld {
 public:
  /// A wall segment in the world frame, metres.
  struct Segment {
    double x0, y0, x1, y1;
  };
  explicit UnicycleWorld(const geometry::Pose2& start = {}, std::vector<Segment> walls = {});
  void step(double v, double omega, double dt) override;
  geometry::Pose2 truePose() const override { return pose_; }
  geometry::Pose2 odometry() const override { return odom_; }
  double sonarRange(int i) const override;

 private:
  geometry::Pose2 pose_;
  geometry::Pose2 odom_;  ///< theta unwrapped
  std::vector<Segment> walls_;
};

}  // namespace p3dx::arcos
