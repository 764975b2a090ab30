#include "p3dx/localization/particle_filter.hpp"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/localization/odometry_only.hpp"
#include "synthetic_world.hpp"

namespace p3dx::localization {
namespace {

using geometry::kPi;
using geometry::Pose2;
using testing::Drive;
using testing::OdometryError;

// Field-like drift: ~2 m over ~110 m (scale 1 %, heading drift, rotation scale 1 %).
OdometryError fieldError() {
  OdometryError e;
  e.scale = 1.01;
  e.rot_scale = 1.01;
  e.drift_per_m = 0.003;
  e.noise_trans = 0.005;
  e.noise_rot = 0.005;
  return e;
}

struct Errors {
  double rms = 0.0;
  double max = 0.0;
  double max_lateral = 0.0;
  double final_err = 0.0;
  int n = 0;
  double sum_sq = 0.0;
  void add(double e) {
    sum_sq += e * e;
    ++n;
    max = std::max(max, e);
    rms = std::sqrt(sum_sq / n);
    final_err = e;
  }
};

TEST(ParticleFilter, StandingRobotDoesNotUpdate) {
  const auto grid = testing::corridor(10.0, 1.8);
  const Pose2 start{2.0, 1.9, 0.0};
  ParticleFilter pf(grid, McLParams{}, start, 7);
  const auto before = pf.particles();
  SonarArray sonar{};
  for (int i = 0; i < 8; ++i) sonar[i] = {0.9, 0.0};
  for (int k = 0; k < 100; ++k) {
    for (auto& s : sonar) s.stamp_s = 0.1 * k;
    pf.update(Pose2{0.01, 0.0, 0.01}, sonar, 0.1 * k);
  }
  EXPECT_EQ(pf.filterUpdates(), 0u);
  ASSERT_EQ(pf.particles().size(), before.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_EQ(pf.particles()[i].pose.x, before[i].pose.x);
  }
  // The estimate follows the odometry between updates.
  EXPECT_NEAR(pf.estimate().x, pf.correction().x + 0.01, 0.02);
}

TEST(ParticleFilter, StraightCorridorLateralErrorBounded) {
  const auto grid = testing::corridor(40.0, 1.8);
  const Pose2 start{2.0, 1.9, 0.0};
  Drive drive(grid, start, fieldError(), 11);
  ParticleFilter pf(grid, McLParams{}, start, 3);
  OdometryOnly odo(start);
  Errors lateral, odo_lateral, heading;
  drive.driveTo(
      39.0, 1.9,
      [&](const Pose2& odom, const SonarArray& s, double t) {
        pf.update(odom, s, t);
        odo.update(odom, s, t);
      },
      [&](const Pose2& truth) {
        lateral.add(std::abs(pf.estimate().y - truth.y));
        odo_lateral.add(std::abs(odo.estimate().y - truth.y));
        heading.add(std::abs(geometry::wrapAngle(pf.estimate().theta - truth.theta)));
      });
  std::printf(
      "corridor: lateral rms %.3f max %.3f (odometry max %.3f), heading max %.3f, "
      "along-track %.3f\n",
      lateral.rms, lateral.max, odo_lateral.max, heading.max, pf.estimate().x - drive.truth().x);
  EXPECT_LT(lateral.max, 0.15);
  EXPECT_LT(lateral.rms, 0.06);
  EXPECT_LT(heading.max, 0.1);
  EXPECT_GT(odo_lateral.max, 3.0 * lateral.max);  // the drift is real and the filter removes it
}

TEST(ParticleFilter, LCorridorAlongTrackErrorShrinksAtTheCorner) {
  const auto grid = testing::lCorridor(25.0, 12.0, 1.8);
  const Pose2 start{2.0, 1.9, 0.0};
  Drive drive(grid, start, fieldError(), 5);
  ParticleFilter pf(grid, McLParams{}, start, 9);
  Errors err;
  double before_corner = 0.0;
  auto feed = [&](const Pose2& odom, const SonarArray& s, double t) { pf.update(odom, s, t); };
  auto track = [&](const Pose2& truth) { err.add(geometry::distance(pf.estimate(), truth)); };
  drive.driveTo(26.9, 1.9, feed, track);
  before_corner = std::abs(pf.estimate().x - drive.truth().x);
  drive.driveTo(26.9, 12.0, feed, track);
  const double after_x = std::abs(pf.estimate().x - drive.truth().x);
  std::printf("L: along-track before corner %.3f, x error after %.3f, rms %.3f max %.3f\n",
              before_corner, after_x, err.rms, err.max);
  EXPECT_LT(after_x, 0.1);
  EXPECT_LT(err.max, 0.3);
  EXPECT_LT(err.rms, 0.12);
}

TEST(ParticleFilter, ConvergesFromAnOffsetInitialPose) {
  // A corridor with door recesses (along-track features) on the left.
  const auto grid = testing::corridor(14.0, 1.8, {3.5, 6.0, 9.0, 12.0});
  const Pose2 truth_start{2.0, 1.9, 0.0};
  // The filter believes the robot 0.3 m off (diagonal) and 10 degrees off.
  const Pose2 believed{2.0 + 0.3 / std::sqrt(2.0), 1.9 + 0.3 / std::sqrt(2.0), 10.0 * kPi / 180.0};
  Drive drive(grid, truth_start, fieldError(), 21);
  McLParams p;
  p.init_std_x = 0.25;
  p.init_std_y = 0.25;
  p.init_std_theta = 0.2;
  ParticleFilter pf(grid, p, believed, 4);
  double err_at_5m = 1e9;
  double max_after_5m = 0.0;
  auto feed = [&](const Pose2& odom, const SonarArray& s, double t) { pf.update(odom, s, t); };
  auto track = [&](const Pose2& truth) {
    const double e = geometry::distance(pf.estimate(), truth);
    if (drive.travelled() >= 5.0) {
      if (err_at_5m > 1e8) err_at_5m = e;
      max_after_5m = std::max(max_after_5m, e);
    }
  };
  drive.driveTo(13.0, 1.9, feed, track);
  std::printf("offset start: error at 5 m %.3f, max after %.3f, final %.3f %.3f %.3f\n", err_at_5m,
              max_after_5m, pf.estimate().x - drive.truth().x, pf.estimate().y - drive.truth().y,
              geometry::wrapAngle(pf.estimate().theta - drive.truth().theta));
  EXPECT_LT(err_at_5m, 0.15);
  EXPECT_LT(max_after_5m, 0.25);
}

TEST(ParticleFilter, DeterministicForASeed) {
  const auto grid = testing::corridor(8.0, 1.8);
  const Pose2 start{2.0, 1.9, 0.0};
  auto run = [&](std::uint64_t seed) {
    Drive drive(grid, start, fieldError(), 1);
    ParticleFilter pf(grid, McLParams{}, start, seed);
    drive.driveTo(
        7.0, 1.9, [&](const Pose2& o, const SonarArray& s, double t) { pf.update(o, s, t); },
        [](const Pose2&) {});
    return pf.estimate();
  };
  const Pose2 a = run(42), b = run(42), c = run(43);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_NE(a.x, c.x);
}

// The end points' pass four or eight a vector (chosen by the CPU) gives the two-lane path's
// bits: the same particles after a drive, weight for weight (on a CPU without AVX2 or AVX-512
// the wider filters take the narrower path and this compares it with itself).
TEST(ParticleFilter, TheVectorPathsGiveTheSameParticles) {
  const auto grid = testing::corridor(8.0, 1.8);
  const Pose2 start{2.0, 1.9, 0.0};
  using Path = ParticleFilter::VectorPath;
  ParticleFilter narrow(grid, McLParams{}, start, 7);
  ParticleFilter avx2(grid, McLParams{}, start, 7);
  ParticleFilter widest(grid, McLParams{}, start, 7);
  narrow.limitVectorPath(Path::kTwoLanes);
  avx2.limitVectorPath(Path::kAvx2);
  Drive drive(grid, start, fieldError(), 1);
  drive.driveTo(
      7.0, 1.9,
      [&](const Pose2& o, const SonarArray& s, double t) {
        narrow.update(o, s, t);
        avx2.update(o, s, t);
        widest.update(o, s, t);
      },
      [](const Pose2&) {});
  ASSERT_GT(narrow.resamplings(), 0u);
  for (const ParticleFilter* other : {&avx2, &widest}) {
    ASSERT_EQ(other->particles().size(), narrow.particles().size());
    for (std::size_t i = 0; i < narrow.particles().size(); ++i) {
      const Particle& a = narrow.particles()[i];
      const Particle& b = other->particles()[i];
      ASSERT_EQ(a.pose.x, b.pose.x) << "particle " << i;
      ASSERT_EQ(a.pose.y, b.pose.y) << "particle " << i;
      ASSERT_EQ(a.pose.theta, b.pose.theta) << "particle " << i;
      ASSERT_EQ(a.weight, b.weight) << "particle " << i;
    }
  }
}

TEST(ParticleFilter, RobustToPeopleAndSpecularMisses) {
  const auto grid = testing::corridor(30.0, 1.8, {6.0, 12.0, 20.0});
  const Pose2 start{2.0, 1.9, 0.0};
  Drive drive(grid, start, fieldError(), 13);
  drive.clutter_probability = 0.15;  // people walking by: spurious short echoes
  drive.caster.specular_deg = 45.0;  // many oblique misses
  ParticleFilter pf(grid, McLParams{}, start, 8);
  Errors err;
  drive.driveTo(
      29.0, 1.9, [&](const Pose2& o, const SonarArray& s, double t) { pf.update(o, s, t); },
      [&](const Pose2& truth) { err.add(std::abs(pf.estimate().y - truth.y)); });
  std::printf("clutter: lateral rms %.3f max %.3f\n", err.rms, err.max);
  EXPECT_LT(err.max, 0.2);
}

// A reading the map cannot explain (a person 1 m ahead, 0.85 m before the end wall) that only a
// minority of the particles explain (those 0.6 m or more too far along): beam skipping leaves it
// out, exactly as if the sonar had heard no echo; without it, it moves the weights towards them.
TEST(ParticleFilter, BeamSkippingLeavesOutWhatFewParticlesExplain) {
  const auto grid = testing::corridor(10.0, 4.0);  // a hall, free x in [1, 11], y in [1, 5]
  const Pose2 start{9.0, 3.0, 0.0};
  auto run = [&](bool skip, bool person) {
    McLParams p;
    p.beam_skip = skip;
    p.init_std_x = 0.3;
    auto pf = std::make_unique<ParticleFilter>(grid, p, start, 5);
    SonarArray sonar{};
    for (int i = 0; i < robot::kNumFrontSonars; ++i) {
      const bool front = i == 3 || i == 4;  // the two sonars at +-10 degrees
      const bool side = i == 0 || i == 7;   // +-90 degrees: the side walls, 2 m away
      sonar[i] = {side ? 2.0 - 0.136 : front && person ? 1.0 : robot::kSonarMaxRange, 0.1};
    }
    pf->update(Pose2{0.06, 0.0, 0.0}, sonar, 0.1);
    return pf;
  };
  const auto skip_person = run(true, true);
  const auto skip_none = run(true, false);
  const auto all_person = run(false, true);
  EXPECT_GT(skip_person->beamsSkipped(), 0u);
  EXPECT_EQ(skip_none->beamsSkipped(), 0u);
  EXPECT_EQ(all_person->beamsSkipped(), 0u);
  const auto& a = skip_person->particles();
  const auto& b = skip_none->particles();
  const auto& c = all_person->particles();
  ASSERT_EQ(a.size(), b.size());
  double max_diff = 0.0, max_diff_unskipped = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    max_diff = std::max(
        {max_diff, std::abs(a[i].weight - b[i].weight), geometry::distance(a[i].pose, b[i].pose)});
    max_diff_unskipped = std::max({max_diff_unskipped, std::abs(c[i].weight - b[i].weight),
                                   geometry::distance(c[i].pose, b[i].pose)});
  }
  EXPECT_EQ(max_diff, 0.0);
  EXPECT_GT(max_diff_unskipped, 1e-4);
}

TEST(ParticleFilter, StaleAndNoEchoReadingsCarryNoWeight) {
  const auto grid = testing::corridor(10.0, 1.8);
  const Pose2 start{2.0, 1.9, 0.0};
  ParticleFilter pf(grid, McLParams{}, start, 7);
  SonarArray sonar{};
  for (int k = 1; k <= 20; ++k) {
    const double t = 0.1 * k;
    for (int i = 0; i < 8; ++i) {
      // Even sonars: an echo taken a second ago (stale); odd ones: fresh, no echo.
      sonar[i] = i % 2 == 0 ? robot::SonarReading{0.5, t - 1.0}
                            : robot::SonarReading{robot::kSonarMaxRange, t};
    }
    pf.update(Pose2{0.06 * k, 0.0, 0.0}, sonar, t);
  }
  EXPECT_EQ(pf.filterUpdates(), 20u);
  EXPECT_EQ(pf.resamplings(), 0u);
  // No measurement was applied: the weights are still uniform.
  EXPECT_NEAR(pf.spread().n_eff, static_cast<double>(pf.particles().size()), 1e-6);
}

TEST(ParticleFilter, EachReadingIsUsedOnce) {
  const auto grid = testing::corridor(10.0, 1.8);
  const Pose2 start{2.0, 1.9, 0.0};
  ParticleFilter pf(grid, McLParams{}, start, 7);
  SonarArray sonar{};
  for (int i = 0; i < 8; ++i) sonar[i] = {0.9, 0.05};  // one set of readings, never renewed
  pf.update(Pose2{0.06, 0.0, 0.0}, sonar, 0.1);
  const double n_eff_first = pf.spread().n_eff;
  EXPECT_LT(n_eff_first, static_cast<double>(pf.particles().size()));
  const auto resamplings = pf.resamplings();
  pf.update(Pose2{0.12, 0.0, 0.0}, sonar, 0.2);
  // The second update saw no new reading: weights unchanged (only moved), no resampling.
  EXPECT_EQ(pf.resamplings(), resamplings);
  EXPECT_NEAR(pf.spread().n_eff, n_eff_first, 1e-6 * n_eff_first);
}

TEST(ParticleFilter, KldAdaptsTheParticleCount) {
  const auto grid = testing::corridor(20.0, 1.8, {5.0, 9.0, 13.0});
  const Pose2 start{2.0, 1.9, 0.0};
  McLParams p;
  p.kld = true;
  p.num_particles = 1000;
  p.min_particles = 100;
  p.max_particles = 1000;
  p.init_std_x = 0.3;
  p.init_std_y = 0.3;
  p.init_std_theta = 0.2;
  Drive drive(grid, start, fieldError(), 3);
  ParticleFilter pf(grid, p, start, 12);
  Errors err;
  drive.driveTo(
      18.0, 1.9, [&](const Pose2& o, const SonarArray& s, double t) { pf.update(o, s, t); },
      [&](const Pose2& truth) {
        if (drive.travelled() > 5.0) err.add(geometry::distance(pf.estimate(), truth));
      });
  std::printf("kld: %zu particles at the end, error max %.3f\n", pf.particles().size(), err.max);
  EXPECT_GT(pf.resamplings(), 0u);
  EXPECT_LT(pf.particles().size(), 1000u);  // converged: fewer particles needed
  EXPECT_GE(pf.particles().size(), 100u);
  EXPECT_LT(err.max, 0.25);
}

TEST(ParticleFilter, OdometryOnlyIsTheIdentity) {
  const Pose2 initial{3.0, -1.0, 0.5};
  OdometryOnly odo(initial);
  odo.update(Pose2{1.0, 2.0, 0.3}, SonarArray{}, 0.0);
  const Pose2 expected = geometry::compose(initial, Pose2{1.0, 2.0, 0.3});
  EXPECT_DOUBLE_EQ(odo.estimate().x, expected.x);
  EXPECT_DOUBLE_EQ(odo.estimate().y, expected.y);
  EXPECT_DOUBLE_EQ(odo.estimate().theta, expected.theta);
  EXPECT_DOUBLE_EQ(odo.correction().x, initial.x);
  EXPECT_EQ(odo.name(), "odometry");
}

// A filter that believes the robot `offset` m further along the door corridor than it is.
struct Displaced {
  double min_ratio = 1.0;
  bool was_unsure = false;  // uncertain or lost at some update
  double final_error = 0.0;
  Health health;
};
Displaced driveDisplaced(double offset, const McLParams& p, std::uint64_t seed) {
  const auto grid = testing::corridor(20.0, 1.8, {3.5, 6.0, 9.0, 12.0, 13.5, 17.0});
  const Pose2 truth_start{2.0, 1.9, 0.0};
  Drive drive(grid, truth_start, fieldError(), seed);
  ParticleFilter pf(grid, p, Pose2{2.0 + offset, 1.9, 0.0}, seed);
  Displaced d;
  drive.driveTo(
      19.0, 1.9,
      [&](const Pose2& odom, const SonarArray& s, double t) {
        pf.update(odom, s, t);
        d.min_ratio = std::min(d.min_ratio, pf.health().ratio);
        d.was_unsure = d.was_unsure || pf.health().confidence != Confidence::kLocalized;
      },
      [](const Pose2&) {});
  d.final_error = geometry::distance(pf.estimate(), drive.truth());
  d.health = pf.health();
  return d;
}

TEST(ParticleFilter, HealthIsLocalizedOnTrackAndFallsWhenTheReadingsStopFitting) {
  McLParams no_check;  // the health on its own (the path check would find the robot again)
  no_check.path_check = false;
  const Displaced good = driveDisplaced(0.0, no_check, 3);
  EXPECT_FALSE(good.was_unsure);
  EXPECT_GT(good.min_ratio, 0.6);
  EXPECT_EQ(good.health.confidence, Confidence::kLocalized);
  EXPECT_GT(good.health.likelihood, 0.3);
  EXPECT_LT(good.final_error, 0.15);
  // Believed 2.5 m ahead, no recovery: the door recesses do not fit, the filter says so.
  const Displaced bad = driveDisplaced(2.5, no_check, 3);
  std::printf("on track: min ratio %.2f; 2.5 m off: min ratio %.2f, final error %.2f\n",
              good.min_ratio, bad.min_ratio, bad.final_error);
  EXPECT_TRUE(bad.was_unsure);
  EXPECT_LT(bad.min_ratio, 0.5);
  EXPECT_GT(bad.final_error, 1.0);
  EXPECT_EQ(bad.health.injected, 0u);  // recovery is off by default
}

// The robot 2.5 m (or `offset`) from where the filter believes it in the door corridor, heading
// the other way, after a few metres on the wrong belief: a sweep (turning on the spot) finds it.
struct Swept {
  bool found = false;    // the estimate within 0.3 m and 10 deg of the truth after the sweep
  double error = 0.0;    // m, then
  double moved = 0.0;    // m, how far the sweep moved the estimate
  double after_m = 0.0;  // error after driving 4 m on from there
  Health health;
};
Swept sweepDisplaced(double offset, double turned, const McLParams& p, std::uint64_t seed) {
  const auto grid = testing::corridor(20.0, 1.8, {3.5, 6.0, 9.0, 12.0, 13.5, 17.0});
  Drive drive(grid, Pose2{7.0, 1.9, turned}, fieldError(), seed);
  ParticleFilter pf(grid, p, Pose2{7.0 + offset, 1.9, 0.0}, seed);
  const auto feed = [&](const Pose2& odom, const SonarArray& s, double t) {
    pf.update(odom, s, t);
  };
  const double ahead = std::cos(turned) > 0.0 ? 2.0 : -2.0;
  drive.driveTo(7.0 + ahead, 1.9, feed, [](const Pose2&) {});
  EXPECT_TRUE(pf.startSweep());
  EXPECT_TRUE(pf.health().sweeping);
  const std::uint64_t sweeps = pf.health().sweeps;
  drive.turn(1.25 * p.sweep_turn, 0.5, feed);
  Swept w;
  w.health = pf.health();
  EXPECT_EQ(w.health.sweeps, sweeps + 1);
  EXPECT_FALSE(w.health.sweeping);
  w.error = geometry::distance(pf.estimate(), drive.truth());
  w.found = w.error < 0.3 &&
            std::abs(geometry::wrapAngle(pf.estimate().theta - drive.truth().theta)) < 0.17;
  w.moved = w.health.sweep_moved;
  drive.driveTo(drive.truth().x + (drive.truth().x < 10.0 ? 4.0 : -4.0), 1.9, feed,
                [](const Pose2&) {});
  w.after_m = geometry::distance(pf.estimate(), drive.truth());
  return w;
}

TEST(ParticleFilter, SweepFindsTheRobotAgainInADoorCorridor) {
  // 2.5 m off and heading the same way, then 4 m off and turned round: 10 seeds each.
  int found = 0, found_turned = 0, at_once = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const Swept a = sweepDisplaced(2.5, 0.0, McLParams{}, seed);
    const Swept b = sweepDisplaced(4.0, kPi, McLParams{}, seed);
    std::printf(
        "seed %llu: 2.5 m off: error %.2f m (moved %.2f), 4 m on %.2f; 4 m off, turned: "
        "error %.2f m (moved %.2f), 4 m on %.2f\n",
        static_cast<unsigned long long>(seed), a.error, a.moved, a.after_m, b.error, b.moved,
        b.after_m);
    // Found: right after the sweep, or (several places alike: hypotheses kept) once it drove on.
    found += a.after_m < 0.2 ? 1 : 0;
    found_turned += b.after_m < 0.2 ? 1 : 0;
    at_once += a.found ? 1 : 0;
  }
  EXPECT_GE(found, 9);
  EXPECT_GE(found_turned, 9);
  EXPECT_GE(at_once, 7);
}

