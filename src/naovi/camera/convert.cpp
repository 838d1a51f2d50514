#include "naovi/camera/convert.h"

namespace naovi::camera {

namespace {

inline std::uint8_t clamp255(std::int32_t v) { return static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v)); }

// Y with 16-bit weights; the sum is non-negative, so the shift is a plain floor of (x + 0.5).
inline std::uint8_t luma(std::int32_t r, std::int32_t g, std::int32_t b) {
  return clamp255((19595 * r + 38470 * g + 7471 * b + 32768) >> 16);
}

}  // namespace

Yuv422Pair rgbPairToYuv(const std::uint8_t* p0, const std::uint8_t* p1) {
  Yuv422Pair out;
  out.y0 = luma(p0[0], p0[1], p0[2]);
  out.y1 = luma(p1[0], p1[1], p1[2]);
  const std::int32_t r = p0[0] + p1[0], g = p0[1] + p1[1], b = p0[2] + p1[2];  // sums of the pair
  // (coefficients * 65536) applied to the sum of two pixels: divide by 2 * 65536 = 2^17. The offset
  // 128 * 2^17 keeps the numerator positive (|sum| <= 32768 * 510 < 2^24), so >> is an exact floor.
  constexpr std::int32_t kOffset = (128 << 17) + (1 << 16);
  out.cb = clamp255((-11058 * r - 21710 * g + 32768 * b + kOffset) >> 17);
  out.cr = clamp255((32768 * r - 27439 * g - 5329 * b + kOffset) >> 17);
  return out;
}

void rgbToYuv422(const std::uint8_t* rgb, int width, int height, std::size_t rgbStride, PixelFormat format,
                 Image& out) {
  const int w = width / 2 * 2;
  if (out.width() != w || out.height() != height || out.format() != format) out = Image(w, height, format);
  const bool yuyv = format == PixelFormat::YUYV;
  for (int v = 0; v < height; ++v) {
    const std::uint8_t* src = rgb + rgbStride * static_cast<std::size_t>(v);
    std::uint8_t* dst = out.row(v);
    for (int u = 0; u < w; u += 2, src += 6, dst += 4) {
      const Yuv422Pair p = rgbPairToYuv(src, src + 3);
      if (yuyv) {
        dst[0] = p.y0, dst[1] = p.cb, dst[2] = p.y1, dst[3] = p.cr;
      } else {
        dst[0] = p.cb, dst[1] = p.y0, dst[2] = p.cr, dst[3] = p.y1;
      }
    }
  }
}

}  // namespace naovi::camera
