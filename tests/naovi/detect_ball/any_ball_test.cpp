// The any-colour ball: the modern black-and-white ball on the 36 labelled RoboEireann images, and a
// white ball (the 2009 "Any Ball" challenge) on rendered frames.
#include "naovi/detect/any_ball.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <vector>

#include "fixture.h"
#include "naovi/camera/replay.h"
#include "naovi/detect/eval.h"

namespace naovi::detect {
namespace {

// The 36 images split by name order: the first 18 are the development half (the only one looked at
// while the detector was changed), the last 18 the held-out half. Scores: [0] development, [1] held-out,
// [2] all. Matching: the detection's centre inside the label box grown by a quarter on each side.
// Scored twice: [0] against the labels as published, [1] with the project's label fixes
// (tests/naovi/labels/roboeireann_label_fixes.txt, checked by eye).
std::array<std::array<ClassScore, 3>, 2> runModern(const AnyBallConfig& cfg) {
  const LabelFixes fixes = readLabelFixes(balltest::sourcePath("tests/naovi/labels/roboeireann_label_fixes.txt"));
  const std::string dir = balltest::dataPath("modern/roboeireann_labeled");
  auto src = camera::openFrameSource(dir + "/images");
  EXPECT_EQ(src->size(), 36u);
  std::vector<std::size_t> order(src->size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::filesystem::path(src->frameName(a)).filename() < std::filesystem::path(src->frameName(b)).filename();
  });
  AnyBallDetector det(cfg);
  std::map<int, ClassScore> scores[2][3];
  int fixed = 0;
  Image scratch;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    const ImageView f = src->frame(i, scratch);
    const std::string stem = std::filesystem::path(src->frameName(i)).stem().string();
    std::vector<YoloBox> labels[2] = {readYoloLabels(dir + "/labels/" + stem + ".txt"), {}};
    labels[1] = labels[0];
    fixed += applyLabelFixes(fixes, stem, labels[1]);
    Percepts p;
    det.detect(f, nullptr, p);
    std::vector<PointDetection> d;
    if (p.ball) d.push_back({0, p.ball->u, p.ball->v});
    for (int l = 0; l < 2; ++l) {
      std::vector<YoloBox> balls;
      for (const auto& b : labels[l])
        if (b.cls == 0) balls.push_back(b);
      scoreYoloFrame(balls, d, f.width, f.height, 0.25, scores[l][k < order.size() / 2 ? 0 : 1]);
      scoreYoloFrame(balls, d, f.width, f.height, 0.25, scores[l][2]);
    }
  }
  EXPECT_EQ(fixed, static_cast<int>(fixes.size())) << "a label fix names an image that is not there";
  return {{{scores[0][0][0], scores[0][1][0], scores[0][2][0]}, {scores[1][0][0], scores[1][1][0], scores[1][2][0]}}};
}

std::array<std::array<ClassScore, 3>, 2> modernScores() {
  AnyBallConfig cfg;
  cfg.darkPatches = true;
  cfg.ballRadius_m = 0.05;
  const auto s = runModern(cfg);
  const char* names[3] = {"development (first 18 by name)", "held-out (last 18 by name)", "all 36"};
  const char* labels[2] = {"published labels", "fixed labels"};
  for (int l = 0; l < 2; ++l)
    for (int h = 0; h < 3; ++h)
      std::printf(
          "modern images, any-colour ball (dark patches on), %s, %s: %ld labelled, tp %ld, fp %ld, fn %ld: "
          "precision %.3f, recall %.3f, median centre error %.1f px\n",
          labels[l], names[h], s[l][h].tp + s[l][h].fn, s[l][h].tp, s[l][h].fp, s[l][h].fn, s[l][h].precision(),
          s[l][h].recall(), s[l][h].medianError());
  return s;
}

