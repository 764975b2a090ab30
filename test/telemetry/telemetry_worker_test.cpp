#include "p3dx/telemetry/telemetry_worker.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>

#include "p3dx/telemetry/memory_publisher.hpp"
#include "support/blocking_publisher.hpp"

namespace p3dx::telemetry {
namespace {

p3dx::state_t stateAt(std::int64_t utime) {
  p3dx::state_t s{};
  s.utime = utime;
  return s;
}

using test_support::BlockingPublisher;

class ThrowingPublisher final : public Publisher {
 public:
  bool publish(const std::string&, const void*, std::size_t) override {
    throw std::runtime_error("boom");
  }
};

TEST(TelemetryWorker, PublishesEverySnapshotOnItsChannelInOrder) {
  MemoryPublisher memory;
  TelemetryWorker worker(memory);
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(worker.offer(stateAt(i)));
  p3dx::status_t status{};
  status.mode = p3dx::status_t::MODE_TRACKING;
  EXPECT_TRUE(worker.offer(status));
  EXPECT_TRUE(worker.offer(p3dx::sonar_t{}));
  p3dx::plan_t plan{};
  plan.n = 1;
  plan.t = plan.x = plan.y = plan.theta = plan.v = plan.omega = plan.s = {1.0};
  EXPECT_TRUE(worker.offer(plan));
  ASSERT_TRUE(worker.flush(10.0));

  const auto states = memory.decoded<p3dx::state_t>("P3DX_STATE");
  ASSERT_EQ(states.size(), 10u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(states[i].utime, i);
  ASSERT_EQ(memory.decoded<p3dx::status_t>("P3DX_STATUS").size(), 1u);
  EXPECT_EQ(memory.decoded<p3dx::status_t>("P3DX_STATUS")[0].mode, p3dx::status_t::MODE_TRACKING);
  EXPECT_EQ(memory.count("P3DX_SONAR"), 1u);
  ASSERT_EQ(memory.decoded<p3dx::plan_t>("P3DX_PLAN").size(), 1u);
  EXPECT_EQ(memory.decoded<p3dx::plan_t>("P3DX_PLAN")[0].x[0], 1.0);
  const TelemetryStats stats = worker.stats();
  EXPECT_EQ(stats.offered, 13u);
  EXPECT_EQ(stats.published, 13u);
  EXPECT_EQ(stats.dropped, 0u);
  EXPECT_EQ(stats.errors, 0u);
}

// The daemon stamps with its loop's clock (seconds since boot, or simulated time); LCM's
// convention, and lcm-logger's event times, are microseconds since the Unix epoch.
TEST(TelemetryWorker, TheUtimeOffsetMovesTheLoopsClockToTheUnixEpoch) {
  MemoryPublisher memory;
  TelemetryWorkerOptions options;
  const std::int64_t offset = 1'765'000'000'000'000;  // December 2025, us
  options.utime_offset_us = offset;
  TelemetryWorker worker(memory, options);
  worker.offer(stateAt(900'000'000));  // 900 s after boot
  p3dx::sonar_t sonar{};
  sonar.utime = 900'000'000;
  for (std::int64_t& t : sonar.range_utime) t = -1;  // never read
  sonar.range_utime[3] = 899'950'000;
  worker.offer(sonar);
  p3dx::status_t status{};
  status.utime = 900'000'000;
  worker.offer(status);
  p3dx::plan_t plan{};
  plan.utime = 1;
  worker.offer(plan);
  p3dx::reply_t reply{};
  reply.utime = 1'765'000'000'123'456;  // the wall clock already
  worker.offer(reply);
  ASSERT_TRUE(worker.flush(10.0));

  EXPECT_EQ(memory.decoded<p3dx::state_t>("P3DX_STATE").at(0).utime, offset + 900'000'000);
  const p3dx::sonar_t s = memory.decoded<p3dx::sonar_t>("P3DX_SONAR").at(0);
  EXPECT_EQ(s.utime, offset + 900'000'000);
  EXPECT_EQ(s.range_utime[3], offset + 899'950'000);
  EXPECT_EQ(s.range_utime[0], -1);
  const p3dx::status_t st = memory.decoded<p3dx::status_t>("P3DX_STATUS").at(0);
  EXPECT_EQ(st.utime, offset + 900'000'000);
  EXPECT_EQ(st.loop_clock_offset_us, offset);  // utime - this = the loop's own clock
  EXPECT_EQ(memory.decoded<p3dx::plan_t>("P3DX_PLAN").at(0).utime, offset + 1);
  EXPECT_EQ(memory.decoded<p3dx::reply_t>("P3DX_REPLY").at(0).utime, 1'765'000'000'123'456);
}

TEST(TelemetryWorker, ChannelsCanBeRenamed) {
  MemoryPublisher memory;
  TelemetryWorkerOptions options;
  options.channels.state = "TEST_STATE";
  TelemetryWorker worker(memory, options);
  worker.offer(stateAt(1));
  ASSERT_TRUE(worker.flush(10.0));
  EXPECT_EQ(memory.count("TEST_STATE"), 1u);
  EXPECT_EQ(memory.count("P3DX_STATE"), 0u);
}

TEST(TelemetryWorker, ABlockedPublisherNeverBlocksOfferAndDropsAreCounted) {
  BlockingPublisher blocking;
  TelemetryWorkerOptions options;
  options.capacity = 4;
  TelemetryWorker worker(blocking, options);
  ASSERT_TRUE(worker.offer(stateAt(0)));
  blocking.waitEntered();  // the worker is now stuck inside publish()
  // The queue takes `capacity` more snapshots, then every offer returns false at once.
  int accepted = 0;
  for (int i = 1; i <= 1000; ++i) accepted += worker.offer(stateAt(i)) ? 1 : 0;
  EXPECT_EQ(accepted, 4);
  EXPECT_EQ(worker.dropped(), 996u);
  EXPECT_EQ(worker.stats().offered, 1001u);
  EXPECT_EQ(worker.stats().published, 0u);
  blocking.release();
  ASSERT_TRUE(worker.flush(10.0));
  EXPECT_EQ(worker.stats().published, 5u);
  EXPECT_EQ(worker.dropped(), 996u);
}

TEST(TelemetryWorker, PublishFailuresAreCountedAndDoNotStopTheWorker) {
  MemoryPublisher memory;
  memory.setFailing(true);
  TelemetryWorker worker(memory);
  for (int i = 0; i < 5; ++i) worker.offer(stateAt(i));
  ASSERT_TRUE(worker.flush(10.0));
  EXPECT_EQ(worker.errors(), 5u);
  EXPECT_EQ(memory.size(), 0u);
  memory.setFailing(false);
  worker.offer(stateAt(7));
  ASSERT_TRUE(worker.flush(10.0));
  EXPECT_EQ(memory.size(), 1u);
  EXPECT_EQ(worker.stats().published, 1u);
}

TEST(TelemetryWorker, AThrowingPublisherCountsAnError) {
  ThrowingPublisher throwing;
  TelemetryWorker worker(throwing);
  worker.offer(stateAt(1));
  worker.offer(stateAt(2));
  ASSERT_TRUE(worker.flush(10.0));
  EXPECT_EQ(worker.errors(), 2u);
}

TEST(TelemetryWorker, AnUnencodableSnapshotCountsAnError) {
  MemoryPublisher memory;
  TelemetryWorker worker(memory);
  p3dx::plan_t bad{};
  bad.n = -3;
  worker.offer(bad);
  ASSERT_TRUE(worker.flush(10.0));
  EXPECT_EQ(worker.errors(), 1u);
  EXPECT_EQ(memory.size(), 0u);
}

TEST(TelemetryWorker, StopPublishesWhatIsQueuedThenDrops) {
  MemoryPublisher memory;
  TelemetryWorker worker(memory);
  for (int i = 0; i < 50; ++i) worker.offer(stateAt(i));
  worker.stop();
  EXPECT_EQ(memory.count("P3DX_STATE"), 50u);
  EXPECT_FALSE(worker.offer(stateAt(51)));
  EXPECT_EQ(worker.dropped(), 1u);
  worker.stop();  // idempotent
}

TEST(TelemetryWorker, ZeroCapacityIsRejected) {
  MemoryPublisher memory;
  TelemetryWorkerOptions options;
  options.capacity = 0;
  EXPECT_THROW(TelemetryWorker(memory, options), std::invalid_argument);
}

TEST(TelemetryWorker, ConcurrentProducersLoseNothingWhenTheQueueIsLargeEnough) {
  MemoryPublisher memory;
  TelemetryWorkerOptions options;
  options.capacity = 4000;
  TelemetryWorker worker(memory, options);
  std::thread a([&] {
    for (int i = 0; i < 1000; ++i) worker.offer(stateAt(i));
  });
  std::thread b([&] {
    for (int i = 0; i < 1000; ++i) worker.offer(p3dx::sonar_t{});
  });
  a.join();
  b.join();
  ASSERT_TRUE(worker.flush(30.0));
  EXPECT_EQ(memory.count("P3DX_STATE") + memory.count("P3DX_SONAR") + worker.dropped(), 2000u);
  EXPECT_EQ(worker.dropped(), 0u);
}

}  // namespace
}  // namespace p3dx::telemetry
