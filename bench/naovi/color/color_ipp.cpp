// Classifies the QVGA frame N times with one variant, for callgrind (instructions per pixel):
//   valgrind --tool=callgrind --toggle-collect='naovi::color::*classifyRow*' naovi_color_ipp VARIANT N
// VARIANT: mask (3x256 fast path, mask image), index (3x256, class indices), plain (per-pixel
// reference loop, masks), cube (64^3, indices).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "qvga.h"

int main(int argc, char** argv) {
  using namespace naovi::color;
  if (argc < 2) {
    std::fprintf(stderr, "usage: naovi_color_ipp mask|index|plain|cube [N]\n");
    return 2;
  }
  const int n = argc > 2 ? std::atoi(argv[2]) : 10;
  const naovi::Image img = qvgaFrame();
  const BitLut bits = eightClassLut();
  CubeLut cube(bits.classes());
  const naovi::ImageView v = img.view();
  std::vector<std::uint8_t> out(320 * 240);
  unsigned sum = 0;
  for (int i = 0; i < n; ++i) {
    if (!std::strcmp(argv[1], "mask"))
      bits.classify(v, out.data(), 320, ClassOutput::Mask);
    else if (!std::strcmp(argv[1], "index"))
      bits.classify(v, out.data(), 320, ClassOutput::Index);
    else if (!std::strcmp(argv[1], "plain"))
      for (int r = 0; r < 240; ++r)
        bits.classifyRowReference(v.row(r), 320, v.format, out.data() + r * 320, ClassOutput::Mask);
    else if (!std::strcmp(argv[1], "cube"))
      cube.classify(v, out.data(), 320, ClassOutput::Index);
    else
      return 2;
    sum += out[i % out.size()];
  }
  std::printf("%u pixels x %d, checksum %u\n", 320 * 240, n, sum);
  return 0;
}
