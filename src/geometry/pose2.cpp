#include "p3dx/geometry/pose2.hpp"

namespace p3dx::geometry {

double wrapAngle(double angle) {
  if (angle > -kPi && angle <= kPi) return angle;  // the common case; remainder() is slow
  double a = std::remainder(angle, 2.0 * kPi);     // [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.theta);
  const double s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrapAngle(a.theta + b.theta)};
}

Pose2 inverse(const Pose2& p) {
  const double c = std::cos(p.theta);
  const double s = std::sin(p.theta);
  return {-c * p.x - s * p.y, s * p.x - c * p.y, wrapAngle(-p.theta)};
}

Pose2 between(const Pose2& a, const Pose2& b) {
  return compose(inverse(a), b);
}

}  // namespace p3dx::geometry