TEST(ParticleFilter, SweepKeepsAGoodBelief) {
  // On track, a sweep keeps the estimate where it is.
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Swept w = sweepDisplaced(0.0, 0.0, McLParams{}, seed);
    EXPECT_TRUE(w.found) << "seed " << seed << ": error " << w.error;
    EXPECT_LT(w.moved, 0.5) << "seed " << seed;
    EXPECT_EQ(w.health.confidence, Confidence::kLocalized) << "seed " << seed;
  }
}

// The robot carried 4 m back along the door corridor while driving: the odometry does not see
// it, the belief goes on from where it was. The path check finds it again within a few metres.
struct Carried {
  double final_error = 0.0;
  double found_after_m = -1.0;  // driven after the carry until the estimate is within 0.3 m
  Health health;
};
Carried driveCarried(double carry, const McLParams& p, std::uint64_t seed) {
  const auto grid = testing::corridor(20.0, 1.8, {3.5, 6.0, 9.0, 12.0, 13.5, 17.0});
  Drive drive(grid, Pose2{2.0, 1.9, 0.0}, fieldError(), seed);
  ParticleFilter pf(grid, p, Pose2{2.0, 1.9, 0.0}, seed);
  const auto feed = [&](const Pose2& odom, const SonarArray& s, double t) {
    pf.update(odom, s, t);
  };
  drive.driveTo(10.0, 1.9, feed, [](const Pose2&) {});
  drive.carry(Pose2{10.0 - carry, 1.9, 0.0});
  Carried c;
  const double from = drive.travelled();
  drive.driveTo(19.0, 1.9, feed, [&](const Pose2& truth) {
    if (c.found_after_m < 0.0 && geometry::distance(pf.estimate(), truth) < 0.3) {
      c.found_after_m = drive.travelled() - from;
    }
  });
  c.final_error = geometry::distance(pf.estimate(), drive.truth());
  c.health = pf.health();
  return c;
}

