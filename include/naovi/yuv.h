// YUV422 to RGB with the integer formulas of the NaoVi thesis (fixed point, shifts by 10 bits),
// which the Geode computes without floating point.
#pragma once

#include <cstdint>

namespace naovi {

struct Rgb {
  std::uint8_t r, g, b;
};

// r = Y + ((1436 (V-128)) >> 10), g = Y - ((354 (U-128) + 732 (V-128)) >> 10),
// b = Y + ((1814 (U-128)) >> 10), each clamped to [0, 255]. The shifts of negative values are
// arithmetic (floor), as the thesis's code on GCC.
Rgb yuvToRgb(std::uint8_t y, std::uint8_t u, std::uint8_t v);

}  // namespace naovi
