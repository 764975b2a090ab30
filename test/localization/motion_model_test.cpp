#include "p3dx/localization/motion_model.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace p3dx::localization {
namespace {

using geometry::kPi;
using geometry::Pose2;

struct Stats {
  double mx = 0.0, my = 0.0, mt = 0.0;
  double sx = 0.0, sy = 0.0, st = 0.0;
};

Stats sampleMany(const Pose2& start, const OdometryDelta& d, const MotionNoise& noise, int n) {
  std::mt19937_64 rng(123);
  Stats s;
  double sc = 0.0, ss = 0.0;
  std::vector<Pose2> out;
  for (int i = 0; i < n; ++i) {
    out.push_back(sampleMotionOdometry(start, d, noise, rng));
    s.mx += out.back().x / n;
    s.my += out.back().y / n;
    sc += std::cos(out.back().theta);
    ss += std::sin(out.back().theta);
  }
  s.mt = std::atan2(ss, sc);
  for (const auto& p : out) {
    s.sx += (p.x - s.mx) * (p.x - s.mx) / n;
    s.sy += (p.y - s.my) * (p.y - s.my) / n;
    const double dt = geometry::wrapAngle(p.theta - s.mt);
    s.st += dt * dt / n;
  }
  s.sx = std::sqrt(s.sx);
  s.sy = std::sqrt(s.sy);
  s.st = std::sqrt(s.st);
  return s;
}

TEST(MotionModel, DecomposeRecomposesTheMotion) {
  const Pose2 a{1.0, 2.0, 0.3};
  const Pose2 b{1.8, 2.5, 1.1};
  const OdometryDelta d = decomposeOdometry(a, b);
  std::mt19937_64 rng(1);
  const Pose2 c = sampleMotionOdometry(a, d, MotionNoise{0, 0, 0, 0}, rng);
  EXPECT_NEAR(c.x, b.x, 1e-12);
  EXPECT_NEAR(c.y, b.y, 1e-12);
  EXPECT_NEAR(c.theta, b.theta, 1e-12);
  // Frame invariance: the same delta applied to another pose gives the same relative motion.
  const Pose2 other{-3.0, 0.5, -2.0};
  const Pose2 moved = sampleMotionOdometry(other, d, MotionNoise{0, 0, 0, 0}, rng);
  const Pose2 rel_ab = geometry::between(a, b);
  const Pose2 rel_o = geometry::between(other, moved);
  EXPECT_NEAR(rel_o.x, rel_ab.x, 1e-12);
  EXPECT_NEAR(rel_o.y, rel_ab.y, 1e-12);
  EXPECT_NEAR(rel_o.theta, rel_ab.theta, 1e-12);
}

TEST(MotionModel, TurnOnTheSpotHasNoInitialRotation) {
  const OdometryDelta d = decomposeOdometry(Pose2{0, 0, 0}, Pose2{0.001, 0.0, 1.0});
  EXPECT_EQ(d.rot1, 0.0);
  EXPECT_NEAR(d.rot2, 1.0, 1e-12);
}

TEST(MotionModel, BackwardMotionIsNotAHalfTurn) {
  const OdometryDelta d = decomposeOdometry(Pose2{0, 0, 0}, Pose2{-0.5, 0.0, 0.0});
  EXPECT_NEAR(std::abs(d.rot1), kPi, 1e-12);
  // Translation noise from rotation (alpha4) would explode if |rot1| = pi counted as a turn.
  const Stats s = sampleMany(Pose2{}, d, MotionNoise{0, 0, 0, 1.0}, 4000);
  EXPECT_LT(s.sx, 1e-6);
  EXPECT_NEAR(s.mx, -0.5, 1e-6);
}

TEST(MotionModel, MeanOfSamplesMatchesTheOdometry) {
  const Pose2 a{0.0, 0.0, 0.2};
  const Pose2 b{0.9, 0.4, 0.7};
  const Stats s =
      sampleMany(a, decomposeOdometry(a, b), MotionNoise{0.005, 0.002, 0.005, 0.002}, 20000);
  EXPECT_NEAR(s.mx, b.x, 0.01);
  EXPECT_NEAR(s.my, b.y, 0.01);
  EXPECT_NEAR(s.mt, b.theta, 0.01);
}

TEST(MotionModel, SpreadGrowsWithEachNoiseParameter) {
  const Pose2 a{0.0, 0.0, 0.0};
  const Pose2 b{1.0, 0.0, 0.5};
  const OdometryDelta d = decomposeOdometry(a, b);
  const MotionNoise base{0.001, 0.001, 0.001, 0.001};
  const Stats s0 = sampleMany(a, d, base, 5000);
  MotionNoise n1 = base;
  n1.alpha1 = 0.1;  // rotation from rotation: heading spread
  EXPECT_GT(sampleMany(a, d, n1, 5000).st, 1.5 * s0.st);
  MotionNoise n2 = base;
  n2.alpha2 = 0.1;  // rotation from translation: heading and lateral spread
  EXPECT_GT(sampleMany(a, d, n2, 5000).st, 1.5 * s0.st);
  EXPECT_GT(sampleMany(a, d, n2, 5000).sy, 1.5 * s0.sy);
  MotionNoise n3 = base;
  n3.alpha3 = 0.1;  // translation from translation: along-track spread
  EXPECT_GT(sampleMany(a, d, n3, 5000).sx, 1.5 * s0.sx);
  MotionNoise n4 = base;
  n4.alpha4 = 0.5;  // translation from rotation
  EXPECT_GT(sampleMany(a, d, n4, 5000).sx, 1.5 * s0.sx);
  // Zero noise: zero spread.
  const Stats z = sampleMany(a, d, MotionNoise{0, 0, 0, 0}, 100);
  EXPECT_LT(z.sx + z.sy + z.st, 1e-9);
  // The along-track std is sqrt(alpha3) * distance for a straight move (AMCL convention).
  const Stats straight =
      sampleMany(a, decomposeOdometry(a, Pose2{2.0, 0, 0}), MotionNoise{0, 0, 0.01, 0}, 20000);
  EXPECT_NEAR(straight.sx, 0.1 * 2.0, 0.01);
}

}  // namespace
}  // namespace p3dx::localization