TEST(ParticleFilter, PathCheckFindsACarriedRobotAndKeepsAGoodBelief) {
  McLParams on;
  on.path_check = true;
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const Carried c = driveCarried(4.0, on, seed);
    std::printf(
        "seed %llu: carried 4 m: found after %.1f m, final error %.2f m, %llu of %llu "
        "checks relocalized\n",
        static_cast<unsigned long long>(seed), c.found_after_m, c.final_error,
        static_cast<unsigned long long>(c.health.path_relocalizations),
        static_cast<unsigned long long>(c.health.path_checks));
    found += c.final_error < 0.2 && c.health.path_relocalizations >= 1 ? 1 : 0;
  }
  EXPECT_GE(found, 9);
  // Without the check the belief stays 4 m off; on track, no check throws the belief away.
  McLParams off;
  off.path_check = false;
  EXPECT_GT(driveCarried(4.0, off, 1).final_error, 1.0);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Carried c = driveCarried(0.0, on, seed);
    EXPECT_GT(c.health.path_checks, 5u) << "seed " << seed;
    EXPECT_EQ(c.health.path_relocalizations, 0u) << "seed " << seed;
    EXPECT_LT(c.health.path_margin, 0.0) << "seed " << seed;
    EXPECT_LT(c.final_error, 0.15) << "seed " << seed;
  }
}

