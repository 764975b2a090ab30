// The loop's timing histogram: quantiles at bin resolution, the exact maximum, coarse bins.
#include "p3dx/daemon/loop_stats.hpp"

#include <gtest/gtest.h>

namespace p3dx::daemon {
namespace {

TEST(DurationHistogram, QuantilesAtBinResolution) {
  DurationHistogram h;
  EXPECT_DOUBLE_EQ(h.quantile(0.5), 0.0);
  for (int i = 1; i <= 100; ++i) h.add(i * 1e-5);  // 10 us .. 1 ms
  EXPECT_NEAR(h.quantile(0.5), 500e-6, 1.5e-6);
  EXPECT_NEAR(h.quantile(0.99), 990e-6, 1.5e-6);
  EXPECT_DOUBLE_EQ(h.max(), 1e-3);
  h.add(0.5);  // coarse bins
  EXPECT_NEAR(h.quantile(1.0), 0.5, 1e-3);
  EXPECT_EQ(h.count(), 101u);
}

}  // namespace
}  // namespace p3dx::daemon