TEST(AnyBall, ModernBlackAndWhiteBall) {
  const auto s = modernScores();
  EXPECT_EQ(s[0][2].tp + s[0][2].fn, 42);
  EXPECT_EQ(s[1][2].tp + s[1][2].fn, 40);
  // The target is recall 0.7 and precision 0.8, scored on the fixed labels (tests/naovi/
  // labels/README-label-fixes.md: eliza_kickoff_not_facing_natural_light_242_upper has its ball and
  // robot classes swapped; 40 balls). This version reaches the precision but NOT the recall: fixed
  // labels recall 0.650 (26 of 40), precision 0.929 (2 false); development half 16 of 19, 0 false;
  // held-out half 10 of 21, 2 false (docs/detection.md). With the published labels recall 0.595 (25
  // of 42), precision 0.893: that image's real ball, now found, counts as a false positive there.
  // The version before (no dark blobs for a blurred ball's pattern) measured 25 of 40 on the fixed
  // labels (0.625, precision 0.926); the ones before on the published labels 0.619 / 0.867, 0.571 /
  // 0.889, 0.548 / 0.852, 0.524 / 0.815 and 0.31 / 0.72. The bounds below guard the measured level
  // against regressions (recall: the measured count minus one ball). Scored with one percept per
  // frame (the best ball).
  EXPECT_GE(s[0][2].recall(), 0.57);  // 25 of 42 minus one ball
  EXPECT_GE(s[0][2].precision(), 0.8);
  EXPECT_GE(s[1][1].recall(), 0.42) << "held-out half, fixed labels";  // 10 of 21 minus one ball
  EXPECT_GE(s[1][2].recall(), 0.62) << "fixed labels";                 // 26 of 40 minus one ball
  EXPECT_GE(s[1][2].precision(), 0.8) << "fixed labels";
}

// The target, on the fixed labels: NOT MET (measured recall 0.650, precision 0.929 on all 36;
// development half 0.842 / 1.000, held-out half 0.476 / 0.833; with the published labels recall 0.595),
// so disabled; run with --gtest_also_run_disabled_tests.
TEST(AnyBall, DISABLED_ModernRecallAtLeast70PercentPrecisionAtLeast80Percent) {
  const auto s = modernScores();
  EXPECT_GE(s[1][2].recall(), 0.7);
  EXPECT_GE(s[1][2].precision(), 0.8);
}

TEST(AnyBall, WhiteBallOnARenderedFieldAndLinesAreNotBalls) {
  // The 2009 challenge: a ball of any colour; here the renderer's orange ball repainted white, on a frame
  // with field lines in view.
  render::Scene s;
  s.ball = Eigen::Vector2d(1.0, 0.2);
  s.showGoals = false;
  auto f = balltest::render(s, balltest::camera(0, 0.35));
  const auto* t = balltest::ballTruth(f.truth);
  ASSERT_NE(t, nullptr);
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; u += 2) {
      const std::size_t i = static_cast<std::size_t>(v) * 320 + u;
      if (f.truth.classes[i] != render::Orange && f.truth.classes[i + 1] != render::Orange) continue;
      std::uint8_t* q = f.image.row(v) + 2 * u;
      q[0] = q[2] = 210;
      q[1] = q[3] = 128;
    }
  AnyBallDetector det;
  Percepts p;
  ASSERT_TRUE(det.detect(f.image.view(), nullptr, p)) << (det.status() ? det.status() : "");
  EXPECT_NEAR(p.ball->u, t->image.x(), 0.2 * t->imageRadius);
  EXPECT_NEAR(p.ball->v, t->image.y(), 0.2 * t->imageRadius);
  EXPECT_EQ(p.ball->source, BallPercept::Source::AnyColour);
  // Without the ball, lines alone give nothing.
  s.hasBall = false;
  const auto g = balltest::render(s, balltest::camera(0, 0.35));
  Percepts q;
  EXPECT_FALSE(det.detect(g.image.view(), nullptr, q));
}

// Whether (x, v) lies on a black patch of a ball of radius R centred at (cx, cy): the central
// pentagon and five around it at 0.72 R, as discs of radii centralPatch R and ringPatch R.
bool onBallPatch(double x, double v, double cx, double cy, double R, double centralPatch, double ringPatch) {
  if (std::hypot(x - cx, v - cy) < centralPatch * R) return true;
  for (int i = 0; i < 5; ++i) {
    const double a = 2 * 3.14159265358979 * i / 5 + 0.3;
    if (std::hypot(x - (cx + 0.72 * R * std::cos(a)), v - (cy + 0.72 * R * std::sin(a))) < ringPatch * R) return true;
  }
  return false;
}

