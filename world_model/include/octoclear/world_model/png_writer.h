#pragma once
/// PNG encoding of 8-bit pictures (libpng), so the modules that draw need no image codec
/// library: they draw into their own buffers and hand the pixels here.
#include <cstddef>
#include <cstdint>
#include <string>

namespace octoclear {

/// Pixel layout of the rows handed to encodePng.
enum class PixelFormat {
  Bgr8,   ///< 3 bytes a pixel, blue first (OpenCV's CV_8UC3 order)
  Rgb8,   ///< 3 bytes a pixel, red first
  Gray8,  ///< 1 byte a pixel
};

/// Encodes a width x height picture whose rows start `stride_bytes` apart at `pixels` as PNG
/// bytes (fast deflate setting: pictures are for people, not archives). Deterministic: the
/// same pixels give the same bytes. Throws octoclear::Error for an empty or oversized picture
/// or when libpng fails.
std::string encodePng(const std::uint8_t* pixels, int width, int height, std::size_t stride_bytes,
                      PixelFormat format);

}  // namespace octoclear
