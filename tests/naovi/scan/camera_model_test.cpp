#include "naovi/geometry/camera_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "naovi/render/renderer.h"
#include "scene_fixture.h"

namespace naovi::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Intrinsics, NaoDefaults) {
  const Intrinsics v3 = Intrinsics::naoV3(320, 240);
  EXPECT_NEAR(v3.fx, 160 / std::tan(47.8 / 2 * kPi / 180), 1e-9);
  EXPECT_NEAR(v3.fy, 120 / std::tan(36.8 / 2 * kPi / 180), 1e-9);
  EXPECT_NEAR(v3.fx, 361.06, 0.01);  // 160 / tan(23.9 deg), by a calculator
  EXPECT_DOUBLE_EQ(v3.cx, 160);
  EXPECT_DOUBLE_EQ(v3.cy, 120);
  const Intrinsics v4 = Intrinsics::naoV4(640, 480);
  EXPECT_NEAR(v4.fx, 320 / std::tan(60.9 / 2 * kPi / 180), 1e-9);
  EXPECT_NEAR(v4.fy, 240 / std::tan(47.6 / 2 * kPi / 180), 1e-9);
  const Intrinsics b = Intrinsics::bhuman2009();
  EXPECT_EQ(b.width, 640);
  EXPECT_EQ(b.height, 240);
  EXPECT_DOUBLE_EQ(b.fx, 2 * b.fy);
  EXPECT_DOUBLE_EQ(b.pixelAspect(), 2.0);
  // The log's opening angles follow from its focal length: 2 atan(160 / 385.54) = 0.78674 rad.
  EXPECT_NEAR(2 * std::atan(b.cx / b.fx), 0.78674, 2e-4);
  EXPECT_NEAR(2 * std::atan(b.cy / b.fy), 0.60349, 2e-4);
  const Intrinsics q = Intrinsics::naoV3(640, 480).scaled(0.5, 0.5);
  EXPECT_EQ(q.width, 320);
  EXPECT_NEAR(q.fx, v3.fx, 1e-9);
}

TEST(Intrinsics, BadInputThrows) {
  EXPECT_THROW(Intrinsics::fromOpeningAngles(0, 240, 1, 1), std::invalid_argument);
  EXPECT_THROW(Intrinsics::fromOpeningAngles(320, 240, 0, 1), std::invalid_argument);
  EXPECT_THROW(Intrinsics::fromOpeningAngles(320, 240, 1, kPi), std::invalid_argument);
  EXPECT_THROW(CameraModel(Intrinsics{}, Eigen::Isometry3d::Identity()), std::invalid_argument);
}

TEST(CameraModel, ProjectionOfKnownPoints) {
  const CameraModel cam(Intrinsics::naoV3(320, 240), cameraPose(Eigen::Vector3d(0, 0, 0.5), 0, 0));
  // On the optical axis: the principal point.
  auto p = cam.project(Eigen::Vector3d(2, 0, 0.5));
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 160, 1e-9);
  EXPECT_NEAR(p->y(), 120, 1e-9);
  // Left of the axis is at smaller u, above at smaller v.
  p = cam.project(Eigen::Vector3d(2, 0.1, 0.6));
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 160 - cam.intrinsics().fx * 0.05, 1e-9);
  EXPECT_NEAR(p->y(), 120 - cam.intrinsics().fy * 0.05, 1e-9);
  EXPECT_FALSE(cam.project(Eigen::Vector3d(-1, 0, 0.5)));  // behind
  // A level camera sees no ground above the principal row.
  EXPECT_FALSE(cam.imageToGround(160, 100));
  const auto g = cam.imageToGround(160, 120 + cam.intrinsics().fy * 0.25);  // 0.25 = 0.5 m / 2 m
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->x(), 2.0, 1e-9);
  EXPECT_NEAR(g->y(), 0.0, 1e-9);
}

TEST(CameraModel, GroundRoundTripOnRandomPoses) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> yaw(-1.5, 1.5), pitch(-0.3, 1.2), roll(-0.3, 0.3), h(0.3, 0.6);
  std::uniform_real_distribution<double> uu(0, 320), vv(0, 240);
  int tested = 0;
  for (int i = 0; i < 200; ++i) {
    const CameraModel cam(Intrinsics::naoV3(320, 240),
                          cameraPose(Eigen::Vector3d(0.05, 0.01, h(rng)), yaw(rng), pitch(rng), roll(rng)));
    const double u = uu(rng), v = vv(rng);
    const auto g = cam.imageToGround(u, v);
    if (!g) continue;
    ++tested;
    const auto p = cam.project(Eigen::Vector3d(g->x(), g->y(), 0));
    ASSERT_TRUE(p);
    EXPECT_NEAR(p->x(), u, 1e-6);
    EXPECT_NEAR(p->y(), v, 1e-6);
  }
  EXPECT_GT(tested, 50);
}

