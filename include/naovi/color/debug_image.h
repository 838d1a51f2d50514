// Pictures of colour classes (for `naovi lut show` and debugging), written as PNG with libpng.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "naovi/color/lut.h"
#include "naovi/image.h"

namespace naovi::color {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // r, g, b per pixel, rows tightly packed
};

// The frame (converted with yuvToRgb) on the left and its classes in their display colours on the
// right (no class: dark grey 40, 40, 40). Rows are repeated round(pixelAspect) times so that the
// picture has square pixels (the B-Human 2009 frames: each row twice).
RgbImage classesSideBySide(const Classifier& lut, const ImageView& frame);

// Writes an 8-bit RGB PNG; throws std::runtime_error naming the path on failure.
void writePng(const std::string& path, const RgbImage& img);
// Writes a binary PGM (P5, maxval 255) of one byte per pixel.
void writePgm(const std::string& path, const ClassImage& img);

}  // namespace naovi::color
