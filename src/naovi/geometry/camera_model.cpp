#include "naovi/geometry/camera_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace naovi::geometry {

namespace {
constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }
}  // namespace

Intrinsics Intrinsics::fromOpeningAngles(int width, int height, double hfov, double vfov) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("Intrinsics: image size " + std::to_string(width) + "x" + std::to_string(height) +
                                " is not positive");
  if (!(hfov > 0 && hfov < kPi) || !(vfov > 0 && vfov < kPi))
    throw std::invalid_argument("Intrinsics: opening angles must lie in (0, pi) rad, got " + std::to_string(hfov) +
                                " x " + std::to_string(vfov));
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.cx = width / 2.0;
  k.cy = height / 2.0;
  k.fx = k.cx / std::tan(hfov / 2);
  k.fy = k.cy / std::tan(vfov / 2);
  return k;
}

Intrinsics Intrinsics::naoV3(int width, int height) { return fromOpeningAngles(width, height, deg(47.8), deg(36.8)); }
Intrinsics Intrinsics::naoV4(int width, int height) { return fromOpeningAngles(width, height, deg(60.9), deg(47.6)); }

Intrinsics Intrinsics::bhuman2009() {
  Intrinsics k;
  k.width = 640;
  k.height = 240;
  k.fx = 2 * 385.54;
  k.fy = 385.54;
  k.cx = 2 * 160.0;
  k.cy = 120.0;
  return k;
}

Intrinsics Intrinsics::scaled(double sx, double sy) const {
  Intrinsics k = *this;
  k.width = static_cast<int>(std::lround(width * sx));
  k.height = static_cast<int>(std::lround(height * sy));
  k.fx *= sx;
  k.cx *= sx;
  k.fy *= sy;
  k.cy *= sy;
  return k;
}

CameraModel::CameraModel(const Intrinsics& intrinsics, const Eigen::Isometry3d& cameraToRobot)
    : k_(intrinsics), pose_(cameraToRobot) {
  if (!k_.valid())
    throw std::invalid_argument("CameraModel: invalid intrinsics (size " + std::to_string(k_.width) + "x" +
                                std::to_string(k_.height) + ", fx " + std::to_string(k_.fx) + ", fy " +
                                std::to_string(k_.fy) + ")");
}

Eigen::Vector3d CameraModel::pixelToRay(double u, double v) const {
  return {1.0, -(u - k_.cx) / k_.fx, -(v - k_.cy) / k_.fy};
}

std::optional<Eigen::Vector2d> CameraModel::rayToPixel(const Eigen::Vector3d& r) const {
  if (!(r.x() > 1e-9)) return std::nullopt;
  return Eigen::Vector2d(k_.cx - k_.fx * r.y() / r.x(), k_.cy - k_.fy * r.z() / r.x());
}

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p) const {
  return rayToPixel(pose_.inverse() * p);
}

std::optional<Eigen::Vector2d> CameraModel::imageToPlane(double u, double v, double height) const {
  const Eigen::Vector3d d = pose_.linear() * pixelToRay(u, v);
  const Eigen::Vector3d& t = pose_.translation();
  const double dz = height - t.z();
  // The ray must move towards the plane: for a plane below the camera it has to point down.
  if (std::abs(d.z()) < 1e-12 || dz / d.z() <= 0) return std::nullopt;
  const double s = dz / d.z();
  return Eigen::Vector2d(t.x() + s * d.x(), t.y() + s * d.y());
}

std::optional<Eigen::Vector2d> CameraModel::imageToGround(double u, double v) const { return imageToPlane(u, v, 0.0); }

Horizon CameraModel::horizon() const {
  // The ground's points at infinity are the directions d with d.z = 0 in the robot frame. A camera ray r
  // is such a direction when (R r).z = n . r = 0 with n = R^T e_z (the third row of R). With
  // r = (1, -(u - cx) / fx, -(v - cy) / fy) this gives, at the image edges u = 0 and u = width
  // (thesis eq. 6.19 and 6.20):  v = cy + fy * (n0 - n1 (u - cx) / fx) / n2.
  const Eigen::Matrix3d& R = pose_.linear();
  const Eigen::Vector3d n = R.row(2).transpose();
  Horizon h;
  // Ray elevation sign at a pixel: negative = looks down at the ground.
  auto down = [&](double u, double v) { return n.dot(pixelToRay(u, v)) < 0; };
  const double W = k_.width, H = k_.height;
  const int nDown = down(0, 0) + down(W, 0) + down(0, H) + down(W, H);
  h.kase = nDown == 4   ? Horizon::Case::AboveImage
           : nDown == 0 ? Horizon::Case::ImageAboveHorizon
                        : Horizon::Case::InsideImage;
  // n2 is the vertical image axis' share: near zero when the camera is rolled by 90 degrees.
  const double n2 = -n.z() / k_.fy;  // coefficient of v in n . r
  const double n1 = -n.y() / k_.fx;  // coefficient of u
  if (std::abs(n2) * H < 1e-9 * (std::abs(n1) * W + std::abs(n.x()) + 1e-300)) {
    h.vertical = true;
    h.groundBelow = true;
    return h;
  }
  // n . r = n0 + n1 (u - cx) + n2 (v - cy) = 0
  auto vAt = [&](double u) { return k_.cy - (n.x() + n1 * (u - k_.cx)) / n2; };
  h.line.vLeft = vAt(0);
  h.line.vRight = vAt(W);
  // Moving down the image (v up) changes n . r by n2: the ground (n . r < 0) is below when n2 < 0.
  h.groundBelow = n2 < 0;
  return h;
}

Eigen::Isometry3d cameraPose(const Eigen::Vector3d& position, double yaw, double pitch, double roll) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = position;
  return T;
}

}  // namespace naovi::geometry
