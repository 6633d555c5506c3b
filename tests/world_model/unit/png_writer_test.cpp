#include "octoclear/world_model/png_writer.h"

#include <gtest/gtest.h>
#include <png.h>

#include <cstdint>
#include <vector>

#include "octoclear/world_model/error.h"

namespace {

// Decodes PNG bytes with libpng's simplified API into RGB rows.
std::vector<std::uint8_t> decodeRgb(const std::string& bytes, int& width, int& height) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) << image.message;
  image.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> out(PNG_IMAGE_SIZE(image));
  EXPECT_TRUE(png_image_finish_read(&image, nullptr, out.data(), 0, nullptr)) << image.message;
  width = static_cast<int>(image.width);
  height = static_cast<int>(image.height);
  return out;
}

TEST(PngWriter, BgrRowsWithPaddingRoundTripAsRgb) {
  const int w = 5, h = 3;
  const std::size_t stride = 3 * w + 4;  // padded rows
  std::vector<std::uint8_t> bgr(stride * h, 0xEE);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = bgr.data() + y * stride + 3 * x;
      p[0] = static_cast<std::uint8_t>(10 * x);        // blue
      p[1] = static_cast<std::uint8_t>(50 + 20 * y);   // green
      p[2] = static_cast<std::uint8_t>(200 - x - y);   // red
    }
  const std::string png = octoclear::encodePng(bgr.data(), w, h, stride, octoclear::PixelFormat::Bgr8);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  int dw = 0, dh = 0;
  const auto rgb = decodeRgb(png, dw, dh);
  ASSERT_EQ(dw, w);
  ASSERT_EQ(dh, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* q = rgb.data() + (y * w + x) * 3;
      EXPECT_EQ(q[0], 200 - x - y);
      EXPECT_EQ(q[1], 50 + 20 * y);
      EXPECT_EQ(q[2], 10 * x);
    }
  // Deterministic: the same pixels give the same bytes.
  EXPECT_EQ(png, octoclear::encodePng(bgr.data(), w, h, stride, octoclear::PixelFormat::Bgr8));
}

TEST(PngWriter, GrayPicture) {
  const std::vector<std::uint8_t> gray{0, 64, 128, 255};
  const std::string png = octoclear::encodePng(gray.data(), 2, 2, 2, octoclear::PixelFormat::Gray8);
  int w = 0, h = 0;
  const auto rgb = decodeRgb(png, w, h);
  ASSERT_EQ(rgb.size(), 12u);
  EXPECT_EQ(rgb[3 * 3], 255);
  EXPECT_EQ(rgb[1 * 3 + 1], 64);
}

TEST(PngWriter, RejectsEmptyAndShortRows) {
  const std::vector<std::uint8_t> px(12, 0);
  EXPECT_THROW(octoclear::encodePng(px.data(), 0, 2, 6, octoclear::PixelFormat::Rgb8), octoclear::Error);
  EXPECT_THROW(octoclear::encodePng(nullptr, 2, 2, 6, octoclear::PixelFormat::Rgb8), octoclear::Error);
  EXPECT_THROW(octoclear::encodePng(px.data(), 2, 2, 5, octoclear::PixelFormat::Rgb8), octoclear::Error);
}

}  // namespace
