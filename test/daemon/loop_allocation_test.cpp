// Nothing is allocated in the control loop's cycles: every operator new on the loop's thread is
// counted between its 10th and its 60th read of the robot (a fake robot on a test clock, with
// telemetry, so the state, sonar and status snapshots are built and handed over every cycle).
// The loop's steady state must not reach the allocator, whose locks and page faults are the
// lateness a real-time loop cannot have (docs/daemon.md, "Loop timing").
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "p3dx/daemon/control_loop.hpp"
#include "p3dx/telemetry/memory_publisher.hpp"
#include "p3dx/telemetry/telemetry_worker.hpp"
#include "support/fake_robot.hpp"

namespace {

// Counting is per thread: the telemetry worker and the test's own thread allocate freely.
thread_local bool counting = false;
std::atomic<std::size_t> allocations{0};

void* allocate(std::size_t size) {
  if (counting) allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t size) {
  return allocate(size);
}
void* operator new[](std::size_t size) {
  return allocate(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace p3dx::daemon {
namespace {

TEST(LoopAllocation, TheCyclesAllocateNothing) {
  test::TestClock clock;
  test::FakeRobot robot{clock};
  robot.reads.reserve(100000);  // the fake's own records must not count
  robot.commands.reserve(100000);
  robot.command_times.reserve(100000);
  robot.on_read = [](std::size_t n) {
    if (n == 10) counting = true;
    if (n == 60) counting = false;
  };
  const trajectory::Trajectory reference = test::lineAlongX(200);
  std::atomic<bool> stop{false};
  telemetry::MemoryPublisher publisher;
  telemetry::TelemetryWorker worker(publisher, {4096, {}});
  LoopWiring w;
  w.robot = &robot;
  w.clock = &clock;
  w.reference = &reference;
  w.goal = {7.0, 2.0};
  w.initial_pose = {1.0, 2.0, 0.0};
  w.stop = &stop;
  w.telemetry = &worker;
  const RunSummary s = ControlLoop(w, {}, {}, {}).run();
  counting = false;
  worker.stop();
  ASSERT_GT(s.loop.cycles, 60u);
  EXPECT_EQ(allocations.load(), 0u) << "operator new calls in 50 cycles";

  // The counter counts (a call of the function itself, which no compiler may elide).
  counting = true;
  ::operator delete(::operator new(16));
  counting = false;
  EXPECT_EQ(allocations.load(), 1u);
}

}  // namespace
}  // namespace p3dx::daemon