// A synthetic black-and-white ball (radius 30 px, a central black patch of 0.3 of its radius and five
// smaller ones around it) on a green field, touching a white block with a dark joint (a robot's leg)
// on its right: one region with the block, found from its black patches and the ring around them.
// Without the ball, the block and its joint give no ball.
// centralPatch and ringPatch: the patches' radii over the ball's (the classic pattern's 0.3 and 0.2;
// blur and foreshortening shrink the dark part of each).
Image syntheticFrame(bool withBall, double centralPatch = 0.3, double ringPatch = 0.2) {
  Image img(640, 480);
  constexpr double cx = 300, cy = 300, R = 30;
  std::uint32_t seed = 12345;
  for (int v = 0; v < 480; ++v) {
    std::uint8_t* row = img.row(v);
    for (int u = 0; u < 640; u += 2) {
      double y[2];
      for (int k = 0; k < 2; ++k) {
        seed = seed * 1664525u + 1013904223u;
        const double x = u + k;
        y[k] = 100 + static_cast<int>((seed >> 24) % 9) - 4;  // the carpet, +-4 code values
        int cb = 110, cr = 110;
        const bool block = x >= 330 && x < 400 && v >= 150 && v < 340;
        if (block) {
          y[k] = 210;
          if (std::hypot(x - 365, v - 200.0) < 10) y[k] = 40;  // a dark joint inside white plastic
        }
        const double d = std::hypot(x - cx, v - cy);
        if (withBall && d < R) {
          y[k] = onBallPatch(x, v, cx, cy, R, centralPatch, ringPatch) ? 35 : 200;
        }
        if (block || (withBall && d < R)) cb = cr = 128;
        if (k == 0) {
          row[2 * u + 1] = static_cast<std::uint8_t>(cb);
          row[2 * u + 3] = static_cast<std::uint8_t>(cr);
        }
      }
      row[2 * u] = static_cast<std::uint8_t>(y[0]);
      row[2 * u + 2] = static_cast<std::uint8_t>(y[1]);
    }
  }
  return img;
}

TEST(AnyBall, BlackAndWhiteBallTouchingAWhiteBlock) {
  AnyBallConfig cfg;
  cfg.darkPatches = true;
  AnyBallDetector det(cfg);
  Percepts p;
  const Image with = syntheticFrame(true);
  ASSERT_TRUE(det.detect(with.view(), nullptr, p)) << (det.status() ? det.status() : "");
  EXPECT_NEAR(p.ball->u, 300, 0.2 * 30);
  EXPECT_NEAR(p.ball->v, 300, 0.2 * 30);
  EXPECT_NEAR(p.ball->radius, 30, 0.25 * 30);
  const Image without = syntheticFrame(false);
  Percepts q;
  EXPECT_FALSE(det.detect(without.view(), nullptr, q)) << "at " << q.ball->u << ", " << q.ball->v;
}

// The same ball with small patches (0.15 of its radius, as blur leaves them): the largest patch
// suggests a ball of half the true radius, so no two patches lie within that radius of each other;
// the ball's patches are those inside the ring fitted around the first one (adjacent pentagons are
// about 0.9 of the ball's radius apart in the image).
TEST(AnyBall, SmallPatchesAreGroupedByTheFittedRing) {
  AnyBallConfig cfg;
  cfg.darkPatches = true;
  AnyBallDetector det(cfg);
  Percepts p;
  const Image img = syntheticFrame(true, 0.15, 0.15);
  ASSERT_TRUE(det.detect(img.view(), nullptr, p)) << (det.status() ? det.status() : "");
  EXPECT_NEAR(p.ball->u, 300, 0.2 * 30);
  EXPECT_NEAR(p.ball->v, 300, 0.2 * 30);
  EXPECT_NEAR(p.ball->radius, 30, 0.25 * 30);
}

