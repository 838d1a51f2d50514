#include "naovi/scan/scanlines.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "scene_fixture.h"

namespace naovi::scan {
namespace {

using testing::exactClasses;
using testing::naoCamera;
using testing::Rendered;
using testing::renderFrame;

Rendered ballScene() {
  render::Scene s;
  s.observer = Eigen::Vector3d(0.5, 0.3, 0.1);
  s.ball = Eigen::Vector2d(1.6, 0.35);
  s.robots.push_back({Eigen::Vector2d(2.6, -0.6), render::RobotBlue});
  return renderFrame(s, naoCamera(0.0, 0.25));
}

TEST(ScanlineSegmenter, RunsTileEachScanlineAndMatchTheClasses) {
  const Rendered r = ballScene();
  const auto cls = exactClasses(r);
  const FieldBoundary fb = findFieldBoundary(r.image.view(), r.camera, cls);
  ASSERT_EQ(fb.status, FieldBoundary::Status::Found);
  ScanlineSegmenter seg(320, 240, ScanlineConfig{4, 16, 1});
  seg.segment(r.image.view(), fb, cls);
  ASSERT_FALSE(seg.truncated());
  long samples = 0;
  int lower = 0, upper = 0;
  for (const Scanline& s : seg.scanlines()) {
    (s.level == 0 ? lower : upper) += 1;
    const int boundary = static_cast<int>(fb.at(s.u + 0.5));
    EXPECT_EQ(s.level == 0 ? s.vTop : s.vBottom, boundary);
    if (s.level == 0) {
      EXPECT_EQ(s.vBottom, 240);
    }
    if (s.vTop >= s.vBottom) {
      EXPECT_EQ(s.runCount, 0);
      continue;
    }
    samples += s.vBottom - s.vTop;
    int v = s.vTop;
    for (int i = 0; i < s.runCount; ++i) {
      const scan::Run& run = seg.runs()[s.firstRun + i];
      EXPECT_EQ(run.u, s.u);
      EXPECT_EQ(run.start, v);
      EXPECT_LT(run.start, run.end);
      for (int row = run.start; row < run.end; ++row) ASSERT_EQ(run.cls, r.truth.classes[row * 320 + s.u]);
      if (i > 0) {
        EXPECT_NE(run.cls, seg.runs()[s.firstRun + i - 1].cls);
      }
      v = run.end;
    }
    EXPECT_EQ(v, s.vBottom);
  }
  EXPECT_EQ(lower, 80);
  EXPECT_EQ(upper, 20);
  EXPECT_EQ(seg.samples(), samples);
  // Far fewer samples than pixels: the point of scanlines.
  EXPECT_LT(seg.samples(), 320 * 240 / 3);
}

// Truth bounding box of the visible pixels of a class in the rendered map.
struct Box {
  int uMin = 1 << 30, uMax = -1, vMin = 1 << 30, vMax = -1;
};
Box classBox(const render::Truth& t, int cls) {
  Box b;
  for (int v = 0; v < t.height; ++v)
    for (int u = 0; u < t.width; ++u)
      if (t.classes[v * t.width + u] == cls) {
        b.uMin = std::min(b.uMin, u);
        b.uMax = std::max(b.uMax, u);
        b.vMin = std::min(b.vMin, v);
        b.vMax = std::max(b.vMax, v);
      }
  return b;
}

TEST(ScanlineSegmenter, BallBlobMatchesTruth) {
  const Rendered r = ballScene();
  const auto cls = exactClasses(r);
  const FieldBoundary fb = findFieldBoundary(r.image.view(), r.camera, cls);
  ScanlineSegmenter seg(320, 240);
  seg.segment(r.image.view(), fb, cls);
  seg.makeBlobs(render::Green);
  const Box truth = classBox(r.truth, render::Orange);
  ASSERT_GE(truth.uMax - truth.uMin, 8) << "the ball must be big enough for several scanlines";
  int orange = 0;
  for (int i = 0; i < seg.blobCount(); ++i) {
    const Blob& b = seg.blobs()[i];
    if (b.cls != render::Orange) continue;
    ++orange;
    // Scanlines every 4 columns: the blob's columns lie within the ball, at most 4 columns short.
    EXPECT_GE(b.uMin, truth.uMin);
    EXPECT_LE(b.uMin, truth.uMin + 4);
    EXPECT_LE(b.uMax, truth.uMax);
    EXPECT_GE(b.uMax, truth.uMax - 4);
    EXPECT_NEAR(b.vMin, truth.vMin, 2);
    EXPECT_NEAR(b.vMax, truth.vMax, 2);
  }
  EXPECT_EQ(orange, 1);
  for (const auto& o : r.truth.objects)
    if (o.kind == "ball") {
      EXPECT_GE(o.image.x(), truth.uMin);
      EXPECT_LE(o.image.x(), truth.uMax + 1);
    }
}

TEST(RunLengthSegmenter, BlobsMatchTruthExactly) {
  const Rendered r = ballScene();
  std::vector<std::uint8_t> classes(320 * 240);
  classifyImage(r.image.view(), exactClasses(r), classes.data());
  EXPECT_EQ(classes, r.truth.classes);
  RunLengthSegmenter rle(320, 240);
  rle.segment(classes.data());
  // Every row's runs tile the row.
  int run = 0;
  for (int v = 0; v < 240; ++v) {
    int u = 0;
    while (run < rle.runCount() && rle.runs()[run].u == v) {
      EXPECT_EQ(rle.runs()[run].start, u);
      u = rle.runs()[run].end;
      ++run;
    }
    EXPECT_EQ(u, 320);
  }
  EXPECT_EQ(run, rle.runCount());
  rle.makeBlobs(render::Green);
  const Box truth = classBox(r.truth, render::Orange);
  long orangePixels = std::count(classes.begin(), classes.end(), render::Orange);
  int found = 0;
  for (int i = 0; i < rle.blobCount(); ++i) {
    const Blob& b = rle.blobs()[i];
    if (b.cls != render::Orange) continue;
    ++found;
    EXPECT_EQ(b.uMin, truth.uMin);
    EXPECT_EQ(b.uMax, truth.uMax);
    EXPECT_EQ(b.vMin, truth.vMin);
    EXPECT_EQ(b.vMax, truth.vMax);
    EXPECT_EQ(b.samples, orangePixels);
  }
  EXPECT_EQ(found, 1);
}

TEST(RunLengthSegmenter, SeparatesTouchingDiagonals) {
  // 4-connectivity: two pixels touching only at a corner are two blobs.
  std::vector<std::uint8_t> m = {1, 0, 0, 0,  //
                                 0, 1, 0, 0,  //
                                 0, 1, 1, 0};
  RunLengthSegmenter rle(4, 3);
  rle.segment(m.data());
  rle.makeBlobs();
  ASSERT_EQ(rle.blobCount(), 2);
  EXPECT_EQ(rle.blobs()[0].samples, 1);
  EXPECT_EQ(rle.blobs()[1].samples, 3);
  EXPECT_EQ(rle.blobs()[1].vMax, 2);
  EXPECT_EQ(rle.blobs()[1].uMax, 2);
}

TEST(GridSegmenter, RowsSampledEveryNth) {
  const Rendered r = ballScene();
  GridSegmenter grid(320, 240, 4);
  grid.segment(r.image.view(), exactClasses(r));
  int rows = 0, lastRow = -1;
  for (int i = 0; i < grid.runCount(); ++i) {
    const scan::Run& run = grid.runs()[i];
    if (run.u != lastRow) {
      EXPECT_EQ(run.start, 0);
      EXPECT_EQ(run.u % 4, 0);
      lastRow = run.u;
      ++rows;
    }
    EXPECT_EQ(run.cls, r.truth.classes[run.u * 320 + run.start]);
  }
  EXPECT_EQ(rows, 60);
}

TEST(Segmenters, BadInput) {
  EXPECT_THROW(ScanlineSegmenter(0, 240), std::invalid_argument);
  EXPECT_THROW(ScanlineSegmenter(320, 240, ScanlineConfig{0, 16, 1}), std::invalid_argument);
  EXPECT_THROW(GridSegmenter(320, 240, 0), std::invalid_argument);
  EXPECT_THROW(RunLengthSegmenter(-1, 3), std::invalid_argument);
  const Rendered r = ballScene();
  const FieldBoundary fb = findFieldBoundary(r.image.view(), r.camera, exactClasses(r));
  ScanlineSegmenter small(160, 120);
  EXPECT_THROW(small.segment(r.image.view(), fb, exactClasses(r)), std::invalid_argument);
  GridSegmenter g(160, 120, 2);
  EXPECT_THROW(g.segment(r.image.view(), exactClasses(r)), std::invalid_argument);
}

TEST(ScanlineSegmenter, SkyGivesNoRuns) {
  render::Scene s;
  const Rendered r = renderFrame(s, naoCamera(0, -0.7));
  const FieldBoundary fb = findFieldBoundary(r.image.view(), r.camera, exactClasses(r));
  ASSERT_EQ(fb.status, FieldBoundary::Status::NoGround);
  ScanlineSegmenter seg(320, 240);
  seg.segment(r.image.view(), fb, exactClasses(r));
  EXPECT_EQ(seg.runCount(), 0);
  seg.makeBlobs();
  EXPECT_EQ(seg.blobCount(), 0);
}

// setBounds steps the boundary and limit lines across the columns in fixed point and falls back to
// the double expression near integer rows: every scanline's rows must still be exactly
// static_cast<int>(FieldBoundary::at / limitAt). Lines through multiples of 1/8 row (so that many
// columns land exactly on or just beside an integer row), level and steep lines, lines far outside the
// image (the all-double path); the fixed grid and the adaptive segmenter's finer columns.
TEST(ScanlineSegmenter, BoundsAreTheBoundaryRowsOfAnyLine) {
  Image img(320, 240);
  const std::vector<std::uint8_t> classes(320 * 240, 0);
  const ClassMapClassifier cls{classes.data(), 320};
  ScanlineConfig adaptive;
  adaptive.adaptive = true;
  ScanlineSegmenter fixed(320, 240, ScanlineConfig{4, 16, 1}), fine(320, 240, adaptive);
  unsigned seed = 12345;
  const auto next = [&seed](int lo, int hi) {
    seed = seed * 1103515245u + 12345u;
    return lo + static_cast<int>((seed >> 8) % static_cast<unsigned>(hi - lo + 1));
  };
  int checked = 0;
  for (int t = 0; t < 400; ++t) {
    FieldBoundary fb;
    fb.status = FieldBoundary::Status::Found;
    fb.width = 320;
    fb.height = 240;
    fb.model = FieldBoundaryConfig::Model::Ransac;
    const double scale = t % 50 == 49 ? 1e7 : t % 10 == 9 ? 64.0 : 1.0;  // far and steep lines too
    fb.ransac = geometry::ImageLine{scale * next(-400, 2400) / 8.0, scale * next(-400, 2400) / 8.0};
    if (t % 7 == 0) fb.ransac.vRight = fb.ransac.vLeft;  // level, often on an integer row
    fb.limit = geometry::ImageLine{next(-800, 1600) / 8.0, next(-800, 1600) / 8.0};
    if (t % 11 == 0) fb.limit.vRight = fb.limit.vLeft;  // a level goal-height limit too
    for (ScanlineSegmenter* seg : {&fixed, &fine}) {
      seg->segment(img.view(), fb, cls);
      for (const Scanline& s : seg->scanlines()) {
        const int boundary = static_cast<int>(fb.at(s.u + 0.5));
        if (s.level == 0) {
          ASSERT_EQ(s.vTop, boundary) << "line " << t << " column " << s.u;
        } else {
          ASSERT_EQ(s.vBottom, boundary) << "line " << t << " column " << s.u;
          ASSERT_EQ(s.vTop, static_cast<int>(fb.limitAt(s.u + 0.5))) << "line " << t << " column " << s.u;
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 400 * 200);
}

}  // namespace
}  // namespace naovi::scan