// The same particles, bit for bit.
bool sameParticles(const ParticleFilter& a, const ParticleFilter& b) {
  if (a.particles().size() != b.particles().size()) return false;
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    const Particle &p = a.particles()[i], &q = b.particles()[i];
    if (p.pose.x != q.pose.x || p.pose.y != q.pose.y || p.pose.theta != q.pose.theta ||
        p.weight != q.weight) {
      return false;
    }
  }
  return true;
}

// The path check beside the updates (McLParams::path_check_delay) and inside them: the same
// inputs, the same particles until a check relocalizes; then the one beside re-initialises its
// belief the delay later, on the same hypotheses carried on by the odometry, and finds the robot.
TEST(ParticleFilter, ThePathCheckBesideTheUpdatesDecidesAsTheSynchronousOne) {
  const auto grid = testing::corridor(20.0, 1.8, {3.5, 6.0, 9.0, 12.0, 13.5, 17.0});
  for (const double carry : {0.0, 4.0}) {
    SCOPED_TRACE("carried " + std::to_string(carry) + " m");
    McLParams inline_check;
    inline_check.path_check_delay = 0.0;
    McLParams beside;
    beside.path_check_delay = 0.5;  // 5 updates of the drive (one every 100 ms)
    Drive drive(grid, Pose2{2.0, 1.9, 0.0}, fieldError(), 1);
    ParticleFilter sync(grid, inline_check, Pose2{2.0, 1.9, 0.0}, 1);
    ParticleFilter async(grid, beside, Pose2{2.0, 1.9, 0.0}, 1);
    int feeds = 0, sync_relocalized_at = -1, async_relocalized_at = -1, differ_at = -1;
    const auto feed = [&](const Pose2& odom, const SonarArray& s, double t) {
      sync.update(odom, s, t);
      async.update(odom, s, t);
      ++feeds;
      if (sync_relocalized_at < 0 && sync.health().path_relocalizations > 0) {
        sync_relocalized_at = feeds;
      }
      if (async_relocalized_at < 0 && async.health().path_relocalizations > 0) {
        async_relocalized_at = feeds;
      }
      if (differ_at < 0 && !sameParticles(sync, async)) differ_at = feeds;
    };
    drive.driveTo(10.0, 1.9, feed, [](const Pose2&) {});
    drive.carry(Pose2{10.0 - carry, 1.9, 0.0});
    drive.driveTo(19.0, 1.9, feed, [](const Pose2&) {});
    EXPECT_GT(async.health().path_checks, 5u);
    EXPECT_GE(async.health().path_checks + 1, sync.health().path_checks);  // one still running
    if (carry == 0.0) {
      EXPECT_EQ(differ_at, -1);  // no relocalization: the checks change no particle
      EXPECT_EQ(sync.health().path_relocalizations, 0u);
      EXPECT_EQ(async.health().path_relocalizations, 0u);
      EXPECT_EQ(sync.health().path_searches, async.health().path_searches);
      continue;
    }
    ASSERT_GT(sync_relocalized_at, 0);
    EXPECT_EQ(differ_at, sync_relocalized_at);
    // 0.5 s of input time on: 5 updates, or 6 (the drive's clock sums its 10 ms steps).
    EXPECT_GE(async_relocalized_at, sync_relocalized_at + 5);
    EXPECT_LE(async_relocalized_at, sync_relocalized_at + 6);
    EXPECT_LT(geometry::distance(sync.estimate(), drive.truth()), 0.2);
    EXPECT_LT(geometry::distance(async.estimate(), drive.truth()), 0.2);
  }
}

