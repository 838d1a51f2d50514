// Scanline segmentation against full-image classification, and runs + blobs against a CMVision-style
// classify / run-length / connected-components baseline, on one rendered QVGA frame (V3 camera, 0.5 m
// high, looking down the field at the ball, a robot and the yellow goal). All timings are compared as
// ratios within one run (docs/vision.md lists the figures).
//
//   BM_FullClassify          BitLut::classify of the whole frame (the colour stage's fast path)
//   BM_FullClassifyPerPixel  the same through the per-pixel classifier the scanlines use
//   BM_FieldBoundary         the field boundary alone
//   BM_ScanPipeline          horizon + field boundary (9 scanlines, RANSAC) + two-level scanline runs
//   BM_ScanPipelineReference the same with segmentReference (plain column walk, per-pixel classifier)
//   BM_ScanRunsBlobs         BM_ScanPipeline + blobs of the runs
//   BM_CmvisionBaseline      full classify + row run-length encoding + connected components + regions
//   BM_Grid4                 grid segmentation, every 4th pixel of every 4th row (table 8.1)
//   BM_FullClassifyPose      BM_FullClassify on the frames of three camera poses (scene.h)
//   BM_ScanPipelinePose      BM_ScanPipeline per pose: fixed 4/16/1/0, split adaptive (0.10 m and
//                            0.065 m balls), fixed 8/16/4/0 refined, single-step adaptive, split
//                            with upper step 4 and 10 line columns (grid reused / every frame; 0.065 m
//                            and 0.10 m)
#include <benchmark/benchmark.h>

#include <vector>

#include "naovi/color/lut.h"
#include "naovi/render/renderer.h"
#include "naovi/scan/scanlines.h"
#include "scene.h"

