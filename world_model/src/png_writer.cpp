// PNG encoding through libpng into a memory buffer.
#include "octoclear/world_model/png_writer.h"

#include <png.h>

#include <csetjmp>
#include <vector>

#include "octoclear/world_model/error.h"

namespace octoclear {
namespace {

void appendBytes(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), n);
}

void noFlush(png_structp) {}

// libpng reports errors through longjmp; the message is kept for the exception thrown after.
void onError(png_structp png, png_const_charp message) {
  auto* text = static_cast<std::string*>(png_get_error_ptr(png));
  *text = message ? message : "unknown libpng error";
  png_longjmp(png, 1);
}

void onWarning(png_structp, png_const_charp) {}

}  // namespace

std::string encodePng(const std::uint8_t* pixels, int width, int height, std::size_t stride_bytes,
                      PixelFormat format) {
  if (!pixels || width <= 0 || height <= 0)
    throw Error("PNG encoding: empty picture (" + std::to_string(width) + " x " + std::to_string(height) + ")");
  if (width > 1'000'000 || height > 1'000'000)
    throw Error("PNG encoding: picture too large (" + std::to_string(width) + " x " + std::to_string(height) + ")");
  const int channels = format == PixelFormat::Gray8 ? 1 : 3;
  if (stride_bytes < std::size_t(width) * channels)
    throw Error("PNG encoding: row stride " + std::to_string(stride_bytes) + " shorter than a row");

  std::string out;
  std::string error_text;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error_text, onError, onWarning);
  if (!png) throw Error("PNG encoding: libpng could not start");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw Error("PNG encoding: libpng could not start");
  }
  std::vector<png_const_bytep> rows(static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) rows[y] = pixels + std::size_t(y) * stride_bytes;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error("PNG encoding failed: " + error_text);
  }
  png_set_write_fn(png, &out, appendBytes, noFlush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Level 1 with the SUB filter: about as small as the default on drawn pictures (large flat
  // areas), several times faster.
  png_set_compression_level(png, 1);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_write_info(png, info);
  if (format == PixelFormat::Bgr8) png_set_bgr(png);
  png_write_rows(png, const_cast<png_bytepp>(rows.data()), static_cast<png_uint_32>(height));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace octoclear
