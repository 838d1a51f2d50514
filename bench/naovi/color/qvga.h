// A QVGA (320x240) YUYV frame for the benchmarks: B-Human 2009 frame 0 with every second macropixel
// of each row (real colours), or, without the data, a synthetic field-like pattern.
#pragma once

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "naovi/color/lut.h"
#include "naovi/image.h"

inline naovi::Image qvgaFrame() {
  const char* env = std::getenv("NAOKIT_DATA_DIR");
  const std::string dir = env ? env : NAOKIT_DATA_DIR_DEFAULT;
  std::ifstream in(dir + "/bhuman2009/yuyv_640x240/frame_000_t486749.yuyv", std::ios::binary);
  std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  naovi::Image img(320, 240);
  for (int r = 0; r < 240; ++r)
    for (int m = 0; m < 160; ++m)
      for (int k = 0; k < 4; ++k)
        img.row(r)[4 * m + k] = b.size() == 307200 ? static_cast<std::uint8_t>(b[r * 1280 + 8 * m + k])
                                                   : static_cast<std::uint8_t>((r * 7 + m * 13 + k * 61) & 0xff);
  return img;
}

// The shipped 3x256 LUT with an eighth class (black: a box of dark colours) so that all 8 bits are used.
inline naovi::color::BitLut eightClassLut() {
  using namespace naovi::color;
  const BitLut f = loadBitLut(std::string(NAOKIT_SOURCE_DIR) + "/data/luts/field2009.lut");
  auto cls = f.classes();
  cls.push_back({"black", {0, 0, 0}});
  BitLut lut(cls);
  for (int c = 0; c < 3; ++c) {
    lut.table(c) = f.table(c);
  }
  lut.tablesChanged();
  lut.setBox(8, 0, 40, 100, 156, 100, 156);
  return lut;
}
