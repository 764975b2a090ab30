#include "p3dx/io/memory.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

namespace p3dx::io {
namespace {

TEST(PeakResidentBytes, GrowsWithMemoryTouched) {
  const std::size_t before = peakResidentBytes();
  ASSERT_GT(before, 0u);
  // 64 MiB written: at least that much more resident at some point (more than the test
  // binary's own start could account for).
  std::vector<char> block(64u << 20);
  std::memset(block.data(), 1, block.size());
  const std::size_t after = peakResidentBytes();
  EXPECT_GE(after, before + (48u << 20)) << block[block.size() / 2];
}

TEST(UninitializedAllocator, ResizeKeepsTheValuesWritten) {
  std::vector<int, UninitializedAllocator<int>> v;
  reserveHuge(v, 1000);
  EXPECT_GE(v.capacity(), 1000u);
  v.resize(3);
  v[0] = 1;
  v[1] = 2;
  v[2] = 3;
  v.resize(1000);
  EXPECT_EQ(v[0] + v[1] + v[2], 6);
}

}  // namespace
}  // namespace p3dx::io
