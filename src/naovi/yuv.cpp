#include "naovi/yuv.h"

#include <cstring>
#include <stdexcept>
#include <string>

#if defined(__MMX__)
#include <mmintrin.h>
#endif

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

#if defined(__MMX__)
namespace {
// Four pixels (two macropixels, 8 bytes at p) to 12 RGB bytes at o, with the same integer formulas
// as yuvToRgb and exactly its results: pmaddwd forms 1436 cv, 354 cu + 732 cv and 1814 cu in 32
// bits, psrad 10 is the floor division, packuswb the clamp to 0..255. Writes 13 bytes: four 4-byte
// stores, each overwriting the spare byte of the one before, so the caller leaves the last
// group of a row to the scalar loop. MMX is the Geode's only SIMD (no SSE); every x86-64 has it too,
// so the native tests check this path as well.
template <bool kYuyv>
inline void rgb4(const std::uint8_t* p, std::uint8_t* o, __m64 kR, __m64 kG, __m64 kB, __m64 k128) {
  __m64 w;
  std::memcpy(&w, p, 8);
  const __m64 lo = _mm_and_si64(w, _mm_set1_pi16(0xff)), hi = _mm_srli_pi16(w, 8);
  const __m64 y = kYuyv ? lo : hi;                      // y0 y1 y2 y3
  const __m64 c = _mm_sub_pi16(kYuyv ? hi : lo, k128);  // cu0 cv0 cu1 cv1 (UYVY: the same order)
  // Per macropixel in 32 bits, then each value twice (both luma samples of its macropixel).
  auto both = [](__m64 d) {
    const __m64 x = _mm_packs_pi32(_mm_srai_pi32(d, 10), _mm_srai_pi32(d, 10));  // a b a b
    return _mm_unpacklo_pi16(x, x);                                              // a a b b
  };
  const __m64 r = _mm_packs_pu16(_mm_add_pi16(y, both(_mm_madd_pi16(c, kR))), _mm_setzero_si64());
  const __m64 g = _mm_packs_pu16(_mm_sub_pi16(y, both(_mm_madd_pi16(c, kG))), _mm_setzero_si64());
  const __m64 b = _mm_packs_pu16(_mm_add_pi16(y, both(_mm_madd_pi16(c, kB))), _mm_setzero_si64());
  const __m64 rg = _mm_unpacklo_pi8(r, g);                                         // r0 g0 r1 g1 r2 g2 r3 g3
  const __m64 b0 = _mm_unpacklo_pi8(b, _mm_setzero_si64());                        // b0 0 b1 0 b2 0 b3 0
  const __m64 px01 = _mm_unpacklo_pi16(rg, b0), px23 = _mm_unpackhi_pi16(rg, b0);  // r g b 0, twice each
  const std::uint32_t q0 = static_cast<std::uint32_t>(_mm_cvtsi64_si32(px01));
  const std::uint32_t q1 = static_cast<std::uint32_t>(_mm_cvtsi64_si32(_mm_srli_si64(px01, 32)));
  const std::uint32_t q2 = static_cast<std::uint32_t>(_mm_cvtsi64_si32(px23));
  const std::uint32_t q3 = static_cast<std::uint32_t>(_mm_cvtsi64_si32(_mm_srli_si64(px23, 32)));
  std::memcpy(o, &q0, 4);
  std::memcpy(o + 3, &q1, 4);
  std::memcpy(o + 6, &q2, 4);
  std::memcpy(o + 9, &q3, 4);
}

template <bool kYuyv>
void rgbRowsMmx(const ImageView& img, std::uint8_t* out, std::ptrdiff_t outStride, int groups) {
  const __m64 kR = _mm_set_pi16(1436, 0, 1436, 0), kG = _mm_set_pi16(732, 354, 732, 354),
              kB = _mm_set_pi16(0, 1814, 0, 1814), k128 = _mm_set1_pi16(128);
  for (int r = 0; r < img.height; ++r) {
    const std::uint8_t* p = img.row(r);
    std::uint8_t* o = out + r * outStride;
    for (int k = 0; k < groups; ++k) rgb4<kYuyv>(p + 8 * k, o + 12 * k, kR, kG, kB, k128);
  }
  _mm_empty();  // MMX shares the x87 registers: leave them to the FPU
}
}  // namespace
#endif

void toRgb(const ImageView& img, std::uint8_t* out, std::ptrdiff_t outStride) {
  checkFrame(img, outStride, "toRgb");
#if defined(__MMX__)
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the MMX path packs bytes little-endian");
  const int groups = (img.width - 2) / 4;  // whole 4-pixel groups that do not end the row
  if (img.format == PixelFormat::YUYV)
    rgbRowsMmx<true>(img, out, outStride, groups);
  else
    rgbRowsMmx<false>(img, out, outStride, groups);
  const int done = 4 * groups;
  ImageView rest = img;  // the columns left of each row, scalar
  rest.data = img.data + 2 * done;
  rest.width = img.width - done;
  forEachRgb(rest, out + 3 * done, outStride, [](Rgb c, std::uint8_t* o) {
#else
  forEachRgb(img, out, outStride, [](Rgb c, std::uint8_t* o) {
#endif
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
