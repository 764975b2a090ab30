#include "p3dx/telemetry/lcm_publisher.hpp"

#include <gtest/gtest.h>

#include "p3dx/telemetry/fanout_publisher.hpp"
#include "p3dx/telemetry/memory_publisher.hpp"
#include "p3dx/telemetry/telemetry_worker.hpp"

namespace p3dx::telemetry {
namespace {

// In-process only: memq:// never touches the network.
TEST(LcmPublisher, PublishesThroughMemqToASubscriberOfTheSameInstance) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  std::vector<p3dx::state_t> received;
  struct Handler {
    std::vector<p3dx::state_t>* out;
    void onState(const lcm::ReceiveBuffer*, const std::string& channel, const p3dx::state_t* msg) {
      EXPECT_EQ(channel, "P3DX_STATE");
      out->push_back(*msg);
    }
  } handler{&received};
  lcm.subscribe("P3DX_STATE", &Handler::onState, &handler);

  LcmPublisher publisher(lcm);
  p3dx::state_t state{};
  state.utime = 42;
  state.v_cmd = 0.3;
  ASSERT_TRUE(publisher.publishMessage("P3DX_STATE", state));
  ASSERT_EQ(lcm.handleTimeout(1000), 1);
  ASSERT_EQ(received.size(), 1u);
  EXPECT_EQ(received[0].utime, 42);
  EXPECT_EQ(received[0].v_cmd, 0.3);
}

TEST(LcmPublisher, ThroughTheWorkerOnMemq) {
  lcm::LCM lcm("memq://");
  int count = 0;
  struct Handler {
    int* count;
    void onAny(const lcm::ReceiveBuffer*, const std::string&) { ++*count; }
  } handler{&count};
  lcm.subscribe("P3DX_.*", &Handler::onAny, &handler);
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
  EXPECT_EQ(count, 3);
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
