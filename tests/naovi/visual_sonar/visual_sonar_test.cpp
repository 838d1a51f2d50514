// The visual sonar against rendered truth: robots on the field at known places, the camera matrix from
// NaoMo's kinematics on one support leg; the obstacle distance per ray against the ray's intersection
// with the robots' footprints; the polar map kept over odometry with decay and clearing; bad input.
#include "naovi/detect/visual_sonar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "naomo/kinematics/camera_matrix.h"
#include "naomo/model/robot_model.h"
#include "naovi/render/renderer.h"

namespace naovi::detect {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRobotRadius = 0.12;  // the renderer's robot cylinder

const naomo::Kinematics& kinematics() {
  static const auto k = std::make_unique<naomo::Kinematics>(
      naomo::RobotModel::load(naomo::NaoVersion::V33, std::string(NAOKIT_SOURCE_DIR) + "/data/robots"));
  return *k;
}

// A BitLut with boxes around the renderer's class colours (what a colour calibration would give).
color::BitLut renderLut() {
  color::BitLut lut;
  lut.setBox(lut.findClass("green"), 40, 160, 80, 120, 65, 105);
  lut.setBox(lut.findClass("white"), 170, 255, 110, 150, 105, 150);
  lut.setBox(lut.findClass("orange"), 60, 220, 0, 80, 170, 255);
  return lut;
}

// Standing on the right leg with the left leg lifted; head yaw and pitch as given.
geometry::CameraModel oneLegCamera(double headYaw, double headPitch, bool bottom) {
  naomo::JointVector q{};
  q[naomo::index(naomo::Joint::HeadYaw)] = static_cast<float>(headYaw);
  q[naomo::index(naomo::Joint::HeadPitch)] = static_cast<float>(headPitch);
  q[naomo::index(naomo::Joint::LHipPitch)] = -0.5f;
  q[naomo::index(naomo::Joint::LKneePitch)] = 1.0f;
  q[naomo::index(naomo::Joint::LAnklePitch)] = -0.5f;
  return cameraFromKinematics(kinematics(), q, geometry::Intrinsics::naoV3(320, 240), bottom ? 1 : 0, false);
}

// First intersection of the ground ray at `bearing` from the robot origin with the robot cylinders.
double truthHit(const render::Scene& s, double bearing) {
  const Eigen::Vector2d dir(std::cos(bearing), std::sin(bearing));
  double best = std::numeric_limits<double>::infinity();
  const double c = std::cos(-s.observer.z()), sn = std::sin(-s.observer.z());
  for (const auto& r : s.robots) {
    const Eigen::Vector2d rel = r.position - s.observer.head<2>();
    const Eigen::Vector2d p(c * rel.x() - sn * rel.y(), sn * rel.x() + c * rel.y());  // robot frame
    const double t = p.dot(dir), d2 = p.squaredNorm() - t * t;
    if (d2 < kRobotRadius * kRobotRadius && t > 0)
      best = std::min(best, t - std::sqrt(kRobotRadius * kRobotRadius - d2));
  }
  return best;
}

struct Frame {
  Image image;
  render::Truth truth;
};
Frame render(const render::Scene& s, const geometry::CameraModel& cam) {
  Frame f;
  render::renderScene(s, cam, f.image, f.truth);
  return f;
}

render::Scene fieldWithRobots() {
  render::Scene s;
  s.hasBall = false;
  s.observer = Eigen::Vector3d(-1.5, 0, 0);
  // Seen from the observer: bearings [-0.40, -0.14] (0.9 m), [-0.10, 0.04] (1.8 m), [0.34, 0.52] (1.3 m).
  s.robots = {{{-0.6, -0.25}, render::Red}, {{0.3, -0.05}, render::RobotBlue}, {{-0.3, 0.55}, render::Red}};
  return s;
}

TEST(VisualSonar, ObstacleDistancesAgainstTruth) {
  const color::BitLut lut = renderLut();
  const VisualSonar sonar(VisualSonarConfig{}, lut);
  const render::Scene scene = fieldWithRobots();
  const geometry::CameraModel cam = oneLegCamera(0.0, 0.4, false);
  const Frame f = render(scene, cam);
  VisualSonarScan scan;
  sonar.scan(f.image.view(), lut, cam, scan);
  ASSERT_EQ(scan.rays.size(), 31u);
  int hits = 0, free = 0;
  double worst = 0;
  if (std::getenv("NAOVI_SONAR_DEBUG")) {
    render::writeClassPng("/tmp/sonar_classes.png", f.truth.classes.data(), 320, 240);
    for (const SonarRay& r : scan.rays)
      std::printf("b %.3f seen %d from %.3f free %.3f obst %d d %.3f px %.1f %.1f truth %.3f\n", r.bearing_rad, r.seen,
                  r.seenFrom, r.freeTo, r.obstacle, r.obstacleDistance, r.obstaclePixel.x(), r.obstaclePixel.y(),
                  truthHit(scene, r.bearing_rad));
  }
  for (const SonarRay& r : scan.rays) {
    ASSERT_TRUE(r.seen);
    // Truth over the ray's neighbourhood: a ray whose neighbours (+-0.06 rad) hit the same robot
    // surface must hit it; a ray whose wider neighbourhood (+-0.09 rad: the robots' silhouettes seen
    // from the camera are wider than their footprints seen from the origin) misses every robot must
    // stay free. Rays beside a robot see ground occluded by its body: no claim is made there.
    const double t = truthHit(scene, r.bearing_rad);
    const double tl = truthHit(scene, r.bearing_rad - 0.06), tr = truthHit(scene, r.bearing_rad + 0.06);
    // The hit point must be in the image (3 px margin) for the ray to see it.
    const auto hitPx = std::isfinite(t)
                           ? cam.project(Eigen::Vector3d(t * std::cos(r.bearing_rad), t * std::sin(r.bearing_rad), 0))
                           : std::nullopt;
    const bool inImage = hitPx && hitPx->x() > 3 && hitPx->y() > 3 && hitPx->x() < 317 && hitPx->y() < 237;
    if (inImage && std::abs(tl - t) < 0.15 && std::abs(tr - t) < 0.15 && t < 2.8) {
      ASSERT_TRUE(r.obstacle) << "bearing " << r.bearing_rad << " truth " << t;
      // One pixel of row is D^2 / (h fy) on the ground (1.2 cm at 1.5 m): allow 3 pixels.
      const double tol = 3 * t * t / (0.5 * cam.intrinsics().fy) + 0.01;
      EXPECT_NEAR(r.obstacleDistance, t, tol) << "bearing " << r.bearing_rad;
      worst = std::max(worst, std::abs(r.obstacleDistance - t));
      ++hits;
    } else {
      bool clear = true;
      for (double db = -0.09; db <= 0.09; db += 0.01)
        clear = clear && !std::isfinite(truthHit(scene, r.bearing_rad + db));
      if (!clear) continue;
      EXPECT_FALSE(r.obstacle) << "bearing " << r.bearing_rad << " at " << r.obstacleDistance;
      // Free until the ray leaves the image or reaches farDistance.
      EXPECT_GT(r.freeTo, r.seenFrom + 0.5);
      ++free;
    }
  }
  std::printf("[visual sonar] %d rays on robots (worst error %.3f m), %d free rays\n", hits, worst, free);
  EXPECT_GE(hits, 4);
  EXPECT_GE(free, 4);
}

TEST(VisualSonar, BottomCameraNearObstacleAndSupportLegs) {
  const color::BitLut lut = renderLut();
  const VisualSonar sonar(VisualSonarConfig{}, lut);
  render::Scene scene;
  scene.hasBall = false;
  scene.observer = Eigen::Vector3d(0, 0, 0);
  scene.robots = {{{0.45, 0.05}, render::Red}};
  const geometry::CameraModel cam = oneLegCamera(0.0, 0.1, true);
  const Frame f = render(scene, cam);
  VisualSonarScan scan;
  sonar.scan(f.image.view(), lut, cam, scan);
  double bestErr = 1e9;
  for (const SonarRay& r : scan.rays)
    if (std::abs(r.bearing_rad - 0.1) < 0.1 && r.obstacle)
      bestErr = std::min(bestErr, std::abs(r.obstacleDistance - truthHit(scene, r.bearing_rad)));
  EXPECT_LT(bestErr, 0.02);
  // Standing on the right or the left leg with both legs straight gives the same camera.
  naomo::JointVector q{};
  q[naomo::index(naomo::Joint::HeadPitch)] = 0.2f;
  const auto a = cameraFromKinematics(kinematics(), q, geometry::Intrinsics::naoV3(320, 240), 0, true);
  const auto b = cameraFromKinematics(kinematics(), q, geometry::Intrinsics::naoV3(320, 240), 0, false);
  EXPECT_TRUE(a.cameraToRobot().isApprox(b.cameraToRobot(), 1e-6));
  EXPECT_NEAR(a.cameraToRobot().translation().z(), 0.53, 0.03);
  EXPECT_THROW(cameraFromKinematics(kinematics(), q, geometry::Intrinsics::naoV3(320, 240), 2, true),
               std::invalid_argument);
}

TEST(ObstacleMemory, KeepsObstaclesWhileWalkingAndDecays) {
  const color::BitLut lut = renderLut();
  const VisualSonar sonar(VisualSonarConfig{}, lut);
  render::Scene scene;
  scene.hasBall = false;
  scene.observer = Eigen::Vector3d(-1.5, 0, 0);
  scene.robots = {{{-0.3, 0.0}, render::Red}};  // 1.2 m ahead, truth hit at 1.08 m
  ObstacleMemoryConfig mc;
  mc.decayTime_s = 4;
  ObstacleMemory mem(mc);
  VisualSonarScan scan;
  const geometry::CameraModel ahead = oneLegCamera(0.0, 0.3, false);
  {
    const Frame f = render(scene, ahead);
    sonar.scan(f.image.view(), lut, ahead, scan);
    mem.update(scan, 0.5 * (scan.rays[1].bearing_rad - scan.rays[0].bearing_rad));
  }
  ObstacleMap map;
  mem.fill(map, 36, -kPi, kPi / 18);
  const int front = 18;  // the bin [0, 10 deg)
  ASSERT_NE(map.distance[front] == ObstacleMap::kFree && map.distance[front - 1] == ObstacleMap::kFree, true);
  // Walk 0.5 m forward in 5 steps of 0.4 s while looking far to the left (the robot is out of view).
  const geometry::CameraModel aside = oneLegCamera(1.2, 0.3, false);
  for (int i = 0; i < 5; ++i) {
    mem.predict(Eigen::Vector3d(0.1, 0, 0), 0.4);
    scene.observer.x() += 0.1;
    const Frame f = render(scene, aside);
    sonar.scan(f.image.view(), lut, aside, scan);
    mem.update(scan, 0.5 * (scan.rays[1].bearing_rad - scan.rays[0].bearing_rad));
  }
  mem.fill(map, 36, -kPi, kPi / 18);
  double nearest = 1e9;
  for (double d : map.distance)
    if (d != ObstacleMap::kFree) nearest = std::min(nearest, d);
  EXPECT_NEAR(nearest, 1.08 - 0.5, 0.06);  // moved with the odometry
  // A turn by 90 degrees to the left puts it at the robot's right (bearing -90 deg).
  mem.predict(Eigen::Vector3d(0, 0, kPi / 2), 0.1);
  mem.fill(map, 36, -kPi, kPi / 18);
  EXPECT_NE(map.distance[9], ObstacleMap::kFree);  // the bin [-90, -80) deg
  // Long unseen: forgotten (confidence exp(-t / 4 s) below 0.3 after 5 s more).
  mem.predict(Eigen::Vector3d::Zero(), 5.0);
  EXPECT_TRUE(mem.points().empty());
}

TEST(ObstacleMemory, FreeRaysClearStalePoints) {
  const color::BitLut lut = renderLut();
  const VisualSonar sonar(VisualSonarConfig{}, lut);
  render::Scene scene;
  scene.hasBall = false;
  scene.observer = Eigen::Vector3d(-1.5, 0, 0);
  scene.robots = {{{-0.5, 0.0}, render::Red}};
  ObstacleMemory mem;
  VisualSonarScan scan;
  const geometry::CameraModel cam = oneLegCamera(0.0, 0.3, false);
  const double hw = 0.04;
  Frame f = render(scene, cam);
  sonar.scan(f.image.view(), lut, cam, scan);
  mem.update(scan, hw);
  ASSERT_FALSE(mem.points().empty());
  scene.robots.clear();  // it walked away
  f = render(scene, cam);
  sonar.scan(f.image.view(), lut, cam, scan);
  mem.update(scan, hw);
  EXPECT_TRUE(mem.points().empty());
}

// scan() keeps the rays' pixels while the camera model stays the same: its result must equal the
// plain scanReference() (which projects every frame) field by field, for still and changing cameras.
TEST(VisualSonar, CachedRaysEqualTheReference) {
  const color::BitLut lut = renderLut();
  const VisualSonar sonar(VisualSonarConfig{}, lut);
  const render::Scene scene = fieldWithRobots();
  const geometry::CameraModel cams[] = {
      oneLegCamera(0.0, 0.4, false), oneLegCamera(0.4, 0.2, false), oneLegCamera(-0.3, 0.1, true),
      geometry::CameraModel(geometry::Intrinsics::naoV3(320, 240),
                            geometry::cameraPose(Eigen::Vector3d(0, 0, 0.5), 0, -0.8))};
  std::vector<Frame> frames;
  for (const auto& c : cams) frames.push_back(render(scene, c));
  auto same = [](const VisualSonarScan& a, const VisualSonarScan& b) {
    ASSERT_EQ(a.rays.size(), b.rays.size());
    for (std::size_t i = 0; i < a.rays.size(); ++i) {
      const SonarRay &x = a.rays[i], &y = b.rays[i];
      EXPECT_EQ(x.bearing_rad, y.bearing_rad) << i;
      EXPECT_EQ(x.seen, y.seen) << i;
      EXPECT_EQ(x.seenFrom, y.seenFrom) << i;
      EXPECT_EQ(x.freeTo, y.freeTo) << i;
      EXPECT_EQ(x.obstacle, y.obstacle) << i;
      EXPECT_EQ(x.obstacleDistance, y.obstacleDistance) << i;
      EXPECT_EQ(x.obstacleGround, y.obstacleGround) << i;
      EXPECT_EQ(x.obstaclePixel, y.obstaclePixel) << i;
    }
  };
  VisualSonarScan fast, ref;
  int obstacles = 0;
  // A new camera walks the rays directly, the second frame with it keeps the ray pixels, later ones
  // walk the kept pixels; then the first camera again (a change back).
  for (int k : {0, 0, 0, 1, 1, 2, 2, 3, 3, 3, 0}) {
    sonar.scan(frames[k].image.view(), lut, cams[k], fast);
    sonar.scanReference(frames[k].image.view(), lut, cams[k], ref);
    same(fast, ref);
    for (const auto& r : fast.rays) obstacles += r.obstacle;
  }
  EXPECT_EQ(sonar.rayRebuilds(), 5);  // camera changes
  EXPECT_EQ(sonar.rayCaches(), 4);    // pixels kept
  EXPECT_GT(obstacles, 8);            // the comparison covered rays with obstacles
}

// The direct walk (a new camera model every frame: a walking robot) against scanReference on many
// random camera poses (heights, yaws all round, pitches from the sky to the feet, rolls; some with lens
// distortion, where the walk calls the camera model), on two rendered images (any image serves: the
// walks classify the pixels the pose puts on their rays). Every fourth pose also scans twice more
// (kept pixels, then walking them).
TEST(VisualSonar, DirectWalkEqualsTheReferenceOnManyPoses) {
#if defined(__i386__) || defined(__SANITIZE_ADDRESS__)
  const int poses = 40;  // qemu emulates the x87 in software
#else
  const int poses = 250;
#endif
  const color::BitLut lut = renderLut();
  const VisualSonar sonar(VisualSonarConfig{}, lut);
  render::Scene lines;
  lines.observer = Eigen::Vector3d(-0.7, 0.3, 0.4);
  const Frame images[] = {render(fieldWithRobots(), oneLegCamera(0.0, 0.3, false)),
                          render(lines, oneLegCamera(0.2, 0.35, false))};
  std::uint32_t state = 12345;
  auto uni = [&state] {  // a small LCG: the same poses on every platform
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / 16777216.0;
  };
  VisualSonarScan fast, ref;
  int obstacles = 0, seen = 0;
  for (int i = 0; i < poses; ++i) {
    geometry::Intrinsics in = geometry::Intrinsics::naoV3(320, 240);
    if (i % 7 == 3) in.distortion.k1 = -0.05 + 0.1 * uni();
    const double height = 0.3 + 0.3 * uni(), yaw = (uni() - 0.5) * 2 * kPi, pitch = -0.3 + 1.2 * uni(),
                 roll = (uni() - 0.5) * 0.4;
    const geometry::CameraModel cam(in,
                                    geometry::cameraPose(Eigen::Vector3d(0.05 * uni(), 0, height), yaw, pitch, roll));
    const ImageView view = images[i % 2].image.view();
    for (int repeat = 0; repeat < (i % 4 == 0 ? 3 : 1); ++repeat) {
      sonar.scan(view, lut, cam, fast);
      sonar.scanReference(view, lut, cam, ref);
      ASSERT_EQ(fast.rays.size(), ref.rays.size());
      for (std::size_t k = 0; k < ref.rays.size(); ++k) {
        const SonarRay &x = fast.rays[k], &y = ref.rays[k];
        SCOPED_TRACE("pose " + std::to_string(i) + ", scan " + std::to_string(repeat) + ", ray " + std::to_string(k));
        ASSERT_EQ(x.bearing_rad, y.bearing_rad);
        ASSERT_EQ(x.seen, y.seen);
        ASSERT_EQ(x.seenFrom, y.seenFrom);
        ASSERT_EQ(x.freeTo, y.freeTo);
        ASSERT_EQ(x.obstacle, y.obstacle);
        ASSERT_EQ(x.obstacleDistance, y.obstacleDistance);
        ASSERT_EQ(x.obstacleGround, y.obstacleGround);
        ASSERT_EQ(x.obstaclePixel, y.obstaclePixel);
        obstacles += y.obstacle;
        seen += y.seen;
      }
    }
  }
  std::printf("%d rays seen, %d with an obstacle\n", seen, obstacles);
  EXPECT_EQ(sonar.rayRebuilds(), poses);
  EXPECT_GT(seen, 10 * poses);      // most poses see ground
  EXPECT_GT(obstacles, poses / 2);  // and obstacles
}

TEST(VisualSonar, BadInput) {
  const color::BitLut lut = renderLut();
  const VisualSonar sonar(VisualSonarConfig{}, lut);
  VisualSonarScan scan;
  // The sky: no ground, every ray unseen.
  const geometry::CameraModel sky(geometry::Intrinsics::naoV3(320, 240),
                                  geometry::cameraPose(Eigen::Vector3d(0, 0, 0.5), 0, -0.8));
  render::Scene scene;
  Frame f = render(scene, sky);
  sonar.scan(f.image.view(), lut, sky, scan);
  for (const auto& r : scan.rays) EXPECT_FALSE(r.seen);
  // A NaN camera pose: nothing projects, nothing seen, no crash.
  Eigen::Isometry3d nanPose = geometry::cameraPose(Eigen::Vector3d(0, 0, 0.5), 0, 0.3);
  nanPose.translation().z() = std::numeric_limits<double>::quiet_NaN();
  const geometry::CameraModel nanCam(geometry::Intrinsics::naoV3(320, 240), nanPose);
  sonar.scan(f.image.view(), lut, nanCam, scan);
  for (const auto& r : scan.rays) EXPECT_FALSE(r.seen);
  // Wrong image size.
  const geometry::CameraModel small(geometry::Intrinsics::naoV3(160, 120), oneLegCamera(0, 0.3, false).cameraToRobot());
  EXPECT_THROW(sonar.scan(f.image.view(), lut, small, scan), std::invalid_argument);
  // No field at all (the carpet missing): every seen ray has an obstacle at its first pixels.
  scene.showCarpet = false;
  const geometry::CameraModel cam = oneLegCamera(0.0, 0.3, false);
  f = render(scene, cam);
  sonar.scan(f.image.view(), lut, cam, scan);
  for (const auto& r : scan.rays) {
    ASSERT_TRUE(r.seen);
    EXPECT_TRUE(r.obstacle);
    EXPECT_LT(r.obstacleDistance, r.seenFrom + 0.05);
  }
  // Config and LUT errors.
  VisualSonarConfig c;
  c.rays = 0;
  EXPECT_THROW(VisualSonar(c, lut), std::invalid_argument);
  c = VisualSonarConfig{};
  c.farDistance = c.nearDistance;
  EXPECT_THROW(VisualSonar(c, lut), std::invalid_argument);
  EXPECT_THROW(VisualSonar(VisualSonarConfig{}), std::invalid_argument);  // no field classes
  color::BitLut other({{"floor", {1, 2, 3}}});
  EXPECT_THROW(VisualSonar(VisualSonarConfig{}, other), std::invalid_argument);
  ObstacleMemory mem;
  EXPECT_THROW(mem.predict(Eigen::Vector3d(std::nan(""), 0, 0), 0.1), std::invalid_argument);
  EXPECT_THROW(mem.predict(Eigen::Vector3d::Zero(), -1), std::invalid_argument);
  ObstacleMap map;
  EXPECT_THROW(mem.fill(map, 0, 0, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace naovi::detect
