// CameraModel::project and imageToGround (the ground plane z = 0), inline, for detectors that call
// them per pixel or per sample (the line points, the visual sonar's rays). For a camera without lens
// distortion: the same arithmetic in the same order as the camera model (pixelToRay's pinhole ray, the
// pose's rotation, the plane's intersection; the pose's inverse computed once instead of per call),
// so the same results. With distortion, and where floating point keeps excess precision (the x87 of
// the Geode build, where an inline copy rounds differently from the camera model's own functions),
// it calls the camera model.
#pragma once

#include <cfloat>
#include <cmath>
#include <optional>

#include <Eigen/Geometry>

#include "naovi/geometry/camera_model.h"

namespace naovi::geometry {

class InlineCamera {
 public:
  explicit InlineCamera(const CameraModel& cam)
      : cam_(cam),
        pinhole_(FLT_EVAL_METHOD == 0 && !cam.intrinsics().distortion.any()),
        inv_(cam.cameraToRobot().inverse()),
        cx_(cam.intrinsics().cx),
        cy_(cam.intrinsics().cy),
        fx_(cam.intrinsics().fx),
        fy_(cam.intrinsics().fy) {}
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p) const {
    if (!pinhole_) return cam_.project(p);
    const Eigen::Vector3d r = inv_ * p;
    if (!(r.x() > 1e-9) || !std::isfinite(r.y()) || !std::isfinite(r.z())) return std::nullopt;
    return Eigen::Vector2d(cx_ - fx_ * r.y() / r.x(), cy_ - fy_ * r.z() / r.x());
  }
  std::optional<Eigen::Vector2d> imageToGround(double u, double v) const {
    if (!pinhole_) return cam_.imageToGround(u, v);
    const Eigen::Vector3d d = cam_.cameraToRobot().linear() * Eigen::Vector3d(1.0, -(u - cx_) / fx_, -(v - cy_) / fy_);
    const Eigen::Vector3d& t = cam_.cameraToRobot().translation();
    const double dz = 0.0 - t.z();
    if (!d.allFinite() || !std::isfinite(dz) || std::abs(d.z()) < 1e-12 || !(dz / d.z() > 0)) return std::nullopt;
    const double s = dz / d.z();
    return Eigen::Vector2d(t.x() + s * d.x(), t.y() + s * d.y());
  }

 private:
  const CameraModel& cam_;
  bool pinhole_;
  Eigen::Isometry3d inv_;
  double cx_, cy_, fx_, fy_;
};

}  // namespace naovi::geometry
