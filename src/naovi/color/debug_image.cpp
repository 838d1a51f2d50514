#include "naovi/color/debug_image.h"

#include <png.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace naovi::color {

RgbImage classesSideBySide(const Classifier& lut, const ImageView& frame) {
  if (!frame.valid()) throw std::invalid_argument("classesSideBySide: invalid image view");
  const int rep = std::max(1, static_cast<int>(std::lround(frame.pixelAspect)));
  RgbImage out;
  out.width = 2 * frame.width;
  out.height = frame.height * rep;
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  const ClassImage ci = lut.classify(frame);
  for (int v = 0; v < frame.height; ++v)
    for (int u = 0; u < frame.width; ++u) {
      const Rgb c = yuvToRgb(frame.y(u, v), frame.cb(u, v), frame.cr(u, v));
      const int k = ci.at(u, v);
      const Rgb d = k ? lut.classes()[k - 1].display : Rgb{40, 40, 40};
      for (int r = 0; r < rep; ++r) {
        std::uint8_t* row = out.rgb.data() + (static_cast<std::size_t>(v * rep + r) * out.width) * 3;
        row[3 * u] = c.r, row[3 * u + 1] = c.g, row[3 * u + 2] = c.b;
        row[3 * (frame.width + u)] = d.r, row[3 * (frame.width + u) + 1] = d.g, row[3 * (frame.width + u) + 2] = d.b;
      }
    }
  return out;
}

void writePng(const std::string& path, const RgbImage& img) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(path + ": libpng could not start");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(path + ": libpng write failed");
  }
  png_init_io(png, f.get());
  png_set_IHDR(png, info, static_cast<png_uint_32>(img.width), static_cast<png_uint_32>(img.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int r = 0; r < img.height; ++r)
    png_write_row(png, const_cast<png_bytep>(img.rgb.data() + static_cast<std::size_t>(r) * img.width * 3));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

void writePgm(const std::string& path, const ClassImage& img) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  std::fprintf(f.get(), "P5\n%d %d\n255\n", img.width, img.height);
  if (std::fwrite(img.data.data(), 1, img.data.size(), f.get()) != img.data.size())
    throw std::runtime_error(path + ": write failed");
}

}  // namespace naovi::color
