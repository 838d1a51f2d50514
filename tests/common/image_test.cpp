#include "naovi/image.h"

#include <gtest/gtest.h>

TEST(Image, AccessorsFollowTheByteOrder) {
  for (auto fmt : {naovi::PixelFormat::YUYV, naovi::PixelFormat::UYVY}) {
    naovi::Image img(4, 2, fmt);
    std::uint8_t* r = img.row(1);
    // Macropixel 1 of row 1: Y2=10, U=20, Y3=30, V=40.
    if (fmt == naovi::PixelFormat::YUYV) {
      r[4] = 10, r[5] = 20, r[6] = 30, r[7] = 40;
    } else {
      r[4] = 20, r[5] = 10, r[6] = 40, r[7] = 30;
    }
    const naovi::ImageView v = img.view();
    ASSERT_TRUE(v.valid());
    EXPECT_EQ(v.y(2, 1), 10);
    EXPECT_EQ(v.y(3, 1), 30);
    EXPECT_EQ(v.cb(3, 1), 20);
    EXPECT_EQ(v.cr(2, 1), 40);
  }
}

TEST(Image, RejectsOddOrEmptySizes) {
  EXPECT_THROW(naovi::Image(3, 2), std::invalid_argument);
  EXPECT_THROW(naovi::Image(0, 2), std::invalid_argument);
  naovi::ImageView empty;
  EXPECT_FALSE(empty.valid());
}
