#include "p3dx/image/png.hpp"

#include <gtest/gtest.h>

#include <numeric>

namespace p3dx::image {
namespace {

std::vector<std::uint8_t> ramp(std::size_t n) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(i * 7 + i / 13);
  return v;
}

TEST(Png, RoundTripsGreyRgbAndRgba) {
  for (int ch : {1, 3, 4}) {
    const int w = 37;
    const int h = 11;
    const auto pixels = ramp(static_cast<std::size_t>(w) * h * ch);
    const auto png = encodePng(pixels.data(), w, h, ch);
    long long pw = 0;
    long long ph = 0;
    ASSERT_TRUE(pngSize(png.data(), png.size(), pw, ph));
    EXPECT_EQ(pw, w);
    EXPECT_EQ(ph, h);
    const Image img = decodePng(png.data(), png.size());
    EXPECT_EQ(img.width, w);
    EXPECT_EQ(img.height, h);
    EXPECT_EQ(img.channels, ch);
    EXPECT_EQ(img.pixels, pixels) << ch << " channels";
  }
}

TEST(Png, BgrIsStoredAsRgbAndRowsMayBePadded) {
  // Two pixels of a padded BGR row: blue, then red.
  const std::vector<std::uint8_t> bgr{255, 0, 0, 0, 0, 255, 99, 99};
  const auto png = encodePng(bgr.data(), 2, 1, 3, true, bgr.size());
  const Image img = decodePng(png.data(), png.size());
  ASSERT_EQ(img.pixels.size(), 6u);
  EXPECT_EQ(img.pixels, (std::vector<std::uint8_t>{0, 0, 255, 255, 0, 0}));
}

TEST(Png, RefusesWhatIsNotAPng) {
  const std::vector<std::uint8_t> text{'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'};
  EXPECT_THROW(decodePng(text.data(), text.size()), PngError);
  long long w = 0;
  long long h = 0;
  EXPECT_FALSE(pngSize(text.data(), text.size(), w, h));
  // A valid PNG cut short.
  const auto pixels = ramp(64 * 64);
  auto png = encodePng(pixels.data(), 64, 64, 1);
  png.resize(png.size() / 2);
  EXPECT_THROW(decodePng(png.data(), png.size()), PngError);
  EXPECT_THROW(encodePng(pixels.data(), 0, 4, 1), PngError);
  EXPECT_THROW(encodePng(pixels.data(), 4, 4, 2), PngError);
}

}  // namespace
}  // namespace p3dx::image