// What the check beside the updates decides does not depend on when its thread ran: a delay of
// one update (its result waited for at nearly every check) with two threads competing for the
// cores gives the particles of the same run alone, bit for bit, and of copies and moves made
// while a check runs.
TEST(ParticleFilter, ThePathCheckBesideTheUpdatesIsDeterministic) {
  const auto grid = testing::corridor(20.0, 1.8, {3.5, 6.0, 9.0, 12.0, 13.5, 17.0});
  McLParams p;
  p.path_check_delay = 0.05;
  const auto run = [&](bool loaded, bool copy) {
    std::atomic<bool> stop{false};
    std::vector<std::thread> load;
    for (int k = 0; loaded && k < 2; ++k) {
      load.emplace_back([&stop] {
        volatile double x = 0.0;
        while (!stop.load(std::memory_order_relaxed)) x = x + 1.0;
      });
    }
    Drive drive(grid, Pose2{2.0, 1.9, 0.0}, fieldError(), 2);
    ParticleFilter pf(grid, p, Pose2{2.0, 1.9, 0.0}, 2);
    int feeds = 0;
    const auto feed = [&](const Pose2& odom, const SonarArray& s, double t) {
      pf.update(odom, s, t);
      if (copy && ++feeds % 3 == 0) {  // a check may be running: copy, move
        ParticleFilter copied = pf;
        pf = std::move(copied);
      }
    };
    drive.driveTo(10.0, 1.9, feed, [](const Pose2&) {});
    drive.carry(Pose2{6.0, 1.9, 0.0});
    drive.driveTo(19.0, 1.9, feed, [](const Pose2&) {});
    stop = true;
    for (auto& t : load) t.join();
    return pf;
  };
  const ParticleFilter alone = run(false, false);
  EXPECT_GE(alone.health().path_relocalizations, 1u);
  EXPECT_TRUE(sameParticles(alone, run(true, false)));
  EXPECT_TRUE(sameParticles(alone, run(false, true)));
}

