// RGB to YUV422 as the Nao's cameras deliver it, for replaying PNG and JPEG files.
//
// The Nao cameras (OV7670 on the V3, MT9M114 on V4/V5, OV5640 on V6) deliver full-range YUV: the
// recorded frames in ../shared/data reach Y = 255 and Y < 16 (B-Human 2009: 11..255; UT Austin Villa
// V6: 1..255), which limited-range video (16..235) never does, and naovi::yuvToRgb (yuv.h) inverts
// the full-range formulas. So the conversion is ITU-R BT.601 full range (JFIF):
//
//   Y  =       0.299 R + 0.587 G + 0.114 B
//   Cb = 128 - 0.168736 R - 0.331264 G + 0.5 B
//   Cr = 128 + 0.5 R - 0.418688 G - 0.081312 B
//
// in 16-bit fixed point (Y: 19595, 38470, 7471 / 65536), rounded to nearest and clamped to [0, 255].
// Cb and Cr of a macropixel are those of the mean RGB of its two pixels (equal to the mean of the two
// pixels' chroma, rounded once). An odd-width image loses its last column.
#pragma once

#include <cstddef>
#include <cstdint>

#include "naovi/image.h"

namespace naovi::camera {

// Converts `width` x `height` RGB pixels (3 bytes each, rows `rgbStride` bytes apart) into `out`,
// which is reallocated only if its size or format differs. width / 2 * 2 luma samples a row.
void rgbToYuv422(const std::uint8_t* rgb, int width, int height, std::size_t rgbStride, PixelFormat format, Image& out);

// One pixel pair (the reference the tests compare the fixed-point version against).
struct Yuv422Pair {
  std::uint8_t y0, y1, cb, cr;
};
Yuv422Pair rgbPairToYuv(const std::uint8_t* rgb0, const std::uint8_t* rgb1);

}  // namespace naovi::camera
