#include "naovi/yuv.h"

namespace naovi {

namespace {
std::uint8_t clamp255(int x) { return static_cast<std::uint8_t>(x < 0 ? 0 : (x > 255 ? 255 : x)); }
// Floor division by 1024; >> on a negative int is implementation-defined before C++20.
int shr10(int x) { return x >= 0 ? x / 1024 : -((-x + 1023) / 1024); }
}  // namespace

Rgb yuvToRgb(std::uint8_t y, std::uint8_t u, std::uint8_t v) {
  const int cu = u - 128, cv = v - 128;
  return {clamp255(y + shr10(1436 * cv)), clamp255(y - shr10(354 * cu + 732 * cv)), clamp255(y + shr10(1814 * cu))};
}

}  // namespace naovi