TEST(Horizon, LevelAndPitchedCamera) {
  const Intrinsics k = Intrinsics::naoV3(320, 240);
  Horizon h = CameraModel(k, cameraPose(Eigen::Vector3d(0, 0, 0.5), 0, 0)).horizon();
  EXPECT_EQ(h.kase, Horizon::Case::InsideImage);
  EXPECT_NEAR(h.line.vLeft, 120, 1e-9);
  EXPECT_NEAR(h.line.vRight, 120, 1e-9);
  EXPECT_TRUE(h.groundBelow);
  // Pitched down by p: the horizon rises by fy tan(p).
  h = CameraModel(k, cameraPose(Eigen::Vector3d(0, 0, 0.5), 0.3, 0.2)).horizon();
  EXPECT_NEAR(h.line.vLeft, 120 - k.fy * std::tan(0.2), 1e-9);
  EXPECT_NEAR(h.line.vRight, 120 - k.fy * std::tan(0.2), 1e-9);
  // Rolled (the camera's left side up): the line falls to the right, slope -fy/fx tan(roll).
  h = CameraModel(k, cameraPose(Eigen::Vector3d(0, 0, 0.5), 0, 0, 0.1)).horizon();
  EXPECT_NEAR((h.line.vRight - h.line.vLeft) / 320, -k.fy / k.fx * std::tan(0.1), 1e-9);
  // Looking steeply down: the horizon is above the image; up: the image is above the horizon.
  EXPECT_EQ(CameraModel(k, cameraPose(Eigen::Vector3d(0, 0, 0.5), 0, 0.8)).horizon().kase, Horizon::Case::AboveImage);
  EXPECT_EQ(CameraModel(k, cameraPose(Eigen::Vector3d(0, 0, 0.5), 0, -0.8)).horizon().kase,
            Horizon::Case::ImageAboveHorizon);
  // Rolled by 90 degrees: vertical horizon.
  h = CameraModel(k, cameraPose(Eigen::Vector3d(0, 0, 0.5), 0, 0, kPi / 2)).horizon();
  EXPECT_TRUE(h.vertical);
  EXPECT_EQ(h.kase, Horizon::Case::InsideImage);
  // Upside down: the ground is above the line.
  h = CameraModel(k, cameraPose(Eigen::Vector3d(0, 0, 0.5), 0, 0.1, kPi)).horizon();
  EXPECT_FALSE(h.groundBelow);
}

// Far ground points project onto the horizon; and the horizon matches the renderer's own bisection
// truth within 2 px (in practice to 1e-3 px) on 40 random poses, non-square pixels included.
TEST(Horizon, MatchesFarPointsAndRendererTruth) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> yaw(-kPi, kPi), pitch(-0.25, 0.5), roll(-0.35, 0.35);
  int inside = 0;
  for (int i = 0; i < 40; ++i) {
    // Small frames: the truth's horizon does not depend on the resolution, and the sanitized and
    // emulated runs render 40 of them.
    const Intrinsics k = i % 2 ? Intrinsics::naoV3(64, 48) : Intrinsics::bhuman2009().scaled(0.1, 0.2);
    const CameraModel cam(k, cameraPose(Eigen::Vector3d(0.05, 0, 0.5), yaw(rng), pitch(rng), roll(rng)));
    const Horizon h = cam.horizon();
    // Far point check: directions on the ground at 1e6 m.
    for (double a = -0.3; a <= 0.3; a += 0.1) {
      const Eigen::Vector3d fwd = cam.cameraToRobot().linear().col(0);
      const double heading = std::atan2(fwd.y(), fwd.x()) + a;
      const auto p = cam.project(Eigen::Vector3d(1e6 * std::cos(heading), 1e6 * std::sin(heading), 0));
      if (!p) continue;
      EXPECT_NEAR(p->y(), h.line.at(p->x(), k.width), 1e-3) << "pose " << i;
    }
    render::Scene scene;
    scene.hasBall = false;
    Image img;
    render::Truth truth;
    render::renderScene(scene, cam, img, truth);
    EXPECT_EQ(truth.horizonCase, h.kase) << "pose " << i;
    if (h.kase == Horizon::Case::InsideImage) {
      ++inside;
      EXPECT_NEAR(h.line.vLeft, truth.horizonLeft, 1e-3) << "pose " << i;
      EXPECT_NEAR(h.line.vRight, truth.horizonRight, 1e-3) << "pose " << i;
    }
  }
  EXPECT_GT(inside, 12);
}

}  // namespace
}  // namespace naovi::geometry
