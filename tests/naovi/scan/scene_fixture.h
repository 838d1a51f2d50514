// Rendered scenes shared by the scan tests.
#pragma once

#include <cmath>

#include "naovi/color/lut.h"
#include "naovi/geometry/camera_model.h"
#include "naovi/render/renderer.h"
#include "naovi/scan/classifier.h"

namespace naovi::testing {

// A Nao-like top camera: 0.5 m above the ground, 5 cm in front of the feet.
inline geometry::CameraModel naoCamera(double yaw, double pitch, double roll = 0, int width = 320, int height = 240,
                                       double cameraHeight = 0.5) {
  return geometry::CameraModel(geometry::Intrinsics::naoV3(width, height),
                               geometry::cameraPose(Eigen::Vector3d(0.05, 0, cameraHeight), yaw, pitch, roll));
}

struct Rendered {
  render::Scene scene;
  geometry::CameraModel camera;
  Image image;
  render::Truth truth;
};

inline Rendered renderFrame(const render::Scene& scene, const geometry::CameraModel& camera) {
  Rendered r{scene, camera, Image(), render::Truth()};
  render::renderScene(r.scene, r.camera, r.image, r.truth);
  return r;
}

// The renderer's exact class of every pixel, as a classifier.
inline scan::ClassMapClassifier exactClasses(const Rendered& r) {
  return scan::ClassMapClassifier{r.truth.classes.data(), r.truth.width};
}

// Boxes around the renderer's class colours; white and yellow overlap on purpose (masks with two bits,
// resolved by the priority rule) so that two different keys give one class.
inline color::BitLut boxLut() {
  color::BitLut lut;
  lut.setBox(lut.findClass("green"), 40, 160, 80, 120, 65, 105);
  lut.setBox(lut.findClass("white"), 150, 255, 100, 150, 100, 150);
  lut.setBox(lut.findClass("orange"), 60, 220, 0, 80, 170, 255);
  lut.setBox(lut.findClass("yellow"), 140, 255, 0, 130, 110, 180);
  lut.setBox(lut.findClass("blue"), 40, 130, 170, 230, 70, 115);
  lut.setBox(lut.findClass("red"), 40, 130, 90, 120, 190, 240);
  lut.setBox(lut.findClass("robotblue"), 30, 100, 160, 200, 95, 125);
  return lut;
}

// The same pixels in UYVY byte order.
inline Image toUyvy(const Image& yuyv) {
  Image out(yuyv.width(), yuyv.height(), PixelFormat::UYVY);
  for (int v = 0; v < yuyv.height(); ++v) {
    const std::uint8_t* a = yuyv.view().row(v);
    std::uint8_t* b = out.row(v);
    for (int i = 0; i < 2 * yuyv.width(); i += 4) {
      b[i] = a[i + 1];
      b[i + 1] = a[i];
      b[i + 2] = a[i + 3];
      b[i + 3] = a[i + 2];
    }
  }
  return out;
}

}  // namespace naovi::testing