TEST(ParticleFilter, ResetGlobalAndResetTo) {
  const auto grid = testing::corridor(20.0, 1.8, {3.5, 6.0, 9.0, 12.0, 13.5, 17.0});
  McLParams p;
  p.global_particles = 3000;
  ParticleFilter pf(grid, p, Pose2{2.0, 1.9, 0.0}, 5);
  ASSERT_TRUE(pf.resetGlobal());
  EXPECT_EQ(pf.particles().size(), 3000u);
  double min_x = 1e9, max_x = -1e9;
  for (const Particle& q : pf.particles()) {
    EXPECT_TRUE(pf.field().isFreeAt(q.pose.x, q.pose.y));
    min_x = std::min(min_x, q.pose.x);
    max_x = std::max(max_x, q.pose.x);
  }
  EXPECT_GT(max_x - min_x, 15.0);  // over the whole corridor
  EXPECT_EQ(pf.health().confidence, Confidence::kLost);
  EXPECT_EQ(pf.health().resets, 1u);
  // A pose: back to the configured set around it.
  EXPECT_FALSE(pf.resetTo(Pose2{std::nan(""), 1.0, 0.0}, 0.1, 0.1, 0.1));
  EXPECT_FALSE(pf.resetTo(Pose2{5.0, 1.9, 0.0}, -0.1, 0.1, 0.1));
  EXPECT_EQ(pf.health().resets, 1u);
  ASSERT_TRUE(pf.resetTo(Pose2{5.0, 1.9, 0.3}, 0.05, 0.05, 0.02));
  EXPECT_EQ(pf.particles().size(), static_cast<std::size_t>(p.num_particles));
  EXPECT_NEAR(pf.estimate().x, 5.0, 0.05);
  EXPECT_NEAR(pf.estimate().theta, 0.3, 0.02);
  EXPECT_EQ(pf.health().confidence, Confidence::kLocalized);
  EXPECT_EQ(pf.health().resets, 2u);
  // Odometry only: a reset moves the correction, a global one it cannot do.
  OdometryOnly odo(Pose2{});
  odo.update(Pose2{1.0, 0.0, 0.0}, SonarArray{}, 0.0);
  EXPECT_TRUE(odo.resetTo(Pose2{4.0, 2.0, 0.0}, 0.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(odo.estimate().x, 4.0);
  EXPECT_FALSE(odo.resetGlobal());
}

// validate(p) throws, naming each of `words`.
void expectRefusedNaming(const McLParams& p, std::initializer_list<const char*> words) {
  try {
    validate(p);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    for (const char* w : words) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << w;
  }
}

TEST(ParticleFilter, ValidateNamesTheBadField) {
  McLParams p;
  p.num_particles = 0;
  expectRefusedNaming(p, {"num_particles"});
  p = McLParams{};
  p.cone_rays = 12;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = McLParams{};
  p.recovery_alpha_slow = 0.1;
  p.recovery_alpha_fast = 0.05;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = McLParams{};
  p.confidence.lost_weight = 0.9;
  expectRefusedNaming(p, {"confidence", "lost_weight"});
  p = McLParams{};
  p.path_check_delay = -0.1;
  expectRefusedNaming(p, {"path_check_delay"});
  p = McLParams{};
  p.z_rand = 0.0;
  EXPECT_THROW(ParticleFilter(testing::corridor(4.0, 1.8), p, Pose2{}, 1), std::invalid_argument);
}

}  // namespace
}  // namespace p3dx::localization
