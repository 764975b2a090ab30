#include "p3dx/localization/background_job.hpp"

#include <chrono>
#include <utility>

namespace p3dx::localization {

BackgroundJob::~BackgroundJob() {
  shutDown();
}

BackgroundJob::BackgroundJob(const BackgroundJob& other) {
  other.settle();
}

BackgroundJob& BackgroundJob::operator=(const BackgroundJob& other) {
  if (this != &other) {
    settle();
    other.settle();
  }
  return *this;
}

BackgroundJob::BackgroundJob(BackgroundJob&& other) noexcept {
  other.settle();
  state_ = std::move(other.state_);
  pending_ = std::exchange(other.pending_, false);
}

BackgroundJob& BackgroundJob::operator=(BackgroundJob&& other) noexcept {
  if (this != &other) {
    shutDown();
    other.settle();
    state_ = std::move(other.state_);
    pending_ = std::exchange(other.pending_, false);
  }
  return *this;
}

void BackgroundJob::run(State& s) {
  std::unique_lock<std::mutex> lock(s.mutex);
  for (;;) {
    s.cv.wait(lock, [&] { return s.has_job || s.stop; });
    if (!s.has_job) return;  // stopped
    std::function<void()> job = std::move(s.job);
    s.has_job = false;
    s.running = true;
    lock.unlock();
    std::exception_ptr error;
    try {
      job();
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    s.error = error;
    s.running = false;
    s.cv.notify_all();
  }
}

void BackgroundJob::start(std::function<void()> job) {
  if (pending_) wait();
  if (!state_) {
    state_ = std::make_unique<State>();
    State& s = *state_;
    s.thread = std::thread([&s] { run(s); });
  }
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->job = std::move(job);
    state_->has_job = true;
    state_->error = nullptr;
  }
  state_->cv.notify_all();
  pending_ = true;
}

double BackgroundJob::wait() {
  if (!pending_) return 0.0;
  pending_ = false;
  State& s = *state_;
  std::unique_lock<std::mutex> lock(s.mutex);
  double waited = 0.0;
  if (s.has_job || s.running) {
    const auto from = std::chrono::steady_clock::now();
    s.cv.wait(lock, [&] { return !s.has_job && !s.running; });
    waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - from).count();
  }
  if (s.error) std::rethrow_exception(std::exchange(s.error, nullptr));
  return waited;
}

void BackgroundJob::settle() const {
  if (!pending_ || !state_) return;
  State& s = *state_;
  std::unique_lock<std::mutex> lock(s.mutex);
  s.cv.wait(lock, [&] { return !s.has_job && !s.running; });
}

void BackgroundJob::shutDown() {
  if (!state_) return;
  settle();
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->stop = true;
  }
  state_->cv.notify_all();
  state_->thread.join();
  state_.reset();
  pending_ = false;
}

}  // namespace p3dx::localization