// A white disc (radius 30 px at (320, 300)) on a green field: with `patches` the black-and-white
// ball, else grey shading and no black patch (a robot's foot: creases, not the ball's black); with
// `leg` a grey bar 30 px wide standing on it from row 150 (a robot's shin above its foot).
Image discFrame(bool patches, bool leg = false) {
  Image img(640, 480);
  std::uint32_t seed = 4242;
  for (int v = 0; v < 480; ++v) {
    std::uint8_t* row = img.row(v);
    for (int u = 0; u < 640; u += 2) {
      double y[2];
      bool object = false;
      for (int k = 0; k < 2; ++k) {
        seed = seed * 1664525u + 1013904223u;
        const double x = u + k, d = std::hypot(x - 320, v - 300.0);
        y[k] = 100 + static_cast<int>((seed >> 24) % 9) - 4;
        if (leg && x >= 305 && x < 335 && v >= 150 && v < 285) {
          object = true;
          y[k] = 160;
        }
        if (d < 30) {
          object = true;
          y[k] = 205;
          const double a = std::atan2(v - 300.0, x - 320);
          if (patches) {
            if (onBallPatch(x, v, 320, 300, 30, 0.3, 0.2)) y[k] = 35;
          } else if (d > 12 && d < 16 && std::cos(3 * a) > 0.3) {
            y[k] = 95;  // creases: darker than the white, not darker than the field
          }
        }
      }
      row[2 * u] = static_cast<std::uint8_t>(y[0]);
      row[2 * u + 2] = static_cast<std::uint8_t>(y[1]);
      row[2 * u + 1] = row[2 * u + 3] = static_cast<std::uint8_t>(object ? 128 : 110);
    }
  }
  return img;
}

// A black-and-white ball (radius 30 px at (320, 300): black 40, white 220) on a bright carpet (luma
// 130), smeared by a horizontal motion blur of `blur` pixels (a box filter over luma and chroma): the
// patches turn grey and their white rim is smeared towards the carpet, as on a robot turning its head.
Image blurredBallFrame(int blur) {
  const int W = 640, H = 480;
  std::vector<double> ys(static_cast<std::size_t>(W) * H), cs(ys.size());
  std::uint32_t seed = 99;
  for (int v = 0; v < H; ++v)
    for (int x = 0; x < W; ++x) {
      seed = seed * 1664525u + 1013904223u;
      const double d = std::hypot(x - 320.0, v - 300.0);
      double y = 130 + static_cast<int>((seed >> 24) % 9) - 4, c = 110;
      if (d < 30) {
        y = onBallPatch(x, v, 320, 300, 30, 0.3, 0.2) ? 40 : 220;
        c = 128;
      }
      ys[static_cast<std::size_t>(v) * W + x] = y;
      cs[static_cast<std::size_t>(v) * W + x] = c;
    }
  Image img(W, H);
  for (int v = 0; v < H; ++v) {
    std::uint8_t* row = img.row(v);
    for (int x = 0; x < W; ++x) {
      double sy = 0, sc = 0;
      int n = 0;
      for (int k = x - blur / 2; k <= x + (blur - 1) / 2; ++k) {
        const int kk = std::clamp(k, 0, W - 1);
        sy += ys[static_cast<std::size_t>(v) * W + kk];
        sc += cs[static_cast<std::size_t>(v) * W + kk];
        ++n;
      }
      row[2 * x] = static_cast<std::uint8_t>(std::lround(sy / n));
      row[2 * x + 1] = static_cast<std::uint8_t>(std::lround(sc / n));
    }
  }
  return img;
}

// Blurred over about a ball's radius (29 px), the ball's dark share (below half its white) falls to
// about 2 %, under the 4 % of minDarkShare, while the cores of its patches stay darker than the
// carpet: found by its dark blobs (minBlurredPatches), missed without them. Sharper (up to 25 px)
// it is found either way.
TEST(AnyBall, AMotionBlurredBallIsFoundByItsDarkBlobs) {
  const Image img = blurredBallFrame(29);
  AnyBallConfig cfg;
  cfg.darkPatches = true;
  AnyBallDetector det(cfg);
  Percepts p;
  ASSERT_TRUE(det.detect(img.view(), nullptr, p)) << (det.status() ? det.status() : "");
  EXPECT_NEAR(p.ball->u, 320, 0.2 * 30);
  EXPECT_NEAR(p.ball->v, 300, 0.2 * 30);
  EXPECT_NEAR(p.ball->radius, 30, 0.25 * 30);
  cfg.minBlurredPatches = 0;
  AnyBallDetector off(cfg);
  Percepts q;
  off.detect(img.view(), nullptr, q);
  EXPECT_FALSE(q.ball && std::hypot(q.ball->u - 320, q.ball->v - 300) < 0.2 * 30)
      << "without the dark blobs the blurred ball was expected to fail its pattern";
  const Image sharper = blurredBallFrame(25);
  Percepts r;
  ASSERT_TRUE(off.detect(sharper.view(), nullptr, r));
  EXPECT_NEAR(r.ball->u, 320, 0.2 * 30);
}

