// YUV422 to RGB, HSL and HSI with the integer formulas of the NaoVi thesis (fixed point, shifts by 10
// bits), which the Geode computes without floating point; per pixel and for whole frames.
#pragma once

#include <cstddef>
#include <cstdint>

#include "naovi/image.h"

namespace naovi {

struct Rgb {
  std::uint8_t r, g, b;
};

// r = Y + ((1436 (V-128)) >> 10), g = Y - ((354 (U-128) + 732 (V-128)) >> 10),
// b = Y + ((1814 (U-128)) >> 10), each clamped to [0, 255]. The shifts of negative values are
// arithmetic (floor), as the thesis's code on GCC. This is full-range BT.601 (JPEG) YCbCr; it agrees
// with OpenCV's cvtColor(COLOR_YCrCb2RGB) within 2 per channel (tests/naovi/color/yuv_hsl_test.cpp).
Rgb yuvToRgb(std::uint8_t y, std::uint8_t u, std::uint8_t v);

// Hue in whole degrees [0, 360), the hexagonal hue of HSL/HSV: 60 (g-b)/d for max = r, 120 + 60 (b-r)/d
// for max = g, 240 + 60 (r-g)/d for max = b (d = max - min; hue 0 for grey), rounded to nearest.
// HSL: l = (max + min) / 2, s = 255 d / (max + min) for l < 128, else 255 d / (510 - max - min)
// (rounded; 0 for grey), as OpenCV's COLOR_RGB2HLS for 8-bit images (whose hue is degrees / 2):
// tested to agree within 2 degrees of hue, 1 of l and 2 of s.
// HSI: i = (r + g + b) / 3, s = 255 (1 - min / i) (both rounded; s = 0 for black), the same hue;
// OpenCV has no HSI, so it is tested against the float formulas (within 1, and 1 degree).
struct Hsl {
  std::uint16_t h;  // degrees, 0..359
  std::uint8_t s, l;
};
struct Hsi {
  std::uint16_t h;  // degrees, 0..359
  std::uint8_t s, i;
};
std::uint16_t hueOf(Rgb c);
Hsl rgbToHsl(Rgb c);
Hsi rgbToHsi(Rgb c);
inline Hsl yuvToHsl(std::uint8_t y, std::uint8_t u, std::uint8_t v) { return rgbToHsl(yuvToRgb(y, u, v)); }
inline Hsi yuvToHsi(std::uint8_t y, std::uint8_t u, std::uint8_t v) { return rgbToHsi(yuvToRgb(y, u, v)); }

// Whole frames: 3 bytes per luma sample, rows `outStride` bytes apart (at least 3 * width). RGB in
// the order r, g, b; HSL and HSI as (h / 2, s, l) and (h / 2, s, i), the hue halved to fit a byte as
// in OpenCV's 8-bit HLS. Throw std::invalid_argument for an invalid view or too small a stride.
void toRgb(const ImageView& img, std::uint8_t* out, std::ptrdiff_t outStride);
void toHsl(const ImageView& img, std::uint8_t* out, std::ptrdiff_t outStride);
void toHsi(const ImageView& img, std::uint8_t* out, std::ptrdiff_t outStride);

}  // namespace naovi
