#include "p3dx/robot/clock.hpp"

#include <cerrno>
#include <cmath>
#include <ctime>

namespace p3dx::robot {

double SteadyClock::now() const {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

namespace {

void sleepUntilAbsolute(double t) {
  timespec ts{};
  double whole = 0.0;
  const double frac = std::modf(t, &whole);
  ts.tv_sec = static_cast<time_t>(whole);
  ts.tv_nsec = static_cast<long>(frac * 1e9);
  // Absolute deadline: an interrupted sleep resumes towards the same instant.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace

void SteadyClock::sleepUntil(double t) {
  if (spin_s_ <= 0.0) {
    sleepUntilAbsolute(t);
    return;
  }
  if (t - now() > spin_s_) sleepUntilAbsolute(t - spin_s_);
  while (now() < t) {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
}

}  // namespace p3dx::robot
