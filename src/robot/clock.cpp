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

void SteadyClock::sleepUntil(double t) {
  timespec ts{};
  double whole = 0.0;
  const double frac = std::modf(t, &whole);
  ts.tv_sec = static_cast<time_t>(whole);
  ts.tv_nsec = static_cast<long>(frac * 1e9);
  // Absolute deadline: an interrupted sleep resumes towards the same instant.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace p3dx::robot
