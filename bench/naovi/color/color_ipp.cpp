// Classifies the QVGA frame N times with one variant, for callgrind (instructions per pixel):
//   valgrind --tool=callgrind --toggle-collect='naovi::color::*classifyRow*' naovi_color_ipp VARIANT N
// VARIANT: mask (3x256 fast path, mask image), index (3x256, class indices), plain (per-pixel
// reference loop, masks), cube (64^3, indices); and YUV to RGB of the frame (instructions per
// pixel):
//   valgrind --tool=callgrind --toggle-collect='naovi::toRgb*' naovi_color_ipp rgb N
//   valgrind --tool=callgrind --toggle-collect='*rgbPerPixel*' naovi_color_ipp rgb-pixel N
//   valgrind --tool=callgrind --toggle-collect='cv::cvtColor*' naovi_color_ipp rgb-opencv N
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "naovi/yuv.h"
#include "qvga.h"

// The per-pixel formula over the frame: the baseline for toRgb's frame path.
[[gnu::noinline]] void rgbPerPixel(const naovi::ImageView& v, std::uint8_t* out) {
  for (int r = 0; r < v.height; ++r) {
    const std::uint8_t* p = v.row(r);
    std::uint8_t* o = out + r * v.width * 3;
    for (int x = 0; x < v.width; x += 2, p += 4, o += 6) {
      const naovi::Rgb a = naovi::yuvToRgb(p[0], p[1], p[3]), b = naovi::yuvToRgb(p[2], p[1], p[3]);
      o[0] = a.r, o[1] = a.g, o[2] = a.b, o[3] = b.r, o[4] = b.g, o[5] = b.b;
    }
  }
}

int main(int argc, char** argv) {
  using namespace naovi::color;
  if (argc < 2) {
    std::fprintf(stderr, "usage: naovi_color_ipp mask|index|plain|cube|rgb|rgb-pixel|rgb-opencv [N]\n");
    return 2;
  }
  const int n = argc > 2 ? std::atoi(argv[2]) : 10;
  const naovi::Image img = qvgaFrame();
  const BitLut bits = eightClassLut();
  CubeLut cube(bits.classes());
  const naovi::ImageView v = img.view();
  std::vector<std::uint8_t> out(320 * 240 * 3);
  cv::setNumThreads(0);
  const cv::Mat cvIn(240, 320, CV_8UC2, const_cast<std::uint8_t*>(v.data));
  cv::Mat cvOut(240, 320, CV_8UC3, out.data());
  unsigned sum = 0;
  for (int i = 0; i < n; ++i) {
    if (!std::strcmp(argv[1], "mask"))
      bits.classify(v, out.data(), 320, ClassOutput::Mask);
    else if (!std::strcmp(argv[1], "index"))
      bits.classify(v, out.data(), 320, ClassOutput::Index);
    else if (!std::strcmp(argv[1], "plain"))
      for (int r = 0; r < 240; ++r)
        bits.classifyRowReference(v.row(r), 320, v.format, out.data() + r * 320, ClassOutput::Mask);
    else if (!std::strcmp(argv[1], "rgb"))
      naovi::toRgb(v, out.data(), 320 * 3);
    else if (!std::strcmp(argv[1], "rgb-pixel"))
      rgbPerPixel(v, out.data());
    else if (!std::strcmp(argv[1], "rgb-opencv"))
      cv::cvtColor(cvIn, cvOut, cv::COLOR_YUV2RGB_YUYV);
    else if (!std::strcmp(argv[1], "cube"))
      cube.classify(v, out.data(), 320, ClassOutput::Index);
    else
      return 2;
    sum += out[i % out.size()];
  }
  std::printf("%u pixels x %d, checksum %u\n", 320 * 240, n, sum);
  return 0;
}