namespace {

using namespace naovi;

// The same rendered frames and LUT boxes as the callgrind driver (scan_ipp.cpp); pose 0 is the frame
// of the original benchmarks, 1 and 2 the camera pitched down a lot and nearly level (scene.h).
using Fixture = benchscene::Scene;
Fixture& fx(int pose = 0) { return benchscene::scene(pose); }

void BM_FullClassify(benchmark::State& st) {
  Fixture& f = fx();
  std::vector<std::uint8_t> out(320 * 240);
  for (auto _ : st) {
    f.lut.classify(f.image.view(), out.data(), 320);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_FullClassify);

void BM_FullClassifyPerPixel(benchmark::State& st) {
  Fixture& f = fx();
  std::vector<std::uint8_t> out(320 * 240);
  const auto cls = scan::lutClassifier(f.lut);
  for (auto _ : st) {
    scan::classifyImage(f.image.view(), cls, out.data());
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_FullClassifyPerPixel);

// Arguments: spacing below the boundary, spacing above it, rows between samples, rows sampled every
// row just below the boundary.
scan::ScanlineConfig config(const benchmark::State& st) {
  return scan::ScanlineConfig{static_cast<int>(st.range(0)), static_cast<int>(st.range(1)),
                              static_cast<int>(st.range(2)), static_cast<int>(st.range(3))};
}

// The field boundary alone (9 scanlines from the horizon, RANSAC, goal limit).
void BM_FieldBoundary(benchmark::State& st) {
  Fixture& f = fx();
  const auto cls = scan::lutClassifier(f.lut);
  for (auto _ : st) {
    const scan::FieldBoundary fb = scan::findFieldBoundary(f.image.view(), f.camera, cls);
    benchmark::DoNotOptimize(fb.ransac);
  }
}
BENCHMARK(BM_FieldBoundary);

void BM_ScanPipeline(benchmark::State& st) {
  Fixture& f = fx();
  const auto cls = scan::lutClassifier(f.lut);
  scan::ScanlineSegmenter seg(320, 240, config(st));
  for (auto _ : st) {
    const geometry::Horizon h = f.camera.horizon();
    benchmark::DoNotOptimize(h);
    const scan::FieldBoundary fb = scan::findFieldBoundary(f.image.view(), f.camera, cls);
    seg.segment(f.image.view(), fb, cls);
    benchmark::DoNotOptimize(seg.runCount());
  }
  st.counters["runs"] = seg.runCount();
  st.counters["samples"] = static_cast<double>(seg.samples());
}
BENCHMARK(BM_ScanPipeline)
    ->Args({4, 16, 1, 0})
    ->Args({4, 16, 2, 32})
    ->Args({4, 16, 4, 0})
    ->Args({4, 16, 4, 16})
    ->Args({8, 16, 4, 0})
    ->Args({8, 16, 4, 16})
    ->Args({8, 16, 4, 32});

// The plain column walk through the per-pixel classifier (segmentReference), same settings.
void BM_ScanPipelineReference(benchmark::State& st) {
  Fixture& f = fx();
  const auto cls = scan::lutClassifier(f.lut);
  scan::ScanlineSegmenter seg(320, 240, config(st));
  for (auto _ : st) {
    const geometry::Horizon h = f.camera.horizon();
    benchmark::DoNotOptimize(h);
    const scan::FieldBoundary fb = scan::findFieldBoundary(f.image.view(), f.camera, cls);
    seg.segmentReference(f.image.view(), fb, cls);
    benchmark::DoNotOptimize(seg.runCount());
  }
}
BENCHMARK(BM_ScanPipelineReference)->Args({4, 16, 1, 0})->Args({4, 16, 2, 0});

void BM_ScanRunsBlobs(benchmark::State& st) {
  Fixture& f = fx();
  const auto cls = scan::lutClassifier(f.lut);
  scan::ScanlineSegmenter seg(320, 240, config(st));
  for (auto _ : st) {
    const scan::FieldBoundary fb = scan::findFieldBoundary(f.image.view(), f.camera, cls);
    seg.segment(f.image.view(), fb, cls);
    seg.makeBlobs(1);
    benchmark::DoNotOptimize(seg.blobCount());
  }
  st.counters["blobs"] = seg.blobCount();
}
BENCHMARK(BM_ScanRunsBlobs)->Args({4, 16, 1, 0})->Args({4, 16, 2, 32})->Args({8, 16, 2, 32});

void BM_CmvisionBaseline(benchmark::State& st) {
  Fixture& f = fx();
  std::vector<std::uint8_t> out(320 * 240);
  scan::RunLengthSegmenter rle(320, 240);
  for (auto _ : st) {
    f.lut.classify(f.image.view(), out.data(), 320);
    rle.segment(out.data());
    rle.makeBlobs(1);
    benchmark::DoNotOptimize(rle.blobCount());
  }
  st.counters["runs"] = rle.runCount();
  st.counters["blobs"] = rle.blobCount();
}
BENCHMARK(BM_CmvisionBaseline);

void BM_Grid4(benchmark::State& st) {
  Fixture& f = fx();
  const auto cls = scan::lutClassifier(f.lut);
  scan::GridSegmenter grid(320, 240, 4);
  for (auto _ : st) {
    grid.segment(f.image.view(), cls);
    benchmark::DoNotOptimize(grid.runCount());
  }
}
BENCHMARK(BM_Grid4);

// ---- The camera-aware scan grid against full classification, per camera pose (arg 0: pose) ----

void BM_FullClassifyPose(benchmark::State& st) {
  Fixture& f = fx(static_cast<int>(st.range(0)));
  std::vector<std::uint8_t> out(320 * 240);
  for (auto _ : st) {
    f.lut.classify(f.image.view(), out.data(), 320);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_FullClassifyPose)->Arg(0)->Arg(1)->Arg(2);

// Arg 1: 0 the default fixed grid 4/16/1/0; 1 the split adaptive grid (defaults: 0.10 m ball, 0.05 m
// lines, spacing 2..16, ball step half the ball's height, 20 line columns, step 1..8, bands of 8 rows;
// upper scanlines as the fixed grid); 2 the same designed for the 2009 ball (0.065 m); 3 the fixed
// 8/16/4/0 refined; 4 the single-step adaptive grid of the fourth pass (0.065 m, ballStepFraction 0);
// 5 the split grid for 0.065 m with upper step 4 and 10 line columns; 6 mode 5 with the grid
// recomputed every frame (gridTolerance_px 0: what a camera that moves every frame costs); 7 the split
// grid for 0.10 m with upper step 4 and 10 line columns (the sixth pass's target setting).
scan::ScanlineConfig poseConfig(int mode) {
  scan::ScanlineConfig c;
  if (mode == 1 || mode == 2 || mode >= 4) c.adaptive = true;
  if (mode == 2 || (mode >= 4 && mode <= 6)) c.ballDiameter = 0.065;
  if (mode == 3) {
    c.lowerSpacing = 8;
    c.step = 4;
  }
  if (mode == 4) c.ballStepFraction = 0;
  if (mode >= 5) {
    c.step = 4;
    c.lineColumns = 10;
  }
  if (mode == 6) c.gridTolerance_px = 0;
  return c;
}

// Horizon + field boundary + runs (for the adaptive grid also the grid from the camera model).
void BM_ScanPipelinePose(benchmark::State& st) {
  Fixture& f = fx(static_cast<int>(st.range(0)));
  const auto cls = scan::lutClassifier(f.lut);
  scan::ScanlineSegmenter seg(320, 240, poseConfig(static_cast<int>(st.range(1))));
  for (auto _ : st) {
    const geometry::Horizon h = f.camera.horizon();
    benchmark::DoNotOptimize(h);
    const scan::FieldBoundary fb = scan::findFieldBoundary(f.image.view(), f.camera, cls);
    seg.segment(f.image.view(), fb, cls, &f.camera);
    benchmark::DoNotOptimize(seg.runCount());
  }
  st.counters["runs"] = seg.runCount();
  st.counters["samples"] = static_cast<double>(seg.samples());
}
BENCHMARK(BM_ScanPipelinePose)->ArgsProduct({{0, 1, 2}, {0, 1, 2, 3, 4, 5, 6, 7}});

}  // namespace

BENCHMARK_MAIN();
