// The scan hot path allocates nothing: the global operator new is replaced by one that counts.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "naovi/color/lut.h"
#include "naovi/scan/scanlines.h"
#include "scene_fixture.h"

namespace {
std::atomic<long> gAllocations{0};
}

void* operator new(std::size_t n) {
  ++gAllocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// The replacement new above allocates with malloc, so free is the matching release; GCC's
// -Wmismatched-new-delete (seen at -O1, once gtest's delete is inlined) only sees the names.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace naovi::scan {
namespace {

TEST(ScanHotPath, AllocatesNothing) {
  render::Scene s;
  s.observer = Eigen::Vector3d(0.5, 0.3, 0.1);
  s.ball = Eigen::Vector2d(1.6, 0.35);
  const auto r = testing::renderFrame(s, testing::naoCamera(0.0, 0.25));
  color::BitLut lut;
  lut.setBox(lut.findClass("green"), 40, 160, 80, 120, 65, 105);
  lut.setBox(lut.findClass("white"), 170, 255, 110, 150, 105, 150);
  lut.setBox(lut.findClass("orange"), 60, 220, 0, 80, 170, 255);
  const auto cls = lutClassifier(lut);
  ScanlineSegmenter seg(320, 240);
  ScanlineConfig adaptiveCfg;
  adaptiveCfg.adaptive = true;
  ScanlineSegmenter grid(320, 240, adaptiveCfg);  // the camera-aware grid, computed every frame
  RunLengthSegmenter rle(320, 240);
  std::vector<std::uint8_t> classes(320 * 240);
  const long before = gAllocations.load();
  for (int i = 0; i < 3; ++i) {
    const FieldBoundary fb = findFieldBoundary(r.image.view(), r.camera, cls);
    seg.segment(r.image.view(), fb, cls);
    seg.makeBlobs(1);
    grid.segment(r.image.view(), fb, cls, &r.camera);
    grid.makeBlobs(1);
    classifyImage(r.image.view(), cls, classes.data());
    rle.segment(classes.data());
    rle.makeBlobs(1);
  }
  EXPECT_EQ(gAllocations.load() - before, 0);
  EXPECT_GT(seg.runCount(), 0);
  int orange = 0;
  for (int i = 0; i < seg.blobCount(); ++i) orange += seg.blobs()[i].cls == lut.findClass("orange");
  EXPECT_EQ(orange, 1);
  EXPECT_TRUE(grid.adaptiveActive());
  EXPECT_GT(grid.runCount(), 0);
}

}  // namespace
}  // namespace naovi::scan
