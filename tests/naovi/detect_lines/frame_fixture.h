// A rendered frame run through the scan stage, as the pipeline would, for the detector tests.
#pragma once

#include <cmath>
#include <memory>

#include "naovi/color/lut.h"
#include "naovi/detect/context.h"
#include "naovi/geometry/camera_model.h"
#include "naovi/render/class_lut.h"
#include "naovi/render/renderer.h"
#include "naovi/scan/classifier.h"
#include "naovi/scan/field_boundary.h"
#include "naovi/scan/scanlines.h"

namespace naovi::testing {

// A Nao V3 top camera (QVGA unless told), 0.5 m above the ground, 5 cm in front of the feet.
inline geometry::CameraModel v3Camera(double yaw, double pitch, double roll = 0, int width = 320, int height = 240,
                                      double cameraHeight = 0.5) {
  return geometry::CameraModel(geometry::Intrinsics::naoV3(width, height),
                               geometry::cameraPose(Eigen::Vector3d(0.05, 0, cameraHeight), yaw, pitch, roll));
}

// A BitLut with boxes around the renderer's class colours (what a calibration would give).
inline color::BitLut renderLut() { return render::classBoxLut(); }

struct ScannedFrame {
  render::Scene scene;
  geometry::CameraModel camera;
  Image image;
  render::Truth truth;
  color::BitLut lut = renderLut();
  scan::FieldBoundary boundary;
  std::unique_ptr<scan::ScanlineSegmenter> scan;
  detect::FrameContext ctx;
};

// Renders, finds the boundary and segments the scanlines, with the renderer's exact classes
// (useLut false) or with renderLut() on the pixels.
inline std::unique_ptr<ScannedFrame> scanFrame(const render::Scene& scene, const geometry::CameraModel& camera,
                                               bool useLut = false, const scan::ScanlineConfig& scfg = {}) {
  auto f = std::make_unique<ScannedFrame>();
  f->scene = scene;
  f->camera = camera;
  render::renderScene(f->scene, f->camera, f->image, f->truth);
  const ImageView view = f->image.view();
  f->scan = std::make_unique<scan::ScanlineSegmenter>(view.width, view.height, scfg);
  if (useLut) {
    const auto cls = scan::lutClassifier(f->lut);
    f->boundary = scan::findFieldBoundary(view, f->camera, cls);
    f->scan->segment(view, f->boundary, cls);
  } else {
    const scan::ClassMapClassifier cls{f->truth.classes.data(), f->truth.width};
    f->boundary = scan::findFieldBoundary(view, f->camera, cls);
    f->scan->segment(view, f->boundary, cls);
  }
  f->ctx.image = nullptr;
  f->ctx.lut = &f->lut;
  f->ctx.ids = detect::ClassIds::fromLut(f->lut);
  f->ctx.camera = &f->camera;
  f->ctx.boundary = &f->boundary;
  f->ctx.scan = f->scan.get();
  return f;
}

// The image view must outlive the context: call this after scanFrame and keep the view.
struct ContextView {
  ImageView view;
  detect::FrameContext ctx;
  explicit ContextView(const ScannedFrame& f) : view(f.image.view()), ctx(f.ctx) { ctx.image = &view; }
};

// Field frame to the observer's robot frame.
inline Eigen::Vector2d fieldToRobot(const render::Scene& s, const Eigen::Vector2d& p) {
  const double c = std::cos(s.observer.z()), sn = std::sin(s.observer.z());
  const Eigen::Vector2d d = p - s.observer.head<2>();
  return Eigen::Vector2d(c * d.x() + sn * d.y(), -sn * d.x() + c * d.y());
}

// True when the ground point (robot frame) is seen in the rendered frame as `cls`, at least `margin`
// pixels inside the image.
inline bool seenAs(const ScannedFrame& f, const Eigen::Vector2d& g, int cls, double margin = 0) {
  const auto p = f.camera.project(Eigen::Vector3d(g.x(), g.y(), 0));
  if (!p) return false;
  if (p->x() < margin || p->y() < margin || p->x() >= f.truth.width - margin || p->y() >= f.truth.height - margin)
    return false;
  const int u = static_cast<int>(p->x()), v = static_cast<int>(p->y());
  return f.truth.classes[static_cast<std::size_t>(v) * f.truth.width + u] == cls;
}

}  // namespace naovi::testing
