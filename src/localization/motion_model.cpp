#include "p3dx/localization/motion_model.hpp"

#include <algorithm>
#include <cmath>

#include "p3dx/geometry/sincos.hpp"

namespace p3dx::localization {

using geometry::kPi;
using geometry::Pose2;
using geometry::wrapAngle;

OdometryDelta decomposeOdometry(const Pose2& from, const Pose2& to) {
  OdometryDelta d;
  const double dx = to.x - from.x;
  const double dy = to.y - from.y;
  d.trans = std::hypot(dx, dy);
  d.rot1 = d.trans < 0.01 ? 0.0 : wrapAngle(std::atan2(dy, dx) - from.theta);
  d.rot2 = wrapAngle(to.theta - from.theta - d.rot1);
  return d;
}

namespace {
// Smallest rotation magnitude, treating a rotation of ~pi as driving backwards (AMCL).
double rotMagnitude(double r) {
  const double a = std::abs(r);
  return std::min(a, std::abs(kPi - a));
}
double gaussian(double stddev, std::mt19937_64& rng) {
  if (!(stddev > 0.0)) return 0.0;
  std::normal_distribution<double> n(0.0, stddev);
  return n(rng);
}
}  // namespace

MotionStd motionStd(const OdometryDelta& delta, const MotionNoise& noise) {
  const double r1 = rotMagnitude(delta.rot1);
  const double r2 = rotMagnitude(delta.rot2);
  const double t = delta.trans;
  return {std::sqrt(noise.alpha1 * r1 * r1 + noise.alpha2 * t * t),
          std::sqrt(noise.alpha3 * t * t + noise.alpha4 * (r1 * r1 + r2 * r2)),
          std::sqrt(noise.alpha1 * r2 * r2 + noise.alpha2 * t * t)};
}

Pose2 applyMotion(const Pose2& pose, const OdometryDelta& delta, const MotionStd& std, double n1,
                  double n2, double n3) {
  const double rot1 = delta.rot1 - std.rot1 * n1;
  const double trans = delta.trans - std.trans * n2;
  const double rot2 = delta.rot2 - std.rot2 * n3;
  double s = 0.0, c = 1.0;
  geometry::sinCos(pose.theta + rot1, s, c);
  return {pose.x + trans * c, pose.y + trans * s, wrapAngle(pose.theta + rot1 + rot2)};
}

Pose2 sampleMotionOdometry(const Pose2& pose, const OdometryDelta& delta, const MotionNoise& noise,
                           std::mt19937_64& rng) {
  const MotionStd sd = motionStd(delta, noise);
  const double n1 = sd.rot1 > 0.0 ? gaussian(1.0, rng) : 0.0;
  const double n2 = sd.trans > 0.0 ? gaussian(1.0, rng) : 0.0;
  const double n3 = sd.rot2 > 0.0 ? gaussian(1.0, rng) : 0.0;
  return applyMotion(pose, delta, sd, n1, n2, n3);
}

}  // namespace p3dx::localization
