// Time parameterisation with hostile limits (p3plan --dt 1e-6, --speed 1e-9, ...): refused by
// the sample cap with a message before the samples are allocated, not a 13 s run ending in
// std::bad_alloc (docs/robustness.md).
#include <sys/resource.h>

#include <string>

#include <gtest/gtest.h>

#include "p3dx/trajectory/time_parameterization.hpp"

namespace p3dx::trajectory {
namespace {

// The error message of timeParameterize, with the address space limited to 512 MB so that a
// huge allocation fails as bad_alloc instead of succeeding slowly.
std::string errorOf(const TimingParams& p) {
  const PathCurve curve({{0.0, 0.0}, {50.0, 0.0}, {50.0, 40.0}}, InterpMethod::kPchip);
  rlimit saved{};
  ::getrlimit(RLIMIT_AS, &saved);
#if !defined(__SANITIZE_ADDRESS__)
  rlimit small = saved;
  small.rlim_cur = 512u << 20;
  ::setrlimit(RLIMIT_AS, &small);
#endif
  std::string message = "<accepted>";
  try {
    timeParameterize(curve, p);
  } catch (const TrajectoryError& e) {
    message = e.what();
  } catch (const std::bad_alloc&) {
    message = "bad_alloc";
  }
  ::setrlimit(RLIMIT_AS, &saved);
  return message;
}

TEST(SampleCap, ATinyDtIsRefusedBeforeAllocating) {
  TimingParams p;
  p.dt = 1e-6;
  EXPECT_NE(errorOf(p).find("more than the cap of 1000000"), std::string::npos) << errorOf(p);
}

TEST(SampleCap, ATinySpeedAccelOrOmegaIsRefused) {
  TimingParams slow;
  slow.speed = 1e-9;
  EXPECT_NE(errorOf(slow).find("samples, more than the cap"), std::string::npos);
  TimingParams accel;
  accel.max_accel = 1e-12;
  EXPECT_NE(errorOf(accel).find("samples, more than the cap"), std::string::npos);
  TimingParams omega;
  omega.max_omega = 1e-12;
  EXPECT_NE(errorOf(omega).find("samples, more than the cap"), std::string::npos);
}

TEST(SampleCap, ATinyGridStepIsRefused) {
  TimingParams p;
  p.grid_step = 1e-9;
  EXPECT_NE(errorOf(p).find("grid points"), std::string::npos) << errorOf(p);
}

TEST(SampleCap, AnOrdinaryPlanIsUnaffected) {
  EXPECT_EQ(errorOf(TimingParams{}), "<accepted>");
}

}  // namespace
}  // namespace p3dx::trajectory
