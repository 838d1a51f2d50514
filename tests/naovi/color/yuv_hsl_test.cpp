// The thesis's integer conversions against OpenCV's cvtColor and float references.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "naovi/image.h"
#include "naovi/yuv.h"

using namespace naovi;

namespace {
struct CvInit {
  CvInit() { cv::setNumThreads(0); }  // i386 OpenCV's thread pool dies without SSE (guide)
} cvInit;

int hueDiff(int a, int b) {
  const int d = std::abs(a - b) % 360;
  return d > 180 ? 360 - d : d;
}
}  // namespace

// Tolerance: 2 per channel. The thesis's constants (1436, 354, 732, 1814 / 1024) round BT.601's
// 1.402, 0.344, 0.714, 1.772 to 10 bits and floor the shift; OpenCV rounds.
TEST(YuvToRgb, AgreesWithOpenCvYCrCbWithin2) {
  std::vector<cv::Vec3b> in;
  for (int y = 0; y < 256; y += 3)
    for (int u = 0; u < 256; u += 5)
      for (int v = 0; v < 256; v += 5) in.push_back(cv::Vec3b(y, v, u));  // OpenCV order Y, Cr, Cb
  cv::Mat src(1, static_cast<int>(in.size()), CV_8UC3, in.data()), rgb;
  cv::cvtColor(src, rgb, cv::COLOR_YCrCb2RGB);
  int worst = 0;
  for (int i = 0; i < src.cols; ++i) {
    const cv::Vec3b s = in[i], o = rgb.at<cv::Vec3b>(0, i);
    const Rgb m = yuvToRgb(s[0], s[2], s[1]);
    worst = std::max({worst, std::abs(m.r - o[0]), std::abs(m.g - o[1]), std::abs(m.b - o[2])});
  }
  EXPECT_LE(worst, 2);
}

// HSL: OpenCV's 8-bit HLS has hue in degrees / 2 (rounded), so hue within 2 degrees; L within 1;
// S within 2 (both round 255 d / (max + min) or / (510 - max - min)).
TEST(RgbToHsl, AgreesWithOpenCvHlsWithinTolerance) {
  std::vector<cv::Vec3b> in;
  for (int r = 0; r < 256; r += 7)
    for (int g = 0; g < 256; g += 7)
      for (int b = 0; b < 256; b += 7) in.push_back(cv::Vec3b(r, g, b));
  cv::Mat src(1, static_cast<int>(in.size()), CV_8UC3, in.data()), hls;
  cv::cvtColor(src, hls, cv::COLOR_RGB2HLS);
  int wh = 0, wl = 0, ws = 0;
  for (int i = 0; i < src.cols; ++i) {
    const cv::Vec3b o = hls.at<cv::Vec3b>(0, i);
    const Hsl h = rgbToHsl({in[i][0], in[i][1], in[i][2]});
    ASSERT_LT(h.h, 360);
    if (h.s > 0) wh = std::max(wh, hueDiff(h.h, 2 * o[0]));
    wl = std::max(wl, std::abs(h.l - o[1]));
    ws = std::max(ws, std::abs(h.s - o[2]));
  }
  EXPECT_LE(wh, 2);
  EXPECT_LE(wl, 1);
  EXPECT_LE(ws, 2);
}

// HSI has no OpenCV conversion: checked against the float formulas (i = mean, s = 1 - min / i,
// hue as for HSL) within 1 (i, s) and 1 degree (hue).
TEST(RgbToHsi, AgreesWithTheFloatFormulas) {
  for (int r = 0; r < 256; r += 9)
    for (int g = 0; g < 256; g += 9)
      for (int b = 0; b < 256; b += 9) {
        const Hsi h =
            rgbToHsi({static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(b)});
        const double i = (r + g + b) / 3.0, mn = std::min({r, g, b}), mx = std::max({r, g, b});
        ASSERT_NEAR(h.i, i, 0.51);
        ASSERT_NEAR(h.s, i > 0 ? 255.0 * (1.0 - mn / i) : 0.0, 1.0) << r << " " << g << " " << b;
        if (mx > mn) {
          double hue;
          if (mx == r)
            hue = 60.0 * (g - b) / (mx - mn);
          else if (mx == g)
            hue = 120.0 + 60.0 * (b - r) / (mx - mn);
          else
            hue = 240.0 + 60.0 * (r - g) / (mx - mn);
          if (hue < 0) hue += 360;
          ASSERT_LE(hueDiff(h.h, static_cast<int>(std::lround(hue)) % 360), 1) << r << " " << g << " " << b;
        }
      }
  EXPECT_EQ(rgbToHsi({0, 0, 0}).s, 0);
  EXPECT_EQ(rgbToHsi({255, 0, 0}).h, 0);
  EXPECT_EQ(rgbToHsi({0, 255, 0}).h, 120);
  EXPECT_EQ(rgbToHsi({0, 0, 255}).h, 240);
}

