// Robots on the 160 frames of the B-Human 2009 log, against what was seen in them by eye
// (tests/naovi/labels/README-robots.md): no robot in the log wears a team marker that the 2009 LUT
// classifies, so every robot reported here is false. The red there is the camera robot's own body
// and the orange ball's shaded side, which the LUT calls red.
#include <gtest/gtest.h>

#include <cstdio>
#include <optional>
#include <vector>

#include "../detect_ball/fixture.h"
#include "naovi/camera/replay.h"
#include "naovi/detect/eval.h"
#include "naovi/detect/pipeline.h"

namespace naovi::detect {
namespace {

TEST(RobotsLog2009, TheBallAndTheOwnBodyAreNoRobots) {
  const auto lut = color::loadLut(balltest::sourcePath("data/luts/field2009.lut"));
  const auto labels = readBallLabels(balltest::sourcePath("tests/naovi/labels/bhuman2009_ball.csv"));
  auto src = camera::openFrameSource(balltest::dataPath("bhuman2009/logfile.log"));
  auto* bh = dynamic_cast<camera::BHumanLogSource*>(src.get());
  ASSERT_NE(bh, nullptr);
  ASSERT_EQ(src->size(), labels.size());
  Pipeline pipeline(640, 240, *lut);
  Image scratch;
  int framesWithRobots = 0, robots = 0, onBall = 0;
  for (std::size_t i = 0; i < src->size(); ++i) {
    const ImageView f = src->frame(i, scratch);
    std::optional<geometry::CameraModel> cam;
    if (bh->cameraMatrix(i).isValid) cam = cameraFromBHuman2009(bh->cameraMatrix(i));
    const Percepts& p = pipeline.process(f, cam ? &*cam : nullptr);
    framesWithRobots += !p.robots.empty();
    robots += static_cast<int>(p.robots.size());
    for (const RobotPercept& r : p.robots) {
      const BallLabel& b = labels[i];
      const bool coversBall = b.visible && b.u >= r.uMin && b.u <= r.uMax + 1 && b.v >= r.vMin && b.v <= r.vMax + 1;
      onBall += coversBall;
      std::printf("frame %zu: %s robot u %d-%d v %d-%d%s\n", i, r.team == RobotPercept::Team::Red ? "red" : "blue",
                  r.uMin, r.uMax, r.vMin, r.vMax, coversBall ? ", over the labelled ball" : "");
    }
  }
  std::printf("B-Human 2009 log: %d robots reported in %d of 160 frames (all false), %d of them over the ball\n",
              robots, framesWithRobots, onBall);
  // Before the marker-lift and orange rules of robots.cpp: 64 robots in 62 frames, 52 over the ball.
  EXPECT_EQ(onBall, 0);
  // Measured: 2 (frames 112 and 113, the camera robot's own red foot in mid-image, 0.15 m away; 1 with
  // the LUT before the calibration's shading model). A bound, not a figure to reach: more than this
  // means new false robots on real frames.
  EXPECT_LE(framesWithRobots, 3);
}

}  // namespace
}  // namespace naovi::detect
