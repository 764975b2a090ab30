#pragma once
/// @file
/// PNG decoding and encoding through libpng. OpenCV's imgcodecs would do the same, but linking it
/// pulls in GDAL and about 130 shared libraries: 0.4 s and 45 MB at the start of every program
/// that links it (docs/performance.md).

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace p3dx::image {

/// A PNG that cannot be decoded or encoded.
class PngError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An 8-bit image, channels interleaved, rows top to bottom without padding.
struct Image {
  int width = 0;
  int height = 0;
  /// 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA.
  int channels = 0;
  std::vector<std::uint8_t> pixels;  ///< width * height * channels bytes
};

/// Width and height from the IHDR chunk, without decoding; false when `data` does not start with
/// a PNG signature and an IHDR.
bool pngSize(const std::uint8_t* data, std::size_t size, long long& width, long long& height);

/// Decodes a PNG as stored: grey, grey + alpha, RGB or RGBA (a palette becomes RGB, or RGBA
/// with a transparency chunk; grey of 1-4 bits becomes 8-bit grey; 16 bits per channel are
/// scaled to 8 bits, rounded: v / 257).
/// @throws PngError for anything libpng refuses.
Image decodePng(const std::uint8_t* data, std::size_t size);

/// Encodes 8-bit pixels (`channels` 1, 3 or 4 interleaved; `bgr`: colour channels stored
/// blue first, as OpenCV keeps them) as a PNG.
/// @throws PngError for a bad size or channel count.
std::vector<std::uint8_t> encodePng(const std::uint8_t* pixels, int width, int height, int channels,
                                    bool bgr = false, std::size_t row_stride_bytes = 0);

}  // namespace p3dx::image
