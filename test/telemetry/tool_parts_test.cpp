// The parts of p3spy and p3report that hold logic: tick choice, channel statistics.

#include <gtest/gtest.h>

#include "../../apps/p3report/plot.hpp"
#include "../../apps/p3spy/channel_table.hpp"
#include "p3dx/telemetry/messages.hpp"

namespace p3dx {
namespace {

TEST(NiceTicks, UsesOneTwoFiveSteps) {
  double step = 0;
  auto ticks = report::niceTicks(0.0, 80.0, 8, step);
  EXPECT_DOUBLE_EQ(step, 10.0);
  ASSERT_EQ(ticks.size(), 9u);
  EXPECT_DOUBLE_EQ(ticks.front(), 0.0);
  EXPECT_DOUBLE_EQ(ticks.back(), 80.0);
  ticks = report::niceTicks(-0.043, 0.052, 5, step);
  EXPECT_DOUBLE_EQ(step, 0.02);
  EXPECT_NEAR(ticks.front(), -0.04, 1e-12);
  EXPECT_NEAR(ticks.back(), 0.04, 1e-12);
  ticks = report::niceTicks(1.0, 1.0, 5, step);  // degenerate: no ticks, no crash
  EXPECT_TRUE(ticks.empty());
}

TEST(NiceTicks, FormatsWithTheDecimalsTheStepNeeds) {
  EXPECT_EQ(report::formatTick(20.0, 10.0), "20");
  EXPECT_EQ(report::formatTick(0.5, 0.5), "0.5");
  EXPECT_EQ(report::formatTick(-0.04, 0.02), "-0.04");
}

TEST(ChannelTable, CountsRatesAndTypes) {
  spy::ChannelTable table;
  const auto state = telemetry::encode(p3dx::state_t{});
  for (int i = 0; i < 11; ++i) table.add("P3DX_STATE", i * 100000, state.data(), state.size());
  const std::uint8_t foreign[8] = {0, 0, 0, 0, 0, 0, 0, 1};
  table.add("OTHER", 0, foreign, sizeof(foreign));
  const spy::ChannelStats* s = table.find("P3DX_STATE");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->type, "p3dx.state_t");
  EXPECT_EQ(s->count, 11u);
  EXPECT_EQ(s->bytes, 11u * state.size());
  EXPECT_NEAR(table.averageRate("P3DX_STATE").hz, 10.0, 1e-9);       // 10 intervals over 1 s
  EXPECT_NEAR(table.liveRate("P3DX_STATE", 1000000).hz, 5.5, 1e-9);  // 11 in the 2 s window
  EXPECT_NEAR(table.liveRate("P3DX_STATE", 5000000).hz, 0.0, 1e-9);  // quiet for 4 s
  EXPECT_EQ(table.find("OTHER")->type, "foreign 0x0000000000000001");
  EXPECT_EQ(table.names(), (std::vector<std::string>{"OTHER", "P3DX_STATE"}));
  const std::string text = table.renderTable("P3DX_STATE", false, 0);
  EXPECT_NE(text.find("> P3DX_STATE"), std::string::npos) << text;
}

}  // namespace
}  // namespace p3dx
