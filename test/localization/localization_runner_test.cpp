#include "p3dx/localization/localization_runner.hpp"

#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/localization/odometry_only.hpp"
#include "p3dx/localization/particle_filter.hpp"
#include "synthetic_world.hpp"

namespace p3dx::localization {
namespace {

using geometry::Pose2;

TEST(LocalizationRunner, SynchronousEqualsTheLocalizerItself) {
  const auto grid = testing::corridor(8.0, 1.8);
  const Pose2 start{2.0, 1.9, 0.0};
  ParticleFilter direct(grid, McLParams{}, start, 5);
  LocalizationRunner runner(std::make_unique<ParticleFilter>(grid, McLParams{}, start, 5),
                            RunMode::kSynchronous);
  testing::Drive drive(grid, start, testing::OdometryError{}, 2);
  drive.driveTo(
      6.0, 1.9,
      [&](const Pose2& odom, const SonarArray& s, double t) {
        direct.update(odom, s, t);
        runner.push(LocalizationInput{odom, s, t});
      },
      [](const Pose2&) {});
  const LocalizationSnapshot snap = runner.latest();
  EXPECT_EQ(snap.correction.x, direct.correction().x);
  EXPECT_EQ(snap.correction.theta, direct.correction().theta);
  EXPECT_EQ(snap.estimate.y, direct.estimate().y);
  EXPECT_EQ(snap.filter_updates, direct.filterUpdates());
  EXPECT_GT(snap.filter_updates, 10u);
  EXPECT_DOUBLE_EQ(snap.stamp_s, drive.time());
  const Pose2 later{drive.odom().x + 0.1, drive.odom().y, drive.odom().theta};
  EXPECT_DOUBLE_EQ(runner.worldPose(later).x, geometry::compose(snap.correction, later).x);
}

TEST(LocalizationRunner, ResetsAreAppliedBeforeTheNextUpdateInEitherMode) {
  for (const RunMode mode : {RunMode::kSynchronous, RunMode::kThreaded}) {
    LocalizationRunner runner(std::make_unique<OdometryOnly>(Pose2{1.0, 2.0, 0.0}), mode);
    runner.start();
    EXPECT_FALSE(runner.requestResetTo(Pose2{0.0, 0.0, 0.0}, -1.0, 0.0, 0.0));
    EXPECT_TRUE(runner.requestResetTo(Pose2{5.0, 6.0, 0.5}, 0.1, 0.1, 0.05));
    EXPECT_EQ(runner.latest().health.resets, 0u);  // not before the next input
    // Waits (no timing assertion) until the runner has processed `n` inputs.
    const auto after = [&runner](std::uint64_t n) {
      LocalizationSnapshot snap;
      for (int spin = 0; spin < 200000 && snap.inputs < n; ++spin) {
        snap = runner.latest();
        std::this_thread::yield();
      }
      return snap;
    };
    runner.push(LocalizationInput{Pose2{}, SonarArray{}, 0.1});
    LocalizationSnapshot snap = after(1);
    EXPECT_EQ(snap.health.resets, 1u);
    EXPECT_NEAR(snap.estimate.x, 5.0, 1e-9);
    EXPECT_NEAR(snap.estimate.theta, 0.5, 1e-9);
    runner.requestResetGlobal();  // odometry only cannot: nothing changes
    runner.push(LocalizationInput{Pose2{}, SonarArray{}, 0.2});
    snap = after(2);
    EXPECT_EQ(snap.health.resets, 1u);
    EXPECT_NEAR(snap.estimate.x, 5.0, 1e-9);
    runner.stop();
  }
}

TEST(LocalizationRunner, ThreadedProcessesTheLatestInput) {
  const Pose2 initial{1.0, 2.0, 0.5};
  LocalizationRunner runner(std::make_unique<OdometryOnly>(initial), RunMode::kThreaded);
  EXPECT_LT(runner.latest().stamp_s, 0.0);  // nothing yet
  runner.start();
  runner.start();  // idempotent
  for (int k = 1; k <= 200; ++k) {
    runner.push(LocalizationInput{Pose2{0.01 * k, 0.0, 0.0}, SonarArray{}, 0.1 * k});
  }
  // Wait (no timing assertion) until the worker has seen the last input.
  LocalizationSnapshot snap;
  for (int spin = 0; spin < 200000; ++spin) {
    snap = runner.latest();
    if (snap.stamp_s >= 20.0 - 1e-9) break;
    std::this_thread::yield();
  }
  EXPECT_NEAR(snap.stamp_s, 20.0, 1e-9);
  EXPECT_NEAR(snap.estimate.x, geometry::compose(initial, Pose2{2.0, 0.0, 0.0}).x, 1e-9);
  EXPECT_EQ(snap.inputs + snap.dropped, 200u) << "every input either processed or overwritten";
  runner.stop();
  runner.stop();
}

TEST(LocalizationRunner, ThreadedParticleFilterStopsCleanly) {
  const auto grid = testing::corridor(8.0, 1.8);
  const Pose2 start{2.0, 1.9, 0.0};
  LocalizationRunner runner(std::make_unique<ParticleFilter>(grid, McLParams{}, start, 5),
                            RunMode::kThreaded);
  runner.start();
  testing::Drive drive(grid, start, testing::OdometryError{}, 2);
  drive.driveTo(
      5.0, 1.9,
      [&](const Pose2& odom, const SonarArray& s, double t) {
        runner.push(LocalizationInput{odom, s, t});
        const Pose2 w = runner.worldPose(odom);
        EXPECT_NEAR(w.y, 1.9, 0.3);
      },
      [](const Pose2&) {});
  runner.stop();
  EXPECT_NEAR(runner.localizer().estimate().y, 1.9, 0.1);
}

// The thinned belief reaches the sink once per period of input time: every k-th hypothesis of
// the set (its first and its spread kept), on the updating thread; an odometry-only localizer
// has none, and a cleared sink is not called again.
TEST(LocalizationRunner, TheCloudIsTheBeliefThinnedOncePerPeriod) {
  const auto grid = testing::corridor(8.0, 1.8);
  const Pose2 start{2.0, 1.9, 0.0};
  LocalizationRunner runner(std::make_unique<ParticleFilter>(grid, McLParams{}, start, 5),
                            RunMode::kSynchronous);
  const auto& filter = dynamic_cast<const ParticleFilter&>(runner.localizer());
  std::vector<ParticleCloud> clouds;
  std::vector<std::size_t> set_sizes;
  bool thinned = false;
  runner.setCloudSink(
      [&](const ParticleCloud& c) {
        clouds.push_back(c);
        set_sizes.push_back(filter.particles().size());
        thinned = thinned || filter.particles().size() > ParticleCloud::kCapacity;
        ASSERT_GT(c.count, 0u);
        const Particle& first = filter.particles().front();
        EXPECT_EQ(c.samples[0].x, first.pose.x);
        EXPECT_EQ(c.samples[0].theta, first.pose.theta);
        EXPECT_EQ(c.samples[0].weight, first.weight);
        const Particle& last =
            filter.particles()[(c.count - 1) * filter.particles().size() / c.count];
        EXPECT_EQ(c.samples[c.count - 1].y, last.pose.y);
      },
      1.0);
  testing::Drive drive(grid, start, testing::OdometryError{}, 2);
  drive.driveTo(
      6.0, 1.9,
      [&](const Pose2& odom, const SonarArray& s, double t) {
        runner.push(LocalizationInput{odom, s, t});
      },
      [](const Pose2&) {});
  const double driven_s = drive.time();
  ASSERT_GT(driven_s, 4.0);
  EXPECT_NEAR(static_cast<double>(clouds.size()), driven_s, 1.5);
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    const ParticleCloud& c = clouds[i];
    EXPECT_EQ(c.total, static_cast<int>(set_sizes[i]));
    EXPECT_EQ(c.count, std::min(set_sizes[i], ParticleCloud::kCapacity));
    if (i > 0) {
      EXPECT_GE(c.stamp_s - clouds[i - 1].stamp_s, 1.0 - 1e-9);
    }
  }
  EXPECT_TRUE(thinned) << "the set never had more than kCapacity particles";
  const std::size_t before = clouds.size();
  runner.setCloudSink({}, 1.0);
  runner.push(LocalizationInput{drive.odom(), SonarArray{}, driven_s + 10.0});
  EXPECT_EQ(clouds.size(), before);

  LocalizationRunner odometry(std::make_unique<OdometryOnly>(start), RunMode::kSynchronous);
  int calls = 0;
  odometry.setCloudSink([&calls](const ParticleCloud&) { ++calls; }, 0.1);
  for (int k = 1; k <= 20; ++k) odometry.push(LocalizationInput{Pose2{}, SonarArray{}, 0.1 * k});
  EXPECT_EQ(calls, 0);
}

TEST(LocalizationRunner, RejectsANullLocalizer) {
  EXPECT_THROW(LocalizationRunner(nullptr, RunMode::kSynchronous), std::invalid_argument);
}

}  // namespace
}  // namespace p3dx::localization