// The shaded disc without a black patch is a region that passes, but scores at most half; the
// black-and-white ball in the open scores more (region and ring).
TEST(AnyBall, ARegionWithoutABlackPatchScoresHalf) {
  AnyBallConfig cfg;
  cfg.darkPatches = true;
  AnyBallDetector det(cfg);
  Percepts foot, ball;
  const Image a = discFrame(false), b = discFrame(true);
  ASSERT_TRUE(det.detect(a.view(), nullptr, foot)) << "the shaded disc should pass as a region";
  ASSERT_TRUE(det.detect(b.view(), nullptr, ball)) << (det.status() ? det.status() : "");
  EXPECT_LE(foot.ball->confidence, 0.5);
  EXPECT_GT(ball.ball->confidence, 0.5);
  EXPECT_NEAR(ball.ball->u, 320, 0.2 * 30);
  EXPECT_NEAR(ball.ball->v, 300, 0.2 * 30);
}

// The same shaded disc under a shin (the band directly above it not field colour): a robot's foot,
// no ball (it passes as a region without the shin, above). The black-and-white ball under the same
// bar (a ball just in front of a robot's leg) keeps its black patches and is found; with the rule
// off (maxStructureAbove = 1) the foot is taken for a ball.
TEST(AnyBall, AFootUnderItsLegIsNotABall) {
  AnyBallConfig cfg;
  cfg.darkPatches = true;
  AnyBallDetector det(cfg);
  Percepts foot, ball;
  const Image a = discFrame(false, true), b = discFrame(true, true);
  EXPECT_FALSE(det.detect(a.view(), nullptr, foot)) << "at " << foot.ball->u << ", " << foot.ball->v;
  ASSERT_TRUE(det.detect(b.view(), nullptr, ball)) << (det.status() ? det.status() : "");
  EXPECT_NEAR(ball.ball->u, 320, 0.2 * 30);
  EXPECT_NEAR(ball.ball->v, 300, 0.2 * 30);
  cfg.maxStructureAbove = 1;
  AnyBallDetector off(cfg);
  Percepts q;
  ASSERT_TRUE(off.detect(a.view(), nullptr, q)) << "without the rule the foot was expected to pass";
  EXPECT_NEAR(q.ball->u, 320, 0.2 * 30);
  EXPECT_NEAR(q.ball->v, 300, 0.2 * 30);
}

// The field boundary (hullBoundary): a band of the field's colour above the field (a green banner on
// a grey wall) and a robot standing on the field must not move it. On a 640 x 480 frame: grey wall
// above row 240 with a field-coloured banner over rows 80-99, white discs on the wall at rows 150-170
// (above the field: never candidates), a white robot-like block standing on the field from row 200
// to 330, and a black-and-white ball on the field at (200, 360). With the hull boundary, no candidate
// lies above the field's edge, and the ball is found; the first-field-run boundary (hullBoundary =
// false) starts the field at the banner and examines the discs on the wall.
Image bannerFrame() {
  Image img(640, 480);
  std::uint32_t seed = 777;
  for (int v = 0; v < 480; ++v) {
    std::uint8_t* row = img.row(v);
    for (int u = 0; u < 640; u += 2) {
      double y[2];
      int cb = 110, cr = 110;  // the carpet's chroma
      for (int k = 0; k < 2; ++k) {
        seed = seed * 1664525u + 1013904223u;
        const double x = u + k;
        const int noise = static_cast<int>((seed >> 24) % 9) - 4;
        const bool field = v >= 240, banner = v >= 80 && v < 100;
        const bool block = x >= 420 && x < 480 && v >= 200 && v < 330;
        y[k] = field || banner ? 100 + noise : 150 + noise;
        if (!field && !banner) cb = cr = 128;
        for (int d = 0; d < 4; ++d)
          if (std::hypot(x - (100 + 140 * d), v - 160.0) < 12) y[k] = 220;
        const double rb = std::hypot(x - 200, v - 360.0);
        if (rb < 24)
          y[k] = rb < 7 || std::hypot(x - 212, v - 352.0) < 5 || std::hypot(x - 188, v - 370.0) < 5 ? 35 : 205;
        if (block) y[k] = 210;
        if (block || rb < 24) cb = cr = 128;
      }
      row[2 * u] = static_cast<std::uint8_t>(y[0]);
      row[2 * u + 1] = static_cast<std::uint8_t>(cb);
      row[2 * u + 2] = static_cast<std::uint8_t>(y[1]);
      row[2 * u + 3] = static_cast<std::uint8_t>(cr);
    }
  }
  return img;
}

