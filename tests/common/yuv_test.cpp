#include "naovi/yuv.h"

#include <gtest/gtest.h>

#include <cmath>

// The thesis's integer formulas against the same formulas in exact arithmetic (floor of the
// fixed-point product): they must agree everywhere, which also checks negative shifts round down.
TEST(YuvToRgb, MatchesFixedPointFormulaEverywhere) {
  auto clamp = [](double x) { return x < 0 ? 0 : (x > 255 ? 255 : static_cast<int>(x)); };
  for (int y = 0; y < 256; y += 5)
    for (int u = 0; u < 256; u += 3)
      for (int v = 0; v < 256; v += 3) {
        const naovi::Rgb p =
            naovi::yuvToRgb(static_cast<std::uint8_t>(y), static_cast<std::uint8_t>(u), static_cast<std::uint8_t>(v));
        ASSERT_EQ(p.r, clamp(y + std::floor(1436.0 * (v - 128) / 1024)));
        ASSERT_EQ(p.g, clamp(y - std::floor((354.0 * (u - 128) + 732.0 * (v - 128)) / 1024)));
        ASSERT_EQ(p.b, clamp(y + std::floor(1814.0 * (u - 128) / 1024)));
      }
}

TEST(YuvToRgb, GreyStaysGreyAndPrimariesLookRight) {
  const naovi::Rgb grey = naovi::yuvToRgb(100, 128, 128);
  EXPECT_EQ(grey.r, 100);
  EXPECT_EQ(grey.g, 100);
  EXPECT_EQ(grey.b, 100);
  const naovi::Rgb orange = naovi::yuvToRgb(130, 80, 200);  // low U, high V: reddish orange
  EXPECT_GT(orange.r, orange.g);
  EXPECT_GT(orange.g, orange.b);
}
