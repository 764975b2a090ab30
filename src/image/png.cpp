// PNG through libpng (include/p3dx/image/png.hpp). libpng reports errors by longjmp: nothing
// with a destructor lives in the frames it jumps across (buffers are allocated before setjmp
// and only filled after it).

#include "p3dx/image/png.hpp"

#include <png.h>

#include <cstdio>
#include <cstring>
#include <string>

namespace p3dx::image {
namespace {

struct Reader {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t at;
};

void readBytes(png_structp png, png_bytep out, png_size_t n) {
  auto* r = static_cast<Reader*>(png_get_io_ptr(png));
  if (n > r->size - r->at) png_error(png, "truncated PNG");
  std::memcpy(out, r->data + r->at, n);
  r->at += n;
}

void writeBytes(png_structp png, png_bytep in, png_size_t n) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), in, in + n);
}

void flushNothing(png_structp) {}

// libpng's messages, kept for the exception thrown after the jump.
void onError(png_structp png, png_const_charp msg) {
  auto* text = static_cast<char*>(png_get_error_ptr(png));
  std::snprintf(text, 200, "%s", msg);
  png_longjmp(png, 1);
}

void onWarning(png_structp, png_const_charp) {}

}  // namespace

bool pngSize(const std::uint8_t* data, std::size_t size, long long& width, long long& height) {
  if (size < 24 || png_sig_cmp(data, 0, 8) != 0 || std::memcmp(data + 12, "IHDR", 4) != 0) {
    return false;
  }
  auto be32 = [](const std::uint8_t* p) {
    return (static_cast<long long>(p[0]) << 24) | (p[1] << 16) | (p[2] << 8) | p[3];
  };
  width = be32(data + 16);
  height = be32(data + 20);
  return true;
}

Image decodePng(const std::uint8_t* data, std::size_t size) {
  if (size < 8 || png_sig_cmp(data, 0, 8) != 0) throw PngError("not a PNG");
  char message[200] = "bad PNG";
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, message, onError, onWarning);
  if (png == nullptr) throw PngError("out of memory");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw PngError("out of memory");
  }
  Reader reader{data, size, 0};
  Image img;
  std::vector<png_bytep> rows;
  bool sixteen = false;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw PngError(message);
  }
  png_set_read_fn(png, &reader, readBytes);
  png_read_info(png, info);
  const png_byte type = png_get_color_type(png, info);
  const png_byte bits = png_get_bit_depth(png, info);
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (type == PNG_COLOR_TYPE_GRAY && bits < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const int width = static_cast<int>(png_get_image_width(png, info));
  const int height = static_cast<int>(png_get_image_height(png, info));
  const int channels = png_get_channels(png, info);
  sixteen = png_get_bit_depth(png, info) == 16;
  const std::size_t row_bytes = png_get_rowbytes(png, info);
  img.width = width;
  img.height = height;
  img.channels = channels;
  img.pixels.resize(row_bytes * static_cast<std::size_t>(height));
  rows.resize(static_cast<std::size_t>(height));
  for (int r = 0; r < height; ++r) rows[r] = img.pixels.data() + row_bytes * r;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  if (sixteen) {
    // Big-endian 16-bit samples to 8 bits, rounded (v / 257), in place.
    const std::size_t n = img.pixels.size() / 2;
    for (std::size_t i = 0; i < n; ++i) {
      const unsigned v = (static_cast<unsigned>(img.pixels[2 * i]) << 8) | img.pixels[2 * i + 1];
      img.pixels[i] = static_cast<std::uint8_t>((v + 128) / 257);
    }
    img.pixels.resize(n);
  }
  return img;
}

std::vector<std::uint8_t> encodePng(const std::uint8_t* pixels, int width, int height, int channels,
                                    bool bgr, std::size_t row_stride_bytes) {
  if (width <= 0 || height <= 0 || !(channels == 1 || channels == 3 || channels == 4)) {
    throw PngError("cannot encode a PNG of " + std::to_string(width) + " x " +
                   std::to_string(height) + " px with " + std::to_string(channels) + " channels");
  }
  const std::size_t stride =
      row_stride_bytes != 0 ? row_stride_bytes : static_cast<std::size_t>(width) * channels;
  std::vector<std::uint8_t> out;
  out.reserve(stride * static_cast<std::size_t>(height) / 4 + 1024);
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  for (int r = 0; r < height; ++r) rows[r] = const_cast<png_bytep>(pixels + stride * r);
  char message[200] = "cannot encode the PNG";
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, message, onError, onWarning);
  if (png == nullptr) throw PngError("out of memory");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    throw PngError("out of memory");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw PngError(message);
  }
  png_set_write_fn(png, &out, writeBytes, flushNothing);
  const int type = channels == 1   ? PNG_COLOR_TYPE_GRAY
                   : channels == 3 ? PNG_COLOR_TYPE_RGB
                                   : PNG_COLOR_TYPE_RGB_ALPHA;
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // zlib's fastest level, as OpenCV's imwrite by default: the pictures are drawn, mostly flat.
  png_set_compression_level(png, 1);
  png_write_info(png, info);
  if (bgr && channels >= 3) png_set_bgr(png);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace p3dx::image
