#pragma once
/// @file
/// Planar poses and angles. Frames: world (map), odom (robot odometry, origin at power-up),
/// robot (x forward, y left). All values SI: metres and radians.

#include <cmath>

namespace p3dx::geometry {

inline constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle into (-pi, pi].
double wrapAngle(double angle);

/// A 2-D rigid transform / pose: position (x, y) in metres and heading theta in radians.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// Composition a ⊕ b: the pose b, expressed in the frame a, mapped into a's parent frame.
Pose2 compose(const Pose2& a, const Pose2& b);

/// Inverse transform: compose(p, inverse(p)) is the identity.
Pose2 inverse(const Pose2& p);

/// The pose of b relative to a: inverse(a) ⊕ b.
Pose2 between(const Pose2& a, const Pose2& b);

/// Euclidean distance between the positions of two poses, metres.
inline double distance(const Pose2& a, const Pose2& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

}  // namespace p3dx::geometry
