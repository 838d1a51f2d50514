// Robots against rendered truth: detection (team, foot point), and the view classifier (k-means)
// trained on one set of rendered images and tested on another.
#include "naovi/detect/robots.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "../detect_lines/frame_fixture.h"
#include "naovi/render/robot_view_samples.h"
#include "naovi/render/robot_views.h"

namespace naovi::detect {
namespace {

using testing::ContextView;
using testing::ScannedFrame;
using testing::v3Camera;

constexpr double kPi = 3.14159265358979323846;

// Renders the scene, paints the posed robots and scans the frame with the LUT (noisy pixels).
std::unique_ptr<ScannedFrame> robotFrame(const render::Scene& scene, const geometry::CameraModel& camera,
                                         const std::vector<render::PosedRobot>& robots,
                                         std::vector<render::PaintedRobot>& painted) {
  auto f = std::make_unique<ScannedFrame>();
  f->scene = scene;
  f->camera = camera;
  render::renderScene(f->scene, f->camera, f->image, f->truth);
  painted = render::paintRobots(robots, f->scene, f->camera, f->image, f->truth);
  const ImageView view = f->image.view();
  f->scan = std::make_unique<scan::ScanlineSegmenter>(view.width, view.height);
  const auto cls = scan::lutClassifier(f->lut);
  f->boundary = scan::findFieldBoundary(view, f->camera, cls);
  f->scan->segment(view, f->boundary, cls);
  f->ctx.lut = &f->lut;
  f->ctx.ids = ClassIds::fromLut(f->lut);
  f->ctx.camera = &f->camera;
  f->ctx.boundary = &f->boundary;
  f->ctx.scan = f->scan.get();
  return f;
}

using render::RobotViewSample;

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(Robots, DetectionOnRenderedFrames) {
#if defined(__i386__) || defined(__SANITIZE_ADDRESS__)
  const int frames = 12;  // qemu emulates the x87 in software: a rendered frame takes seconds
#else
  const int frames = 60;
#endif
  render::RobotViewSampleCounts n;
  std::vector<double> errors;
  for (const RobotViewSample& s : render::renderRobotViewSamples(11, frames, &n)) errors.push_back(s.footError);
  std::printf("robots: %d visible, %d detected with the right team; foot error median %.1f %% of the distance\n",
              n.visible, n.detected, 100 * median(errors));
  ASSERT_EQ(n.frames, frames);
  ASSERT_GE(n.visible, frames / 2);
  EXPECT_GE(n.detected, 0.9 * n.visible);
  EXPECT_LE(median(errors), 0.08);  // about the error of a foot row off by a few pixels at 0.45 m height
}

TEST(Robots, TwoRobotsAreTwoCandidates) {
  render::Scene s;
  s.hasBall = false;
  s.observer = Eigen::Vector3d(-1, 0, 0);
  const std::vector<render::PosedRobot> robots = {{{1.0, 0.35}, kPi, render::Red},
                                                  {{1.0, -0.35}, kPi / 2, render::RobotBlue}};
  std::vector<render::PaintedRobot> painted;
  const auto f = robotFrame(s, v3Camera(0, std::atan2(0.45, 2.0)), robots, painted);
  ContextView cv(*f);
  Percepts p;
  detectRobots(cv.ctx, RobotConfig{}, p);
  ASSERT_EQ(p.robots.size(), 2u);
  for (const RobotPercept& r : p.robots) {
    const int k = r.team == RobotPercept::Team::Red ? 0 : 1;
    EXPECT_NEAR(r.ground.position.x(), painted[k].truth.robot.x(), 0.15);
    EXPECT_NEAR(r.ground.position.y(), painted[k].truth.robot.y(), 0.1);
    // The box covers the painted robot (within a few pixels).
    EXPECT_LE(r.uMin, painted[k].uMin + 4);
    EXPECT_GE(r.uMax, painted[k].uMax - 4);
    EXPECT_LE(r.vMin, painted[k].vMin + 4);
    EXPECT_GE(r.vMax, painted[k].vMax - 4);
  }
}

const char* name(RobotPercept::View v) { return toString(v); }

// The thesis's experiment: k-means on features of training images, views named by the training
// labels, rates on separate test images.
TEST(Robots, ViewsByKMeansOnSeparateImages) {
#if defined(__i386__) || defined(__SANITIZE_ADDRESS__)
  const int trainFrames = 50, testFrames = 40;  // qemu emulates the x87 in software
#else
  const int trainFrames = 200, testFrames = 150;
#endif
  auto keep = [](std::vector<RobotViewSample> v) {
    v.erase(std::remove_if(v.begin(), v.end(),
                           [](const RobotViewSample& s) { return s.view == RobotPercept::View::Unknown; }),
            v.end());
    return v;
  };
  const std::vector<RobotViewSample> train = keep(render::renderRobotViewSamples(1001, trainFrames)),
                                     test = keep(render::renderRobotViewSamples(2002, testFrames));
  std::vector<RobotFeatures> tf;
  std::vector<RobotPercept::View> tl;
  for (const RobotViewSample& s : train) {
    tf.push_back(s.features);
    tl.push_back(s.view);
  }
  for (int k : {3, 6}) {
    RobotViewClassifier c;
    c.train(tf, tl, k);
    int confusion[4][4] = {};
    for (const RobotViewSample& s : test)
      ++confusion[static_cast<int>(s.view)][static_cast<int>(c.classify(s.features))];
    std::printf("k-means, k = %d, %zu training and %zu test samples; rows truth, columns result:\n", k, train.size(),
                test.size());
    std::printf("%10s %8s %8s %8s %8s\n", "", "unknown", "front", "back", "lateral");
    int correct = 0, total = 0;
    for (int t = 1; t < 4; ++t) {
      int row = 0;
      for (int r = 0; r < 4; ++r) row += confusion[t][r];
      std::printf("%10s %8d %8d %8d %8d   rate %.0f %%\n", name(static_cast<RobotPercept::View>(t)), confusion[t][0],
                  confusion[t][1], confusion[t][2], confusion[t][3], row ? 100.0 * confusion[t][t] / row : 0.0);
      correct += confusion[t][t];
      total += row;
      if (k == 6) {
        ASSERT_GE(row, 3) << name(static_cast<RobotPercept::View>(t));
        EXPECT_GE(confusion[t][t], 0.75 * row) << name(static_cast<RobotPercept::View>(t));
      }
    }
    std::printf("overall %.0f %%\n%s", 100.0 * correct / total, c.describe().c_str());
    if (k == 3) {
      EXPECT_GE(correct, 0.4 * total);  // above chance (1/3); three clusters need not fall on three views
    }
    // The model file gives back the same classifier: the same views for every test sample.
    const RobotViewClassifier loaded = RobotViewClassifier::fromText(c.toText(), "model");
    EXPECT_EQ(loaded.clusters(), k);
    EXPECT_EQ(loaded.describe(), c.describe());
    for (const RobotViewSample& s : test) ASSERT_EQ(loaded.classify(s.features), c.classify(s.features));
  }
}

TEST(Robots, ViewModelFilesAreCheckedAndErrorsNamed) {
  std::vector<RobotFeatures> f(9);
  std::vector<RobotPercept::View> l;
  for (int i = 0; i < 9; ++i) {
    f[i].aspect = 0.5 + 0.5 * (i % 3);
    f[i].density = 0.2 + 0.1 * i;
    l.push_back(static_cast<RobotPercept::View>(1 + i % 3));
  }
  RobotViewClassifier c;
  EXPECT_THROW(c.toText(), std::logic_error);
  c.train(f, l, 3);
  const std::string good = c.toText();
  EXPECT_EQ(RobotViewClassifier::fromText(good, "m").clusters(), 3);
  auto expectError = [](const std::string& text, const std::string& what) {
    try {
      RobotViewClassifier::fromText(text, "m.txt");
      ADD_FAILURE() << "no error for: " << what;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  auto replaceLine = [&](const std::string& key, const std::string& line) {
    std::string t = good;
    const auto a = t.find("\n" + key) + 1;
    return t.replace(a, t.find('\n', a) - a, line);
  };
  expectError("", "empty file");
  expectError("naokit-lut 1 bits\n", "m.txt line 1: not a robot view model");
  expectError("naokit-robot-views 2\n", "m.txt line 1: version 2");
  expectError(replaceLine("features", "features 7"), "line 3: features");
  expectError(replaceLine("mean", "mean 1 2 3"), "line 4: mean: expected 8 numbers, got 3");
  expectError(replaceLine("mean", "mean 1 2 3 4 5 6 7 x"), "'x' is not a finite number");
  expectError(replaceLine("mean", "mean 1 2 3 4 5 6 7 8 9"), "more than 8 numbers");
  expectError(replaceLine("scale", "scale 1 1 1 1 1 1 1 0"), "line 5: scale: every scale must be positive");
  expectError(replaceLine("centre", "centre sideways 0 0 0 0 0 0 0 0"), "view 'sideways'");
  expectError(replaceLine("centre", "colour 0 0 0 0 0 0 0 0"), "unknown key 'colour'");
  expectError(replaceLine("mean", "# no mean"), "missing 'mean' line");
  expectError(replaceLine("centre", "# one centre fewer"), "2 centres");
  EXPECT_THROW(RobotViewClassifier::load("/nonexistent/views.txt"), std::runtime_error);
}

TEST(Robots, OwnBodyAtTheImageBottomIsNoRobot) {
  render::Scene s;
  s.hasBall = false;
  s.observer = Eigen::Vector3d(-1, 0, 0);
  std::vector<render::PaintedRobot> painted;
  auto f = robotFrame(s, v3Camera(0, 0.5), {}, painted);
  // A red patch over the bottom 40 rows and 100 columns, like the 2009 log's own red foot.
  const render::Yuv red = render::classColour(render::Red);
  for (int v = 200; v < 240; ++v)
    for (int u = 100; u < 200; u += 2) {
      std::uint8_t* m = f->image.row(v) + 2 * u;
      m[0] = m[2] = red.y;
      m[1] = red.u;
      m[3] = red.v;
    }
  const ImageView view = f->image.view();
  const auto cls = scan::lutClassifier(f->lut);
  f->boundary = scan::findFieldBoundary(view, f->camera, cls);
  f->scan->segment(view, f->boundary, cls);
  ContextView cv(*f);
  Percepts p;
  RobotDetector det;
  det.detect(cv.ctx, p);
  EXPECT_TRUE(p.robots.empty());
}

// The perimeter feature: the border following against OpenCV's findContours + arcLength (what the
// detector used before), on random masks of blobs, lines and single pixels, square and 2:1 pixels.
TEST(Robots, OuterBorderLengthEqualsOpenCvContours) {
  cv::setNumThreads(0);  // i386 OpenCV's thread pool uses SSE (SIGILL under the Geode model)
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coin(0, 99);
  int compared = 0;
  for (int m = 0; m < 300; ++m) {
    const int w = 12 + m % 29, h = 10 + m % 17;
    cv::Mat mask = cv::Mat::zeros(h, w, CV_8U);
    const int kind = m % 3;
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const int p = coin(rng);
        mask.at<std::uint8_t>(v, u) = kind == 0 ? (p < 8) : kind == 1 ? (p < 45) : 0;
      }
    if (kind == 2) {
      for (int k = 0; k < 3; ++k)
        cv::ellipse(mask, cv::Point(coin(rng) % w, coin(rng) % h), cv::Size(1 + coin(rng) % 8, 1 + coin(rng) % 6),
                    coin(rng) * 3.6, 0, 360, cv::Scalar(1), -1);
      cv::line(mask, cv::Point(coin(rng) % w, coin(rng) % h), cv::Point(coin(rng) % w, coin(rng) % h), cv::Scalar(1));
    }
    for (double pa : {1.0, 2.0}) {
      // OpenCV: the external contours, y scaled by the pixel aspect.
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
      double want = 0;
      for (const auto& c : contours) {
        std::vector<cv::Point2f> sq;
        for (const auto& q : c) sq.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y * pa));
        want += cv::arcLength(sq, true);
      }
      // Ours: every component from its first pixel in scan order, on a copy with a border of zeros.
      cv::Mat labels;
      const int n = cv::connectedComponents(mask, labels, 8, CV_32S);
      if (n - 1 != static_cast<int>(contours.size())) continue;  // a component inside another's hole
      cv::Mat padded;
      cv::copyMakeBorder(mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
      std::vector<bool> seen(static_cast<std::size_t>(n), false);
      double got = 0;
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          const int l = labels.at<int>(v, u);
          if (l == 0 || seen[static_cast<std::size_t>(l)]) continue;
          seen[static_cast<std::size_t>(l)] = true;
          got += outerBorderLength(padded.ptr<std::uint8_t>(0), static_cast<int>(padded.step), u + 1, v + 1, pa);
        }
      ASSERT_NEAR(got, want, 1e-3 * std::max(1.0, want)) << "mask " << m << " pixel aspect " << pa;
      ++compared;
    }
  }
  EXPECT_GT(compared, 300);
}

// Any classifier but a BitLut: the detector classifies its rows as class indices (the path every LUT
// took before the BitLut's mask fast path). This one answers as the BitLut it wraps, one pixel at a
// time (BitLut::classifyRowReference).
class IndexRowsLut final : public color::Classifier {
 public:
  explicit IndexRowsLut(const color::BitLut& lut) : lut_(lut) { setClasses(lut.classes(), lut.priorityOrder()); }
  color::ClassMask mask(std::uint8_t y, std::uint8_t u, std::uint8_t v) const override { return lut_.mask(y, u, v); }
  std::uint8_t classIndex(std::uint8_t y, std::uint8_t u, std::uint8_t v) const override {
    return lut_.classIndex(y, u, v);
  }
  void classifyRow(const std::uint8_t* row, int width, PixelFormat format, std::uint8_t* out,
                   color::ClassOutput what = color::ClassOutput::Index) const override {
    lut_.classifyRowReference(row, width, format, out, what);
  }

