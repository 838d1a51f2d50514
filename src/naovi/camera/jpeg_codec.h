// libjpeg / libpng wrappers shared by the camera sources (private to src/naovi/camera).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace naovi::camera::detail {

// Decodes a JPEG and returns its components as stored, without colour conversion: 1, 3 (after libjpeg's
// YCbCr to RGB conversion when rgb is true, else raw YCbCr) or 4 components (CMYK / YCCK as stored, no
// Adobe inversion). Writes rows of width * components bytes, `stride` apart, into `out` (resized to
// height * stride if needed when out_buf is null). Throws std::runtime_error with `where` in the message.
struct DecodedJpeg {
  int width = 0, height = 0, components = 0;
};
// Reads the size and component count only.
DecodedJpeg jpegInfo(const std::uint8_t* data, std::size_t size, const std::string& where);
// Decodes into out (at least height * stride bytes). `wantRgb`: 3-component images come out as RGB
// (libjpeg's own YCbCr->RGB), otherwise raw components.
DecodedJpeg decodeJpeg(const std::uint8_t* data, std::size_t size, bool wantRgb, std::uint8_t* out, std::size_t outSize,
                       std::size_t stride, const std::string& where);

// Decodes a PNG to 8-bit RGB rows (3 bytes a pixel, tightly packed). Throws std::runtime_error.
struct DecodedPng {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};
DecodedPng decodePng(const std::uint8_t* data, std::size_t size, const std::string& where);
// Reads the PNG header only (width, height); throws on a bad signature or IHDR.
DecodedPng pngInfo(const std::uint8_t* data, std::size_t size, const std::string& where);

// Reads a whole file; throws std::runtime_error naming the path.
std::vector<std::uint8_t> readFile(const std::string& path);

}  // namespace naovi::camera::detail
