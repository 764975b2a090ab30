#include "p3dx/localization/background_job.hpp"

#include <atomic>
#include <chrono>
#include <future>
#include <stdexcept>
#include <thread>
#include <utility>

#include <gtest/gtest.h>

namespace p3dx::localization {
namespace {

using namespace std::chrono_literals;

TEST(BackgroundJob, RunsTheJobOnItsOwnThreadAndHandsItsEffectsOverAtWait) {
  BackgroundJob job;
  EXPECT_FALSE(job.busy());
  EXPECT_EQ(job.wait(), 0.0);  // none started
  int value = 0;
  std::thread::id ran_on;
  job.start([&] {
    value = 42;
    ran_on = std::this_thread::get_id();
  });
  EXPECT_TRUE(job.busy());
  job.wait();
  EXPECT_FALSE(job.busy());
  EXPECT_EQ(value, 42);
  EXPECT_NE(ran_on, std::this_thread::get_id());
  // The same thread for the next job; a job started while one runs waits for it first.
  std::thread::id second_on;
  std::atomic<int> order{0};
  job.start([&] {
    std::this_thread::sleep_for(20ms);
    order = 1;
  });
  job.start([&] {
    second_on = std::this_thread::get_id();
    if (order == 1) order = 2;
  });
  job.wait();
  EXPECT_EQ(order, 2);
  EXPECT_EQ(second_on, ran_on);
}

TEST(BackgroundJob, WaitReportsTheTimeItWaited) {
  BackgroundJob job;
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  job.start([released] { released.wait(); });
  // Released 100 ms on: the wait below begins long before.
  std::thread releaser([&] {
    std::this_thread::sleep_for(100ms);
    release.set_value();
  });
  EXPECT_GT(job.wait(), 0.0);
  releaser.join();
}

TEST(BackgroundJob, WaitRethrowsWhatTheJobThrew) {
  BackgroundJob job;
  job.start([] { throw std::runtime_error("job failed"); });
  EXPECT_THROW(job.wait(), std::runtime_error);
  bool ran = false;
  job.start([&] { ran = true; });  // the thread goes on
  EXPECT_NO_THROW(job.wait());
  EXPECT_TRUE(ran);
}

TEST(BackgroundJob, CopiesMovesAndTheDestructorWaitForTheJob) {
  std::atomic<bool> done{false};
  const auto slow = [&done] {
    std::this_thread::sleep_for(30ms);
    done = true;
  };
  {
    BackgroundJob job;
    job.start(slow);
  }  // destroyed with its job running
  EXPECT_TRUE(done);
  done = false;
  BackgroundJob source;
  source.start(slow);
  const BackgroundJob copy(source);
  EXPECT_TRUE(done);
  EXPECT_FALSE(copy.busy());
  done = false;
  source.start(slow);
  BackgroundJob moved(std::move(source));
  EXPECT_TRUE(done);
  EXPECT_FALSE(source.busy());  // NOLINT(bugprone-use-after-move): moved from, defined state
  EXPECT_EQ(moved.wait(), 0.0);
  done = false;
  BackgroundJob target;
  target.start([] {});
  moved.start(slow);
  target = std::move(moved);
  EXPECT_TRUE(done);
  int value = 0;
  target.start([&] { value = 7; });  // the thread it took
  target.wait();
  EXPECT_EQ(value, 7);
}

}  // namespace
}  // namespace p3dx::localization