 private:
  const color::BitLut& lut_;
};

void expectSameCandidates(const std::vector<RobotCandidate>& a, const std::vector<RobotCandidate>& b,
                          const std::string& where) {
  ASSERT_EQ(a.size(), b.size()) << where;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const RobotCandidate &x = a[i], &y = b[i];
    SCOPED_TRACE(where + ", candidate " + std::to_string(i));
    EXPECT_EQ(x.percept.team, y.percept.team);
    EXPECT_EQ(x.percept.view, y.percept.view);
    EXPECT_EQ(x.percept.uMin, y.percept.uMin);
    EXPECT_EQ(x.percept.vMin, y.percept.vMin);
    EXPECT_EQ(x.percept.uMax, y.percept.uMax);
    EXPECT_EQ(x.percept.vMax, y.percept.vMax);
    EXPECT_EQ(x.percept.ground.valid, y.percept.ground.valid);
    EXPECT_EQ(x.percept.ground.position, y.percept.ground.position);
    EXPECT_EQ(x.percept.ground.sigma, y.percept.ground.sigma);
    const RobotFeatures &f = x.features, &g = y.features;
    EXPECT_EQ(f.area, g.area);
    EXPECT_EQ(f.perimeter, g.perimeter);
    EXPECT_EQ(f.cu, g.cu);
    EXPECT_EQ(f.cv, g.cv);
    EXPECT_EQ(f.aspect, g.aspect);
    EXPECT_EQ(f.circularity, g.circularity);
    EXPECT_EQ(f.density, g.density);
    EXPECT_EQ(f.axisAngle, g.axisAngle);
    EXPECT_EQ(f.elongation, g.elongation);
    EXPECT_EQ(f.relArea, g.relArea);
    EXPECT_EQ(f.relWidth, g.relWidth);
    EXPECT_EQ(f.relHeight, g.relHeight);
    EXPECT_EQ(f.components, g.components);
    EXPECT_EQ(x.regionUMin, y.regionUMin);
    EXPECT_EQ(x.regionVMin, y.regionVMin);
    EXPECT_EQ(x.regionUMax, y.regionUMax);
    EXPECT_EQ(x.regionVMax, y.regionVMax);
    EXPECT_EQ(x.footFound, y.footFound);
  }
}

