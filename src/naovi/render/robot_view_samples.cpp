#include "naovi/render/robot_view_samples.h"

#include <cmath>
#include <random>

#include "naovi/geometry/camera_model.h"
#include "naovi/render/class_lut.h"
#include "naovi/render/renderer.h"
#include "naovi/render/robot_views.h"
#include "naovi/scan/classifier.h"
#include "naovi/scan/field_boundary.h"
#include "naovi/scan/scanlines.h"

namespace naovi::render {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kWidth = 320, kHeight = 240;  // QVGA

}  // namespace

detect::RobotPercept::View viewOfAngle(double angle) {
  using View = detect::RobotPercept::View;
  if (angle < 30 * kPi / 180) return View::Front;
  if (angle > 150 * kPi / 180) return View::Back;
  if (angle > 60 * kPi / 180 && angle < 120 * kPi / 180) return View::Lateral;
  return View::Unknown;
}

std::vector<RobotViewSample> renderRobotViewSamples(std::uint32_t seed, int frames, RobotViewSampleCounts* counts,
                                                    const std::function<void(int)>& progress) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0, 1);
  const color::BitLut lut = classBoxLut();
  detect::RobotDetector det;
  std::vector<RobotViewSample> out;
  RobotViewSampleCounts n;
  Image img;
  scan::ScanlineSegmenter seg(kWidth, kHeight);
  for (int i = 0; i < frames; ++i) {
    Scene s;
    s.hasBall = false;
    s.observer = Eigen::Vector3d(-2 + 2.5 * uni(rng), -1 + 2 * uni(rng), (uni(rng) - 0.5) * 1.0);
    s.effects.noiseSigma = 2;
    s.effects.seed = seed + static_cast<std::uint32_t>(i);
    const double dist = 1.0 + 2.0 * uni(rng), bearing = (uni(rng) - 0.5) * 0.4;
    const double a = s.observer.z() + bearing;
    PosedRobot r;
    r.position = s.observer.head<2>() + dist * Eigen::Vector2d(std::cos(a), std::sin(a));
    r.team = uni(rng) < 0.5 ? Red : RobotBlue;
    // Facings spread over the three views and the angles between them.
    r.heading = a + kPi + (uni(rng) - 0.5) * 2 * kPi;
    // A Nao V3 top camera, 0.5 m high, looking at the robot's foot.
    const geometry::CameraModel cam(geometry::Intrinsics::naoV3(kWidth, kHeight),
                                    geometry::cameraPose(Eigen::Vector3d(0.05, 0, 0.5), 0, std::atan2(0.45, dist)));
    Truth truth;
    renderScene(s, cam, img, truth);
    const std::vector<PaintedRobot> painted = paintRobots({r}, s, cam, img, truth);
    ++n.frames;
    if (progress) progress(i + 1);
    if (painted[0].markerPixels < 30) continue;
    ++n.visible;
    const ImageView view = img.view();
    const auto cls = scan::lutClassifier(lut);
    const scan::FieldBoundary boundary = scan::findFieldBoundary(view, cam, cls);
    seg.segment(view, boundary, cls);
    detect::FrameContext ctx;
    ctx.image = &view;
    ctx.lut = &lut;
    ctx.ids = detect::ClassIds::fromLut(lut);
    ctx.camera = &cam;
    ctx.boundary = &boundary;
    ctx.scan = &seg;
    detect::Percepts p;
    det.detect(ctx, p);
    const Eigen::Vector2d foot = painted[0].truth.robot.head<2>();
    int best = -1;
    double bestD = 0.4;
    for (std::size_t k = 0; k < p.robots.size(); ++k) {
      if (!p.robots[k].ground.valid) continue;
      const double d = (p.robots[k].ground.position - foot).norm();
      const bool team = (p.robots[k].team == detect::RobotPercept::Team::Red) == (r.team == Red);
      if (team && d < bestD) {
        bestD = d;
        best = static_cast<int>(k);
      }
    }
    if (best < 0) continue;
    ++n.detected;
    out.push_back({det.candidates()[static_cast<std::size_t>(best)].features, viewOfAngle(painted[0].viewAngle), dist,
                   bestD / dist});
  }
  if (counts) *counts = n;
  return out;
}

}  // namespace naovi::render