TEST(WholeFrame, EqualsPerPixelInBothFormats) {
  for (PixelFormat f : {PixelFormat::YUYV, PixelFormat::UYVY}) {
    Image img(32, 6, f);
    for (std::size_t i = 0; i < img.byteSize(); ++i) img.data()[i] = static_cast<std::uint8_t>(i * 37 + 11);
    const ImageView v = img.view();
    std::vector<std::uint8_t> rgb(100 * 6), hsl(100 * 6), hsi(100 * 6);
    toRgb(v, rgb.data(), 100);
    toHsl(v, hsl.data(), 100);
    toHsi(v, hsi.data(), 100);
    for (int r = 0; r < 6; ++r)
      for (int x = 0; x < 32; ++x) {
        const Rgb c = yuvToRgb(v.y(x, r), v.cb(x, r), v.cr(x, r));
        const std::uint8_t* p = rgb.data() + r * 100 + 3 * x;
        ASSERT_EQ(p[0], c.r);
        ASSERT_EQ(p[1], c.g);
        ASSERT_EQ(p[2], c.b);
        const Hsl h = rgbToHsl(c);
        ASSERT_EQ(hsl[r * 100 + 3 * x], h.h / 2);
        ASSERT_EQ(hsl[r * 100 + 3 * x + 2], h.l);
        ASSERT_EQ(hsi[r * 100 + 3 * x + 2], rgbToHsi(c).i);
      }
    EXPECT_THROW(toRgb(v, rgb.data(), 95), std::invalid_argument);
    ImageView bad = v;
    bad.data = nullptr;
    EXPECT_THROW(toHsl(bad, hsl.data(), 100), std::invalid_argument);
  }
}

// toRgb's frame path (MMX where the compiler offers it) against the per-pixel formula for every
// chroma pair: row = V, macropixel = U, with luma at the extremes and in between.
TEST(WholeFrame, RgbEqualsPerPixelForEveryChromaPair) {
  for (PixelFormat f : {PixelFormat::YUYV, PixelFormat::UYVY})
    for (int pass = 0; pass < 3; ++pass) {
      Image img(512, 256, f);
      const int oy = f == PixelFormat::YUYV ? 0 : 1, ou = f == PixelFormat::YUYV ? 1 : 0;
      for (int v = 0; v < 256; ++v)
        for (int u = 0; u < 256; ++u) {
          std::uint8_t* p = img.data() + v * img.view().stride + 4 * u;
          p[ou] = static_cast<std::uint8_t>(u);
          p[ou + 2] = static_cast<std::uint8_t>(v);
          p[oy] = pass == 0 ? 0 : pass == 1 ? 255 : static_cast<std::uint8_t>(u * 7 + v * 13);
          p[oy + 2] = pass == 0 ? 255 : pass == 1 ? 0 : static_cast<std::uint8_t>(u * 11 + v * 3 + 128);
        }
      const ImageView view = img.view();
      std::vector<std::uint8_t> rgb(512 * 3 * 256);
      toRgb(view, rgb.data(), 512 * 3);
      for (int r = 0; r < 256; ++r)
        for (int x = 0; x < 512; ++x) {
          const Rgb c = yuvToRgb(view.y(x, r), view.cb(x, r), view.cr(x, r));
          const std::uint8_t* p = rgb.data() + (r * 512 + x) * 3;
          ASSERT_TRUE(p[0] == c.r && p[1] == c.g && p[2] == c.b)
              << "pixel " << x << "," << r << " pass " << pass << ": " << int(p[0]) << " " << int(p[1]) << " "
              << int(p[2]) << " against " << int(c.r) << " " << int(c.g) << " " << int(c.b);
        }
    }
}

// Every width's last pixels are written, and nothing past the row (the buffers are exactly
// 3 x width x height bytes, so AddressSanitizer sees an overrun; the guard rows check it without).
TEST(WholeFrame, RgbWritesEveryPixelOfEveryWidthAndNothingMore) {
  for (int w : {2, 4, 6, 8, 10, 12, 14, 320}) {
    Image img(w, 3);
    for (std::size_t i = 0; i < img.byteSize(); ++i) img.data()[i] = static_cast<std::uint8_t>(i * 29 + 5);
    const ImageView view = img.view();
    const std::ptrdiff_t stride = 3 * w + 5;  // 5 guard bytes after each row
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(stride) * 2 + 3 * w, 0xa5);
    toRgb(view, rgb.data(), stride);
    for (int r = 0; r < 3; ++r) {
      for (int x = 0; x < w; ++x) {
        const Rgb c = yuvToRgb(view.y(x, r), view.cb(x, r), view.cr(x, r));
        const std::uint8_t* p = rgb.data() + r * stride + 3 * x;
        ASSERT_TRUE(p[0] == c.r && p[1] == c.g && p[2] == c.b) << "width " << w << " pixel " << x << "," << r;
      }
      if (r < 2) {
        for (int k = 0; k < 5; ++k) ASSERT_EQ(rgb[r * stride + 3 * w + k], 0xa5) << "width " << w << " row " << r;
      }
    }
  }
}