// The BitLut's mask fast path (window and probe rows as class masks, stretches without the team bit
// skipped) against the class-index rows on rendered frames: the same candidates, field by field.
// Also with overlapping classes (orange over part of red: a pixel there has the red bit but is
// orange by the class order) and with a priority order that puts red first.
TEST(Robots, MaskFastPathEqualsIndexRows) {
#if defined(__i386__) || defined(__SANITIZE_ADDRESS__)
  const int frames = 4;  // qemu emulates the x87 in software: a rendered frame takes seconds
#else
  const int frames = 12;
#endif
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(0, 1);
  int candidates = 0;
  for (int i = 0; i < frames; ++i) {
    render::Scene s;
    s.hasBall = i % 3 == 0;
    s.observer = Eigen::Vector3d(-2 + 2.5 * uni(rng), -1 + 2 * uni(rng), (uni(rng) - 0.5) * 1.0);
    s.effects.noiseSigma = 2;
    s.effects.blurPasses = i % 2;
    s.effects.seed = 100 + static_cast<std::uint32_t>(i);
    std::vector<render::PosedRobot> robots;
    for (int k = 0; k < 1 + i % 3; ++k) {
      const double dist = 0.6 + 2.4 * uni(rng), a = s.observer.z() + (uni(rng) - 0.5) * 0.8;
      robots.push_back({s.observer.head<2>() + dist * Eigen::Vector2d(std::cos(a), std::sin(a)), uni(rng) * 2 * kPi,
                        uni(rng) < 0.5 ? render::Red : render::RobotBlue});
    }
    std::vector<render::PaintedRobot> painted;
    const auto f = robotFrame(s, v3Camera(0, 0.15 + 0.35 * uni(rng)), robots, painted);
    color::BitLut overlap = f->lut;
    overlap.setBox(overlap.findClass("orange"), 60, 220, 0, 100, 170, 255);
    const color::BitLut redFirst(f->lut.classes(), {6, 1, 2, 3, 4, 5, 7});
    color::BitLut redFirstTables = redFirst;
    for (int c = 0; c < 3; ++c) redFirstTables.table(c) = overlap.table(c);
    redFirstTables.tablesChanged();
    int variant = 0;
    for (const color::BitLut* lut : {&f->lut, &overlap, &redFirstTables}) {
      const IndexRowsLut rows(*lut);
      ContextView cv(*f);
      cv.ctx.lut = lut;
      cv.ctx.ids = ClassIds::fromLut(*lut);
      RobotDetector fast, plain;
      Percepts pf, pp;
      fast.detect(cv.ctx, pf);
      cv.ctx.lut = &rows;
      plain.detect(cv.ctx, pp);
      expectSameCandidates(fast.candidates(), plain.candidates(),
                           "frame " + std::to_string(i) + ", LUT " + std::to_string(variant++));
      candidates += static_cast<int>(fast.candidates().size());
    }
  }
  std::printf("%d candidates compared\n", candidates);
  EXPECT_GE(candidates, frames);  // most frames show a robot
}

