#include "p3dx/io/memory.hpp"

#include <gtest/gtest.h>

#include <cstdint>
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

// Large buffers start on a 2 MiB boundary (their own pages) and keep their contents through
// growth and copies; small ones come from the ordinary allocator.
TEST(HugeAllocator, LargeBuffersAlignedAndIntact) {
  std::vector<std::uint32_t, HugeAllocator<std::uint32_t>> v;
  v.reserve(300000);  // 1.2 MB
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % (2u << 20), 0u);
  for (std::uint32_t i = 0; i < 300000; ++i) v.push_back(i * 7u);
  v.resize(700000);  // grows into a new mapping
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % (2u << 20), 0u);
  const auto copy = v;
  std::uint64_t sum = 0;
  for (std::uint32_t i = 0; i < 300000; ++i) sum += copy[i];
  EXPECT_EQ(sum, 7ull * 299999ull * 300000ull / 2ull);
  std::vector<int, HugeAllocator<int>> small(100, 5);
  EXPECT_EQ(small[99], 5);
}

}  // namespace
}  // namespace p3dx::io
