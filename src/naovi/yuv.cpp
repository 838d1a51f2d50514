#include "naovi/yuv.h"

#include <stdexcept>
#include <string>

namespace naovi {

namespace {
std::uint8_t clamp255(int x) { return static_cast<std::uint8_t>(x < 0 ? 0 : (x > 255 ? 255 : x)); }
// Floor division by 1024; >> on a negative int is implementation-defined before C++20.
int shr10(int x) { return x >= 0 ? x / 1024 : -((-x + 1023) / 1024); }
// Rounded a / b for a >= 0, b > 0.
int divRound(int a, int b) { return (2 * a + b) / (2 * b); }

void checkFrame(const ImageView& img, std::ptrdiff_t outStride, const char* what) {
  if (!img.valid())
    throw std::invalid_argument(std::string(what) + ": invalid image view " + std::to_string(img.width) + "x" +
                                std::to_string(img.height) + " stride " + std::to_string(img.stride));
  if (outStride < 3 * static_cast<std::ptrdiff_t>(img.width))
    throw std::invalid_argument(std::string(what) + ": output stride " + std::to_string(outStride) +
                                " below 3 * width");
}

// Calls f(rgb, out) for every luma sample, with the chroma terms computed once per macropixel.
template <typename F>
void forEachRgb(const ImageView& img, std::uint8_t* out, std::ptrdiff_t outStride, F f) {
  const bool yuyv = img.format == PixelFormat::YUYV;
  const int oy0 = yuyv ? 0 : 1, ou = yuyv ? 1 : 0, oy1 = yuyv ? 2 : 3, ov = yuyv ? 3 : 2;
  for (int r = 0; r < img.height; ++r) {
    const std::uint8_t* p = img.row(r);
    std::uint8_t* o = out + r * outStride;
    for (int x = 0; x < img.width; x += 2, p += 4, o += 6) {
      const int cu = p[ou] - 128, cv = p[ov] - 128;
      const int dr = shr10(1436 * cv), dg = -shr10(354 * cu + 732 * cv), db = shr10(1814 * cu);
      const int y0 = p[oy0], y1 = p[oy1];
      f(Rgb{clamp255(y0 + dr), clamp255(y0 + dg), clamp255(y0 + db)}, o);
      f(Rgb{clamp255(y1 + dr), clamp255(y1 + dg), clamp255(y1 + db)}, o + 3);
    }
  }
}
}  // namespace

Rgb yuvToRgb(std::uint8_t y, std::uint8_t u, std::uint8_t v) {
  const int cu = u - 128, cv = v - 128;
  return {clamp255(y + shr10(1436 * cv)), clamp255(y - shr10(354 * cu + 732 * cv)), clamp255(y + shr10(1814 * cu))};
}

std::uint16_t hueOf(Rgb c) {
  const int r = c.r, g = c.g, b = c.b;
  const int mx = r > g ? (r > b ? r : b) : (g > b ? g : b);
  const int mn = r < g ? (r < b ? r : b) : (g < b ? g : b);
  const int d = mx - mn;
  if (d == 0) return 0;
  int h;  // in 1/60 of a degree... computed as 60 * num / d rounded
  if (mx == r) {
    const int num = g - b;  // -d..d
    h = num >= 0 ? divRound(60 * num, d) : 360 - divRound(-60 * num, d);
  } else if (mx == g) {
    const int num = b - r;
    h = num >= 0 ? 120 + divRound(60 * num, d) : 120 - divRound(-60 * num, d);
  } else {
    const int num = r - g;
    h = num >= 0 ? 240 + divRound(60 * num, d) : 240 - divRound(-60 * num, d);
  }
  return static_cast<std::uint16_t>(h >= 360 ? h - 360 : h);
}

Hsl rgbToHsl(Rgb c) {
  const int r = c.r, g = c.g, b = c.b;
  const int mx = r > g ? (r > b ? r : b) : (g > b ? g : b);
  const int mn = r < g ? (r < b ? r : b) : (g < b ? g : b);
  const int d = mx - mn, sum = mx + mn;
  Hsl o;
  o.h = hueOf(c);
  o.l = static_cast<std::uint8_t>(divRound(sum, 2));
  o.s = d == 0 ? 0 : clamp255(sum < 255 ? divRound(255 * d, sum) : divRound(255 * d, 510 - sum));
  return o;
}

Hsi rgbToHsi(Rgb c) {
  const int r = c.r, g = c.g, b = c.b;
  const int mn = r < g ? (r < b ? r : b) : (g < b ? g : b);
  const int sum = r + g + b;
  Hsi o;
  o.h = hueOf(c);
  o.i = static_cast<std::uint8_t>(divRound(sum, 3));
  o.s = sum == 0 ? 0 : clamp255(255 - divRound(765 * mn, sum));
  return o;
}

void toRgb(const ImageView& img, std::uint8_t* out, std::ptrdiff_t outStride) {
  checkFrame(img, outStride, "toRgb");
  forEachRgb(img, out, outStride, [](Rgb c, std::uint8_t* o) {
    o[0] = c.r;
    o[1] = c.g;
    o[2] = c.b;
  });
}

void toHsl(const ImageView& img, std::uint8_t* out, std::ptrdiff_t outStride) {
  checkFrame(img, outStride, "toHsl");
  forEachRgb(img, out, outStride, [](Rgb c, std::uint8_t* o) {
    const Hsl h = rgbToHsl(c);
    o[0] = static_cast<std::uint8_t>(h.h / 2);
    o[1] = h.s;
    o[2] = h.l;
  });
}

void toHsi(const ImageView& img, std::uint8_t* out, std::ptrdiff_t outStride) {
  checkFrame(img, outStride, "toHsi");
  forEachRgb(img, out, outStride, [](Rgb c, std::uint8_t* o) {
    const Hsi h = rgbToHsi(c);
    o[0] = static_cast<std::uint8_t>(h.h / 2);
    o[1] = h.s;
    o[2] = h.i;
  });
}

}  // namespace naovi