TEST(Robots, EmptyAndBadInput) {
  render::Scene s;
  s.hasBall = false;
  s.showCarpet = false;
  std::vector<render::PaintedRobot> painted;
  {
    const auto f = robotFrame(s, v3Camera(0, 0.4), {}, painted);
    ContextView cv(*f);
    Percepts p;
    detectRobots(cv.ctx, RobotConfig{}, p);
    EXPECT_TRUE(p.robots.empty());
  }
  {
    s.showCarpet = true;
    const auto f = robotFrame(s, v3Camera(0, -0.6), {}, painted);  // the sky
    ContextView cv(*f);
    Percepts p;
    detectRobots(cv.ctx, RobotConfig{}, p);
    EXPECT_TRUE(p.robots.empty());
    cv.ctx.lut = nullptr;  // no colour table: nothing, no crash
    detectRobots(cv.ctx, RobotConfig{}, p);
    EXPECT_TRUE(p.robots.empty());
  }
  Percepts p;
  EXPECT_THROW(detectRobots(FrameContext{}, RobotConfig{}, p), std::invalid_argument);
  RobotConfig bad;
  bad.greenRun = 0;
  EXPECT_THROW(RobotDetector{bad}, std::invalid_argument);
  RobotViewClassifier c;
  EXPECT_EQ(c.classify(RobotFeatures{}), RobotPercept::View::Unknown);
  std::vector<RobotFeatures> f(5);
  EXPECT_THROW(c.train(f, std::vector<RobotPercept::View>(4, RobotPercept::View::Front)), std::invalid_argument);
  EXPECT_THROW(c.train(f, std::vector<RobotPercept::View>(5, RobotPercept::View::Unknown)), std::invalid_argument);
  EXPECT_THROW(c.train(std::vector<RobotFeatures>(2), std::vector<RobotPercept::View>(2, RobotPercept::View::Back)),
               std::invalid_argument);
}

}  // namespace
}  // namespace naovi::detect
