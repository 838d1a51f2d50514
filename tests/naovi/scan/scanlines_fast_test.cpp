// ScanlineSegmenter::segment (key comparison, pointer walk) against segmentReference (the plain column
// walk through the per-pixel classifier), and what a coarser vertical step loses on rendered frames.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

#include "naovi/color/lut.h"
#include "naovi/scan/scanlines.h"
#include "scene_fixture.h"

namespace naovi::scan {
namespace {

using testing::boxLut;
using testing::naoCamera;
using testing::Rendered;
using testing::renderFrame;
using testing::toUyvy;

color::CubeLut cubeOf(const color::BitLut& bits) {
  color::CubeLut cube;
  for (int y = 0; y < 64; ++y)
    for (int u = 0; u < 64; ++u)
      for (int v = 0; v < 64; ++v)
        cube.set(y, u, v,
                 bits.classIndex(static_cast<std::uint8_t>(4 * y + 2), static_cast<std::uint8_t>(4 * u + 2),
                                 static_cast<std::uint8_t>(4 * v + 2)));
  return cube;
}

std::vector<Rendered> scenes() {
  std::vector<Rendered> out;
  render::Scene s;
  s.observer = Eigen::Vector3d(0.8, 0.2, 0.0);
  s.ball = Eigen::Vector2d(1.9, 0.1);
  s.robots.push_back({Eigen::Vector2d(2.4, -0.5), render::RobotBlue});
  s.effects.noiseSigma = 3;
  s.effects.blurPasses = 1;
  out.push_back(renderFrame(s, naoCamera(0.05, 0.22)));
  render::Scene t;
  t.observer = Eigen::Vector3d(-1.5, -1.0, 0.6);
  t.ball = Eigen::Vector2d(-0.5, -0.6);
  t.effects.noiseSigma = 6;
  out.push_back(renderFrame(t, naoCamera(0.3, 0.15, 0.05)));
  return out;
}

template <class Cls>
void expectSame(const ImageView& img, const FieldBoundary& fb, const Cls& cls, const ScanlineConfig& cfg) {
  ScanlineSegmenter a(img.width, img.height, cfg), b(img.width, img.height, cfg);
  a.segment(img, fb, cls);
  b.segmentReference(img, fb, cls);
  ASSERT_EQ(a.runCount(), b.runCount());
  EXPECT_EQ(a.samples(), b.samples());
  EXPECT_FALSE(a.truncated());
  for (int i = 0; i < a.runCount(); ++i) {
    const scan::Run &x = a.runs()[i], &y = b.runs()[i];
    ASSERT_TRUE(x.u == y.u && x.start == y.start && x.end == y.end && x.cls == y.cls && x.level == y.level)
        << "run " << i;
  }
  ASSERT_EQ(a.scanlines().size(), b.scanlines().size());
  for (std::size_t k = 0; k < a.scanlines().size(); ++k) {
    const Scanline &x = a.scanlines()[k], &y = b.scanlines()[k];
    EXPECT_TRUE(x.u == y.u && x.vTop == y.vTop && x.vBottom == y.vBottom && x.firstRun == y.firstRun &&
                x.runCount == y.runCount && x.level == y.level)
        << "scanline " << k;
  }
}

TEST(ScanlineSegmenterFast, SameRunsAsTheReferenceWalk) {
  const color::BitLut bits = boxLut();
  const color::CubeLut cube = cubeOf(bits);
  int twoBitSamples = 0;
  for (const Rendered& r : scenes()) {
    const Image uyvy = toUyvy(r.image);
    for (int u = 0; u < 320; u += 3)
      for (int v = 0; v < 240; v += 3) {
        const ImageView iv = r.image.view();
        const auto m = bits.mask(iv.y(u, v), iv.cb(u, v), iv.cr(u, v));
        twoBitSamples += (m & (m - 1)) != 0;
      }
    const ClassMapClassifier exact{r.truth.classes.data(), r.truth.width};
    const FieldBoundary fb = findFieldBoundary(r.image.view(), r.camera, exact);
    ASSERT_EQ(fb.status, FieldBoundary::Status::Found);
    for (const ScanlineConfig& cfg :
         {ScanlineConfig{4, 16, 1}, ScanlineConfig{4, 16, 2}, ScanlineConfig{8, 16, 3}, ScanlineConfig{1, 1, 1},
          ScanlineConfig{3, 7, 5}, ScanlineConfig{5, 9, 300}, ScanlineConfig{4, 16, 2, 24}, ScanlineConfig{8, 16, 3, 1},
          ScanlineConfig{6, 10, 4, 1000}}) {
      SCOPED_TRACE(::testing::Message() << cfg.lowerSpacing << "/" << cfg.upperSpacing << "/" << cfg.step << "/"
                                        << cfg.fineRows);
      expectSame(r.image.view(), fb, lutClassifier(bits), cfg);
      expectSame(uyvy.view(), fb, lutClassifier(bits), cfg);
      expectSame(r.image.view(), fb, lutClassifier(cube), cfg);
      expectSame(r.image.view(), fb, exact, cfg);
    }
  }
  // The overlap of white and yellow is actually exercised (keys differ, class the same).
  EXPECT_GT(twoBitSamples, 0);
}

// With a fine part below the boundary: the sample rows are vTop .. vTop + fineRows - 1, then every
// step-th row; blob sample counts follow that pattern (without refinement: the runs' edges are on the
// grid rows).
TEST(ScanlineSegmenterFast, FineRowsSamplePatternAndBlobSamples) {
  const Rendered r = scenes()[0];
  const ClassMapClassifier exact{r.truth.classes.data(), r.truth.width};
  const FieldBoundary fb = findFieldBoundary(r.image.view(), r.camera, exact);
  ScanlineConfig cfg{4, 16, 3, 10};
  cfg.refine = false;
  ScanlineSegmenter seg(320, 240, cfg);
  seg.segment(r.image.view(), fb, exact);
  seg.makeBlobs(0);
  long samples = 0, classified = 0;
  for (const Scanline& s : seg.scanlines()) {
    std::vector<int> rows;
    for (int v = s.vTop; v < s.vBottom; v += (s.level == 0 && v < s.vTop + cfg.fineRows) ? 1 : cfg.step)
      rows.push_back(v);
    samples += static_cast<long>(rows.size());
    for (int i = 0; i < s.runCount; ++i) {
      const scan::Run& run = seg.runs()[s.firstRun + i];
      for (int v : rows) {
        if (v < run.start || v >= run.end) continue;
        EXPECT_EQ(run.cls, r.truth.classes[v * 320 + s.u]);
        classified += run.cls != 0;
      }
    }
  }
  EXPECT_EQ(seg.samples(), samples);
  long inBlobs = 0;
  for (int b = 0; b < seg.blobCount(); ++b) inBlobs += seg.blobs()[b].samples;
  EXPECT_EQ(inBlobs, classified);
  EXPECT_THROW(ScanlineSegmenter(320, 240, ScanlineConfig{4, 16, 2, -1}), std::invalid_argument);
}

// With refinement (the default), a coarse step keeps the exact edges: every run starts on a row of its
// class right after a row of the previous run's class, every edge is also an edge of the step-1 walk,
// and the samples are the grid rows plus the rows of the refined intervals (fewer than step 1 takes).
TEST(ScanlineSegmenterFast, RefinedRunsHaveExactEdges) {
  for (const Rendered& r : scenes()) {
    const ClassMapClassifier exact{r.truth.classes.data(), r.truth.width};
    const FieldBoundary fb = findFieldBoundary(r.image.view(), r.camera, exact);
    for (const ScanlineConfig& cfg :
         {ScanlineConfig{4, 16, 4}, ScanlineConfig{4, 16, 3, 12}, ScanlineConfig{8, 8, 7}}) {
      SCOPED_TRACE(::testing::Message() << cfg.step << "/" << cfg.fineRows);
      ScanlineSegmenter one(320, 240, ScanlineConfig{cfg.lowerSpacing, cfg.upperSpacing, 1});
      one.segment(r.image.view(), fb, exact);
      ScanlineSegmenter seg(320, 240, cfg);
      seg.segment(r.image.view(), fb, exact);
      ScanlineConfig gridOnly = cfg;
      gridOnly.refine = false;
      ScanlineSegmenter grid(320, 240, gridOnly);
      grid.segment(r.image.view(), fb, exact);
      EXPECT_GT(seg.samples(), grid.samples());
      EXPECT_LT(seg.samples(), one.samples());
      int edges = 0, offGrid = 0;
      for (std::size_t k = 0; k < seg.scanlines().size(); ++k) {
        const Scanline& s = seg.scanlines()[k];
        const Scanline& t = one.scanlines()[k];
        ASSERT_EQ(s.u, t.u);
        for (int i = 0; i < s.runCount; ++i) {
          const scan::Run& run = seg.runs()[s.firstRun + i];
          EXPECT_EQ(run.start, i == 0 ? s.vTop : seg.runs()[s.firstRun + i - 1].end);
          EXPECT_LT(run.start, run.end);
          EXPECT_EQ(run.cls, r.truth.classes[run.start * 320 + s.u]);
          if (i == 0) continue;
          ++edges;
          offGrid += (run.start - s.vTop) % cfg.step != 0;
          EXPECT_EQ(seg.runs()[s.firstRun + i - 1].cls, r.truth.classes[(run.start - 1) * 320 + s.u]);
          bool inOne = false;
          for (int j = 1; j < t.runCount && !inOne; ++j) inOne = one.runs()[t.firstRun + j].start == run.start;
          EXPECT_TRUE(inOne) << "edge at row " << run.start << " of column " << s.u;
        }
      }
      EXPECT_GT(edges, 50);
      EXPECT_GT(offGrid, edges / 4);  // the edges are not just the grid rows
    }
  }
}

TEST(ScanlineSegmenterFast, EmptyBoundaryGivesNoRuns) {
  const Rendered r = scenes()[0];
  FieldBoundary fb;  // NoGreen: boundary and limit at the bottom
  fb.width = 320;
  fb.height = 240;
  ScanlineSegmenter seg(320, 240);
  seg.segment(r.image.view(), fb, lutClassifier(boxLut()));
  EXPECT_EQ(seg.runCount(), 0);
  EXPECT_EQ(seg.samples(), 0);
}

// What a coarser vertical step (with refinement, the default) or wider spacing loses against step 1, on rendered frames
// with exact classes: the runs of white (lines) and orange (ball) along the lower scanlines that no sample of the
// coarser walk hits, split by run length. Printed for docs/vision.md; the assertion is only that runs of one row are
// the ones that go (a run of length >= step always contains a sample).
TEST(ScanlineSegmenterFast, WhatACoarserStepLoses) {
  std::vector<Rendered> rs;
  for (int i = 0; i < 6; ++i) {
    render::Scene s;
    s.observer = Eigen::Vector3d(-2.0 + 0.7 * i, -1.2 + 0.4 * i, 0.3 * i);
    s.ball = Eigen::Vector2d(-0.5 + 0.4 * i, 0.2);
    rs.push_back(renderFrame(s, naoCamera(0.1 * i - 0.2, 0.12 + 0.03 * i)));
  }
  struct Coarse {
    int spacing, step, fineRows;
  };
  for (const Coarse co :
       {Coarse{4, 2, 0}, Coarse{4, 3, 0}, Coarse{4, 4, 0}, Coarse{4, 2, 16}, Coarse{4, 2, 32}, Coarse{4, 3, 32},
        Coarse{4, 4, 16}, Coarse{4, 4, 32}, Coarse{4, 6, 0}, Coarse{8, 4, 0}, Coarse{8, 4, 32}}) {
    const int step = co.step;
    long lost[2][3] = {}, total[2][3] = {};  // [white, orange][length 1, 2, >= 3]
    long samplesCoarse = 0, samplesFine = 0;
    for (const Rendered& r : rs) {
      const ClassMapClassifier exact{r.truth.classes.data(), r.truth.width};
      const FieldBoundary fb = findFieldBoundary(r.image.view(), r.camera, exact);
      ScanlineSegmenter fine(320, 240, ScanlineConfig{co.spacing, 16, 1}),
          coarse(320, 240, ScanlineConfig{co.spacing, 16, step, co.fineRows});
      fine.segment(r.image.view(), fb, exact);
      coarse.segment(r.image.view(), fb, exact);
      samplesCoarse += coarse.samples();
      samplesFine += fine.samples();
      for (std::size_t k = 0; k < fine.scanlines().size(); ++k) {
        const Scanline& a = fine.scanlines()[k];
        const Scanline& b = coarse.scanlines()[k];
        if (a.level != 0) continue;
        for (int i = 0; i < a.runCount; ++i) {
          const scan::Run& run = fine.runs()[a.firstRun + i];
          const int which = run.cls == 2 ? 0 : run.cls == 3 ? 1 : -1;
          if (which < 0) continue;
          const int len = run.end - run.start, bucket = len >= 3 ? 2 : len - 1;
          ++total[which][bucket];
          bool hit = false;
          for (int j = 0; j < b.runCount && !hit; ++j) {
            const scan::Run& c = coarse.runs()[b.firstRun + j];
            hit = c.cls == run.cls && c.start < run.end && run.start < c.end;
          }
          if (!hit) ++lost[which][bucket];
          if (len >= step || run.start < b.vTop + co.fineRows) {
            EXPECT_TRUE(hit) << "a run of " << len << " rows was missed at step " << step;
          }
        }
      }
    }
    std::printf(
        "spacing %d, step %d, fine rows %d: white runs lost (length 1 / 2 / >=3): %ld/%ld %ld/%ld %ld/%ld; orange "
        "%ld/%ld %ld/%ld %ld/%ld; samples %.0f %% of step 1\n",
        co.spacing, step, co.fineRows, lost[0][0], total[0][0], lost[0][1], total[0][1], lost[0][2], total[0][2],
        lost[1][0], total[1][0], lost[1][1], total[1][1], lost[1][2], total[1][2],
        100.0 * static_cast<double>(samplesCoarse) / static_cast<double>(samplesFine));
  }
}

}  // namespace
}  // namespace naovi::scan
