// RGB to YUV422 (the conversion replay applies to PNG and JPEG files): the fixed-point code against
// the BT.601 full-range formulas in floating point, and against naovi::yuvToRgb (its inverse).
#include "naovi/camera/convert.h"

#include <gtest/gtest.h>

#include <cmath>

#include "naovi/yuv.h"

using naovi::camera::rgbPairToYuv;
using naovi::camera::rgbToYuv422;

namespace {

int clampRound(double v) { return static_cast<int>(std::lround(std::min(255.0, std::max(0.0, v)))); }

struct Ref {
  int y0, y1, cb, cr;
};
Ref reference(const std::uint8_t* a, const std::uint8_t* b) {
  auto y = [](const std::uint8_t* p) { return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]; };
  const double r = (a[0] + b[0]) / 2.0, g = (a[1] + b[1]) / 2.0, bl = (a[2] + b[2]) / 2.0;
  return {clampRound(y(a)), clampRound(y(b)), clampRound(128 - 0.168736 * r - 0.331264 * g + 0.5 * bl),
          clampRound(128 + 0.5 * r - 0.418688 * g - 0.081312 * bl)};
}

std::uint32_t lcg(std::uint32_t& s) {
  s = s * 1664525u + 1013904223u;
  return s >> 8;
}

}  // namespace

TEST(Convert, KnownColours) {
  const std::uint8_t black[3] = {0, 0, 0}, white[3] = {255, 255, 255}, red[3] = {255, 0, 0}, blue[3] = {0, 0, 255};
  auto p = rgbPairToYuv(black, black);
  EXPECT_EQ(p.y0, 0);
  EXPECT_EQ(p.cb, 128);
  EXPECT_EQ(p.cr, 128);
  p = rgbPairToYuv(white, white);
  EXPECT_EQ(p.y0, 255);
  EXPECT_EQ(p.y1, 255);
  EXPECT_EQ(p.cb, 128);
  EXPECT_EQ(p.cr, 128);
  p = rgbPairToYuv(red, red);  // Y 76.245, Cb 84.97, Cr 255.5 (clamped)
  EXPECT_EQ(p.y0, 76);
  EXPECT_EQ(p.cb, 85);
  EXPECT_EQ(p.cr, 255);
  p = rgbPairToYuv(blue, blue);  // Y 29.07, Cb 255.5 (clamped), Cr 107.27
  EXPECT_EQ(p.y0, 29);
  EXPECT_EQ(p.cb, 255);
  EXPECT_EQ(p.cr, 107);
  p = rgbPairToYuv(black, white);  // chroma of the pair's mean grey
  EXPECT_EQ(p.y0, 0);
  EXPECT_EQ(p.y1, 255);
  EXPECT_EQ(p.cb, 128);
  EXPECT_EQ(p.cr, 128);
}

TEST(Convert, FixedPointMatchesTheFloatingPointFormulas) {
  std::uint32_t s = 12345;
  int worst = 0;
  for (int i = 0; i < 200000; ++i) {
    std::uint8_t a[3], b[3];
    for (int c = 0; c < 3; ++c) a[c] = static_cast<std::uint8_t>(lcg(s)), b[c] = static_cast<std::uint8_t>(lcg(s));
    const auto p = rgbPairToYuv(a, b);
    const Ref r = reference(a, b);
    worst =
        std::max({worst, std::abs(p.y0 - r.y0), std::abs(p.y1 - r.y1), std::abs(p.cb - r.cb), std::abs(p.cr - r.cr)});
  }
  // 16-bit coefficients: the result can differ from the exact rounding only at a .5 boundary.
  EXPECT_LE(worst, 1);
}

TEST(Convert, YuvToRgbInvertsItWithinTheFixedPointErrors) {
  // Uniform pairs of colours well inside the gamut (no clamping either way).
  int worst = 0;
  for (int r = 40; r <= 215; r += 15)
    for (int g = 40; g <= 215; g += 15)
      for (int b = 40; b <= 215; b += 15) {
        const std::uint8_t px[3] = {static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g),
                                    static_cast<std::uint8_t>(b)};
        const auto p = rgbPairToYuv(px, px);
        const naovi::Rgb back = naovi::yuvToRgb(p.y0, p.cb, p.cr);
        worst = std::max({worst, std::abs(back.r - r), std::abs(back.g - g), std::abs(back.b - b)});
      }
  // Rounding Y, Cb, Cr to integers (up to 0.5 each) and the 10-bit floors of yuvToRgb (up to 1):
  // at most 0.5 + 1.772 * 0.5 + 1 < 3 per channel.
  EXPECT_LE(worst, 2);
}

TEST(Convert, WholeImagesInBothByteOrders) {
  const int w = 7, h = 3;  // odd: the last column is dropped
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);
  std::uint32_t s = 99;
  for (auto& v : rgb) v = static_cast<std::uint8_t>(lcg(s));
  naovi::Image yuyv, uyvy;
  rgbToYuv422(rgb.data(), w, h, 3 * w, naovi::PixelFormat::YUYV, yuyv);
  rgbToYuv422(rgb.data(), w, h, 3 * w, naovi::PixelFormat::UYVY, uyvy);
  ASSERT_EQ(yuyv.width(), 6);
  ASSERT_EQ(yuyv.height(), 3);
  EXPECT_EQ(uyvy.format(), naovi::PixelFormat::UYVY);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < 6; u += 2) {
      const std::uint8_t* a = &rgb[(static_cast<std::size_t>(v) * w + u) * 3];
      const auto p = rgbPairToYuv(a, a + 3);
      const naovi::ImageView y = yuyv.view(), q = uyvy.view();
      EXPECT_EQ(y.y(u, v), p.y0);
      EXPECT_EQ(y.y(u + 1, v), p.y1);
      EXPECT_EQ(y.cb(u, v), p.cb);
      EXPECT_EQ(y.cr(u, v), p.cr);
      EXPECT_EQ(q.y(u, v), p.y0);
      EXPECT_EQ(q.y(u + 1, v), p.y1);
      EXPECT_EQ(q.cb(u, v), p.cb);
      EXPECT_EQ(q.cr(u, v), p.cr);
      EXPECT_EQ(yuyv.data()[(static_cast<std::size_t>(v) * 6 + u) * 2], p.y0);  // YUYV: Y0 first
      EXPECT_EQ(uyvy.data()[(static_cast<std::size_t>(v) * 6 + u) * 2], p.cb);  // UYVY: U first
    }
}
