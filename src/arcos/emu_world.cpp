#include "p3dx/arcos/emu_world.hpp"

#include <algorithm>
#include <cmath>

#include "p3dx/robot/p3dx_params.hpp"

namespace p3dx::arcos {
namespace {

/// Distance along a ray to a segment, or +inf.
double rayToSegment(double ox, double oy, double dx, double dy, const UnicycleWorld::Segment& s) {
  const double ex = s.x1 - s.x0, ey = s.y1 - s.y0;
  const double den = dx * ey - dy * ex;
  if (std::abs(den) < 1e-12) return INFINITY;
  const double wx = s.x0 - ox, wy = s.y0 - oy;
  const double t = (wx * ey - wy * ex) / den;
  const double u = (wx * dy - wy * dx) / den;
  if (t < 0.0 || u < 0.0 || u > 1.0) return INFINITY;
  return t;
}

}  // namespace

UnicycleWorld::UnicycleWorld(const geometry::Pose2& start, std::vector<Segment> walls)
    : pose_(start), walls_(std::move(walls)) {}

void UnicycleWorld::step(double v, double omega, double dt) {
  auto integrate = [&](geometry::Pose2& p) {
    // Exact arc (midpoint heading is exact for constant v, omega).
    const double th_mid = p.theta + 0.5 * omega * dt;
    const double chord = std::abs(omega * dt) > 1e-9
                             ? v * dt * std::sin(0.5 * omega * dt) / (0.5 * omega * dt)
                             : v * dt;
    p.x += chord * std::cos(th_mid);
    p.y += chord * std::sin(th_mid);
    p.theta += omega * dt;
  };
  integrate(pose_);
  pose_.theta = geometry::wrapAngle(pose_.theta);
  integrate(odom_);
}

double UnicycleWorld::sonarRange(int i) const {
  if (i < 0 || i >= robot::kNumFrontSonars) return robot::kSonarMaxRange;
  const geometry::Pose2 s = geometry::compose(pose_, robot::kFrontSonarMounts[i]);
  double best = robot::kSonarMaxRange;
  // A 30 degree cone as three rays (the width of the P3-DX's sonar beam, docs/arcos.md "Sonar").
  for (double off : {-0.26, 0.0, 0.26}) {
    const double dx = std::cos(s.theta + off), dy = std::sin(s.theta + off);
    for (const Segment& w : walls_) best = std::min(best, rayToSegment(s.x, s.y, dx, dy, w));
  }
  return std::max(best, robot::kSonarMinRange);
}

}  // namespace p3dx::arcos
