// Full-image classification of a QVGA frame: the 768-byte bit LUT (fast path and plain per-pixel loop)
// vs eight cv::inRange calls and their combination into a class mask, vs the 64^3 table.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "naovi/color/calibrate.h"
#include "naovi/color/lut.h"
#include "naovi/yuv.h"
#include "qvga.h"

using namespace naovi;
using namespace naovi::color;

namespace {

const Image& frame() {
  static const Image f = qvgaFrame();
  return f;
}
const BitLut& bits() {
  static const BitLut l = eightClassLut();
  return l;
}
const CubeLut& cube() {
  static const CubeLut c = [] {
    // The same classes as a 64^3 table (cell centres classified by the bit LUT).
    CubeLut c(bits().classes());
    for (int y = 0; y < 64; ++y)
      for (int u = 0; u < 64; ++u)
        for (int v = 0; v < 64; ++v) c.set(y, u, v, bits().classIndex(4 * y + 1, 4 * u + 1, 4 * v + 1));
    return c;
  }();
  return c;
}

void BM_BitLutMask(benchmark::State& st) {
  std::vector<std::uint8_t> out(320 * 240);
  for (auto _ : st) {
    bits().classify(frame().view(), out.data(), 320, ClassOutput::Mask);
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(st.iterations() * 320 * 240);
}
BENCHMARK(BM_BitLutMask);

void BM_BitLutIndex(benchmark::State& st) {
  std::vector<std::uint8_t> out(320 * 240);
  for (auto _ : st) {
    bits().classify(frame().view(), out.data(), 320, ClassOutput::Index);
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(st.iterations() * 320 * 240);
}
BENCHMARK(BM_BitLutIndex);

// Baseline: the plain per-pixel loop (Y[y] & U[u] & V[v] for each luma sample).
void BM_BitLutPlainLoop(benchmark::State& st) {
  std::vector<std::uint8_t> out(320 * 240);
  const ImageView v = frame().view();
  for (auto _ : st) {
    for (int r = 0; r < 240; ++r)
      bits().classifyRowReference(v.row(r), 320, v.format, out.data() + r * 320, ClassOutput::Mask);
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(st.iterations() * 320 * 240);
}
BENCHMARK(BM_BitLutPlainLoop);

void BM_CubeIndex(benchmark::State& st) {
  std::vector<std::uint8_t> out(320 * 240);
  for (auto _ : st) {
    cube().classify(frame().view(), out.data(), 320, ClassOutput::Index);
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(st.iterations() * 320 * 240);
}
BENCHMARK(BM_CubeIndex);

void BM_CubeMask(benchmark::State& st) {
  std::vector<std::uint8_t> out(320 * 240);
  for (auto _ : st) {
    cube().classify(frame().view(), out.data(), 320, ClassOutput::Mask);
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(st.iterations() * 320 * 240);
}
BENCHMARK(BM_CubeMask);

// Baseline: eight cv::inRange calls (one box per class: the 48 comparisons per pixel) on the frame as
// a 3-channel YUV image (made outside the timed loop, in OpenCV's favour) and their combination into
// the same class mask (bitwise and with the class bit, or into the result).
void BM_InRange8(benchmark::State& st) {
  cv::setNumThreads(0);
  const ImageView v = frame().view();
  cv::Mat yuv(240, 320, CV_8UC3);
  for (int r = 0; r < 240; ++r)
    for (int x = 0; x < 320; ++x) yuv.at<cv::Vec3b>(r, x) = cv::Vec3b(v.y(x, r), v.cb(x, r), v.cr(x, r));
  std::vector<cv::Scalar> lo, hi;
  for (int k = 1; k <= 8; ++k) {
    int l[3] = {255, 255, 255}, h[3] = {0, 0, 0};
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < 256; ++i)
        if (bits().table(c)[i] & (1 << (k - 1))) l[c] = std::min(l[c], i), h[c] = std::max(h[c], i);
    lo.emplace_back(l[0], l[1], l[2]);
    hi.emplace_back(h[0], h[1], h[2]);
  }
  cv::Mat mask(240, 320, CV_8U), m(240, 320, CV_8U);
  for (auto _ : st) {
    mask.setTo(0);
    for (int k = 0; k < 8; ++k) {
      cv::inRange(yuv, lo[k], hi[k], m);
      cv::bitwise_and(m, cv::Scalar(1 << k), m);
      cv::bitwise_or(mask, m, mask);
    }
    benchmark::DoNotOptimize(mask.data);
  }
  st.SetItemsProcessed(st.iterations() * 320 * 240);
}
BENCHMARK(BM_InRange8);

void BM_YuvToRgbFrame(benchmark::State& st) {
  std::vector<std::uint8_t> out(320 * 240 * 3);
  for (auto _ : st) {
    toRgb(frame().view(), out.data(), 320 * 3);
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(st.iterations() * 320 * 240);
}
BENCHMARK(BM_YuvToRgbFrame);

// Baselines for the frame conversion: the per-pixel formula (yuvToRgb, what toRgb computed before
// its MMX path) and OpenCV's cvtColor (other coefficients and rounding; single-threaded, as on the
// Geode, whose i386 OpenCV has no thread pool that works without SSE).
void BM_YuvToRgbPerPixel(benchmark::State& st) {
  std::vector<std::uint8_t> out(320 * 240 * 3);
  const ImageView v = frame().view();
  for (auto _ : st) {
    for (int r = 0; r < 240; ++r) {
      const std::uint8_t* p = v.row(r);
      std::uint8_t* o = out.data() + r * 320 * 3;
      for (int x = 0; x < 320; x += 2, p += 4, o += 6) {
        const Rgb a = yuvToRgb(p[0], p[1], p[3]), b = yuvToRgb(p[2], p[1], p[3]);
        o[0] = a.r, o[1] = a.g, o[2] = a.b, o[3] = b.r, o[4] = b.g, o[5] = b.b;
      }
    }
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(st.iterations() * 320 * 240);
}
BENCHMARK(BM_YuvToRgbPerPixel);

void BM_YuvToRgbOpenCv(benchmark::State& st) {
  cv::setNumThreads(0);
  const cv::Mat in(240, 320, CV_8UC2, const_cast<std::uint8_t*>(frame().view().data));
  cv::Mat out(240, 320, CV_8UC3);
  for (auto _ : st) {
    cv::cvtColor(in, out, cv::COLOR_YUV2RGB_YUYV);
    benchmark::DoNotOptimize(out.data);
  }
  st.SetItemsProcessed(st.iterations() * 320 * 240);
}
BENCHMARK(BM_YuvToRgbOpenCv);

void BM_YuvToHslFrame(benchmark::State& st) {
  std::vector<std::uint8_t> out(320 * 240 * 3);
  for (auto _ : st) {
    toHsl(frame().view(), out.data(), 320 * 3);
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(st.iterations() * 320 * 240);
}
BENCHMARK(BM_YuvToHslFrame);

// Recalibration from one QVGA frame starting from the shipped LUT's centroids.
void BM_Recalibrate(benchmark::State& st) {
  cv::setNumThreads(0);
  const std::string path = std::string(NAOKIT_SOURCE_DIR) + "/data/luts/field2009.lut";
  const auto prev = loadCentroids(path, defaultClasses2009());
  for (auto _ : st) {
    auto r = calibrate({frame().view()}, {}, prev);
    benchmark::DoNotOptimize(r.cube.cells().data());
  }
}
BENCHMARK(BM_Recalibrate)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
