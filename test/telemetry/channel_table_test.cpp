// p3spy's channel statistics: counts, rates and types.

#include "p3dx/telemetry/channel_table.hpp"

#include <gtest/gtest.h>

#include "p3dx/telemetry/messages.hpp"

namespace p3dx {
namespace {

TEST(ChannelTable, CountsRatesAndTypes) {
  telemetry::ChannelTable table;
  const auto state = telemetry::encode(p3dx::state_t{});
  for (int i = 0; i < 11; ++i) table.add("P3DX_STATE", i * 100000, state.data(), state.size());
  const std::uint8_t foreign[8] = {0, 0, 0, 0, 0, 0, 0, 1};
  table.add("OTHER", 0, foreign, sizeof(foreign));
  const telemetry::ChannelStats* s = table.find("P3DX_STATE");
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