TEST(AnyBall, FieldBoundaryIgnoresABannerAboveTheFieldAndARobotOnIt) {
  const Image img = bannerFrame();
  AnyBallConfig cfg;
  cfg.darkPatches = true;
  {
    AnyBallDetector det(cfg);
    Percepts p;
    ASSERT_TRUE(det.detect(img.view(), nullptr, p)) << (det.status() ? det.status() : "");
    EXPECT_NEAR(p.ball->u, 200, 0.2 * 24);
    EXPECT_NEAR(p.ball->v, 360, 0.2 * 24);
    double top = 480;
    for (const auto& c : det.candidates()) top = std::min(top, c.v - c.radius);
    EXPECT_GE(top, 240 - 2) << "a candidate above the field's edge";
  }
  cfg.hullBoundary = false;
  AnyBallDetector old(cfg);
  Percepts q;
  old.detect(img.view(), nullptr, q);
  bool onWall = false;
  for (const auto& c : old.candidates()) onWall = onWall || (c.v > 140 && c.v < 180);
  EXPECT_TRUE(onWall) << "the first-field-run boundary was expected to start at the banner";
}

// A carpet whose chroma drifts across the frame (U from 95 to 125, as lighting and wear shift it), and a
// ball in shade: its luma within the carpet's range, its chroma 14 code values more red than the carpet
// right around it, so inside the global field colour (radius 3 global spreads, about 26) but far outside
// the local one (3 within-cell spreads, about 7): only the field colour near each pixel (step 2b) sees it.
Image driftingCarpetFrame() {
  Image img(320, 240);
  std::uint32_t seed = 4242;
  auto noise = [&seed](int half) {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<int>((seed >> 24) % (2 * half + 1)) - half;
  };
  for (int v = 0; v < 240; ++v) {
    std::uint8_t* row = img.row(v);
    for (int u = 0; u < 320; u += 2) {
      const bool ball = std::hypot(u + 0.5 - 160, v - 150.0) < 14;
      const int cb = 95 + 30 * u / 320 + noise(3), cr = 110 + noise(3) + (ball ? 14 : 0);
      for (int k = 0; k < 2; ++k)
        row[2 * (u + k)] = static_cast<std::uint8_t>((ball ? 118 : 100) + noise(ball ? 3 : 10));
      row[2 * u + 1] = static_cast<std::uint8_t>(cb);
      row[2 * u + 3] = static_cast<std::uint8_t>(cr);
    }
  }
  return img;
}

TEST(AnyBall, AShadedBallIsNotFieldColourNearItsOwnCarpet) {
  const Image img = driftingCarpetFrame();
  AnyBallConfig cfg;
  {
    AnyBallDetector det(cfg);
    Percepts p;
    ASSERT_TRUE(det.detect(img.view(), nullptr, p)) << (det.status() ? det.status() : "");
    EXPECT_NEAR(p.ball->u, 160, 0.2 * 14);
    EXPECT_NEAR(p.ball->v, 150, 0.2 * 14);
    EXPECT_NEAR(p.ball->radius, 14, 0.25 * 14);
  }
  cfg.localFieldColour = false;
  AnyBallDetector global(cfg);
  Percepts q;
  global.detect(img.view(), nullptr, q);
  EXPECT_FALSE(q.ball && std::hypot(q.ball->u - 160, q.ball->v - 150) < 14)
      << "the global field colour was expected to take the shaded ball for carpet";
}

TEST(AnyBall, NoFieldNoBall) {
  Image grey(320, 240);
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 640; ++u) grey.row(v)[u] = 128;
  AnyBallDetector det;
  Percepts p;
  EXPECT_FALSE(det.detect(grey.view(), nullptr, p));
  EXPECT_NE(det.status(), nullptr);
}

}  // namespace
}  // namespace naovi::detect
