#include "p3dx/telemetry/lcm_publisher.hpp"

#include <gtest/gtest.h>

#include "p3dx/telemetry/fanout_publisher.hpp"
#include "p3dx/telemetry/lcm_subscriber.hpp"
#include "p3dx/telemetry/memory_publisher.hpp"
#include "p3dx/telemetry/telemetry_worker.hpp"

namespace p3dx::telemetry {
namespace {

// In-process only: memq:// never touches the network.
TEST(LcmPublisher, PublishesThroughMemqToASubscriberOfTheSameInstance) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  LcmRecorder recorder(lcm, "P3DX_STATE");
  LcmPublisher publisher(lcm);
  p3dx::state_t state{};
  state.utime = 42;
  state.v_cmd = 0.3;
  ASSERT_TRUE(publisher.publishMessage("P3DX_STATE", state));
  ASSERT_TRUE(publisher.publishMessage("P3DX_OTHER", state));  // not subscribed
  ASSERT_EQ(lcm.handleTimeout(1000), 1);
  while (lcm.handleTimeout(0) > 0) {
  }
  const auto received = recorder.received().decoded<p3dx::state_t>("P3DX_STATE");
  ASSERT_EQ(received.size(), 1u);
  EXPECT_EQ(received[0].utime, 42);
  EXPECT_EQ(received[0].v_cmd, 0.3);
  EXPECT_EQ(recorder.received().size(), 1u);
}

TEST(LcmPublisher, ThroughTheWorkerOnMemq) {
  lcm::LCM lcm("memq://");
  LcmRecorder recorder(lcm, "P3DX_.*");
  LcmPublisher publisher(lcm);
  {
    TelemetryWorker worker(publisher);
    worker.offer(p3dx::state_t{});
    worker.offer(p3dx::sonar_t{});
    worker.offer(p3dx::status_t{});
    ASSERT_TRUE(worker.flush(10.0));
    EXPECT_EQ(worker.stats().published, 3u);
  }
  while (lcm.handleTimeout(0) > 0) {
  }
  EXPECT_EQ(recorder.received().count("P3DX_STATE"), 1u);
  EXPECT_EQ(recorder.received().count("P3DX_SONAR"), 1u);
  EXPECT_EQ(recorder.received().count("P3DX_STATUS"), 1u);
}

TEST(LcmSubscription, UnsubscribesOnDestruction) {
  lcm::LCM lcm("memq://");
  int count = 0;
  {
    LcmSubscription sub(
        lcm, ".*",
        [&count](const std::string&, const void*, std::size_t, std::int64_t) { ++count; });
    const std::uint8_t b[1] = {0};
    lcm.publish("A", b, 1);
    while (lcm.handleTimeout(0) > 0) {
    }
  }
  const std::uint8_t b[1] = {0};
  lcm.publish("A", b, 1);
  while (lcm.handleTimeout(0) > 0) {
  }
  EXPECT_EQ(count, 1);
}

TEST(LcmPublisher, BadUrlThrowsNamingIt) {
  try {
    LcmPublisher publisher("bogus://nothing");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bogus://nothing"), std::string::npos);
  }
}

TEST(FanoutPublisher, ForwardsToEveryChildAndReportsAnyFailure) {
  auto a = std::make_unique<MemoryPublisher>();
  auto b = std::make_unique<MemoryPublisher>();
  MemoryPublisher* pa = a.get();
  MemoryPublisher* pb = b.get();
  FanoutPublisher fanout;
  fanout.add(std::move(a));
  fanout.add(std::move(b));
  EXPECT_TRUE(fanout.publishMessage("P3DX_STATE", p3dx::state_t{}));
  pa->setFailing(true);
  EXPECT_FALSE(fanout.publishMessage("P3DX_STATE", p3dx::state_t{}));
  EXPECT_EQ(pa->size(), 1u);
  EXPECT_EQ(pb->size(), 2u);  // still forwarded after the first child failed
  EXPECT_THROW(fanout.add(nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace p3dx::telemetry
