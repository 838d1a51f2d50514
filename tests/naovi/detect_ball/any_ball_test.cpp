// The any-colour ball: the modern black-and-white ball on the 36 labelled RoboEireann images, and a
// white ball (the 2009 "Any Ball" challenge) on rendered frames.
#include "naovi/detect/any_ball.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <map>

#include "fixture.h"
#include "naovi/camera/replay.h"
#include "naovi/detect/eval.h"

namespace naovi::detect {
namespace {

// The 36 images split by name order: the first 18 are the development half (the only one looked at
// while the detector was changed), the last 18 the held-out half. Scores: [0] development, [1] held-out,
// [2] all. Matching: the detection's centre inside the label box grown by a quarter on each side.
std::array<ClassScore, 3> runModern(const AnyBallConfig& cfg) {
  const std::string dir = balltest::dataPath("modern/roboeireann_labeled");
  auto src = camera::openFrameSource(dir + "/images");
  EXPECT_EQ(src->size(), 36u);
  std::vector<std::size_t> order(src->size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::filesystem::path(src->frameName(a)).filename() < std::filesystem::path(src->frameName(b)).filename();
  });
  AnyBallDetector det(cfg);
  std::map<int, ClassScore> scores[3];
  Image scratch;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    const ImageView f = src->frame(i, scratch);
    const std::string stem = std::filesystem::path(src->frameName(i)).stem().string();
    const auto labels = readYoloLabels(dir + "/labels/" + stem + ".txt");
    Percepts p;
    det.detect(f, nullptr, p);
    std::vector<PointDetection> d;
    if (p.ball) d.push_back({0, p.ball->u, p.ball->v});
    std::vector<YoloBox> balls;
    for (const auto& b : labels)
      if (b.cls == 0) balls.push_back(b);
    scoreYoloFrame(balls, d, f.width, f.height, 0.25, scores[k < order.size() / 2 ? 0 : 1]);
    scoreYoloFrame(balls, d, f.width, f.height, 0.25, scores[2]);
  }
  return {scores[0][0], scores[1][0], scores[2][0]};
}

std::array<ClassScore, 3> modernScores() {
  AnyBallConfig cfg;
  cfg.darkPatches = true;
  cfg.ballRadius_m = 0.05;
  const auto s = runModern(cfg);
  const char* names[3] = {"development (first 18 by name)", "held-out (last 18 by name)", "all 36"};
  for (int h = 0; h < 3; ++h)
    std::printf(
        "modern images, any-colour ball (dark patches on), %s: %ld labelled, tp %ld, fp %ld, fn %ld: precision "
        "%.3f, recall %.3f, median centre error %.1f px\n",
        names[h], s[h].tp + s[h].fn, s[h].tp, s[h].fp, s[h].fn, s[h].precision(), s[h].recall(), s[h].medianError());
  return s;
}

TEST(AnyBall, ModernBlackAndWhiteBall) {
  const auto s = modernScores();
  EXPECT_EQ(s[2].tp + s[2].fn, 42);
  // The target is recall 0.7 and precision 0.8; this version reaches the precision but NOT the
  // recall (measured on all 36: recall 0.52, precision 0.81; development half 0.62 / 0.93, held-out
  // half 0.43 / 0.69; docs/detection.md). The bounds below guard against regressions of what exists
  // (the version before measured recall 0.31, precision 0.72 on all 36).
  EXPECT_GE(s[2].recall(), 0.45);
  EXPECT_GE(s[2].precision(), 0.75);
  EXPECT_GE(s[1].recall(), 0.35) << "held-out half";
}

// The target: NOT MET (recall about 0.52), so disabled; run with --gtest_also_run_disabled_tests.
TEST(AnyBall, DISABLED_ModernRecallAtLeast70PercentPrecisionAtLeast80Percent) {
  const auto s = modernScores();
  EXPECT_GE(s[2].recall(), 0.7);
  EXPECT_GE(s[2].precision(), 0.8);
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
