// Rendered scenes shared by the scan tests.
#pragma once

#include <cmath>

#include "naovi/geometry/camera_model.h"
#include "naovi/render/renderer.h"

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

}  // namespace naovi::testing
