// Camera model: pinhole intrinsics (non-square pixels allowed), the camera's pose in the robot frame,
// projection of robot points into the image and of image points onto the ground plane (z = 0), and the
// horizon line (where the ground plane's points at infinity meet the image).
//
// Frames (docs/vision.md): robot x forward, y left, z up, origin on the ground between the feet; camera
// x along the optical axis, y left, z up; image u right, v down. Image coordinates are continuous in the
// luma-sample grid: pixel (i, j) covers [i, i+1) x [j, j+1), so its centre is (i + 0.5, j + 0.5).
//
// Lens distortion is not modelled yet. Every conversion between pixels and camera rays goes through
// CameraModel::pixelToRay and CameraModel::rayToPixel, the one place a distortion model will go.
#pragma once

#include <Eigen/Geometry>
#include <optional>

namespace naovi::geometry {

// Pinhole intrinsics in the image's own pixel grid. fx and fy are focal lengths in pixels of that grid;
// for the B-Human 2009 frames (640 luma samples x 240 rows, each row two sensor rows) fx = 2 fy.
struct Intrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0;  // pixels
  double cx = 0, cy = 0;  // principal point, pixels (continuous coordinates)

  // Principal point at the image centre; focal lengths from the full opening angles (radians).
  // Throws std::invalid_argument for non-positive sizes or angles outside (0, pi).
  static Intrinsics fromOpeningAngles(int width, int height, double horizontalFov_rad, double verticalFov_rad);
  // Nao V3 (OV7670): 47.8 x 36.8 degrees.
  static Intrinsics naoV3(int width, int height);
  // Nao V4 to V6 (MT9M114): 60.9 x 47.6 degrees.
  static Intrinsics naoV4(int width, int height);
  // The B-Human 2009 log's CameraInfo (320 x 240 macropixels, focal length 385.54 px, optical centre
  // (160, 120)) expressed in the 640 x 240 luma grid of its frames: fx = 771.08, fy = 385.54, (320, 120).
  static Intrinsics bhuman2009();
  // Same intrinsics for an image scaled by (sx, sy), e.g. 0.5 for VGA to QVGA.
  Intrinsics scaled(double sx, double sy) const;
  // Height of a pixel over its width as seen by the lens: fx / fy.
  double pixelAspect() const { return fx / fy; }
  bool valid() const { return width > 0 && height > 0 && fx > 0 && fy > 0; }
};

// A straight line in the image, v = vLeft + (vRight - vLeft) * u / width, given at the image's left edge
// (u = 0) and right edge (u = width).
struct ImageLine {
  double vLeft = 0, vRight = 0;
  double at(double u, int width) const { return vLeft + (vRight - vLeft) * u / width; }
};

struct Horizon {
  enum class Case {
    AboveImage,        // the horizon lies above the image: every pixel looks down at the ground
    InsideImage,       // the horizon crosses the image
    ImageAboveHorizon  // the whole image is above the horizon (the camera looks at the sky): no ground
  };
  Case kase = Case::InsideImage;
  // The horizon at both image edges (thesis eq. 6.19 and 6.20). Meaningful unless `vertical`.
  ImageLine line;
  // True when the horizon runs (nearly) vertically in the image (camera rolled by about 90 degrees); then
  // `line` is not defined and only `kase` and groundBelow hold.
  bool vertical = false;
  // True when the ground is below the line in the image (v larger), false for an upside-down camera.
  bool groundBelow = true;
};

class CameraModel {
 public:
  CameraModel() = default;
  // cameraToRobot maps camera-frame points into the robot frame (translation: the camera's position).
  // Throws std::invalid_argument for invalid intrinsics.
  CameraModel(const Intrinsics& intrinsics, const Eigen::Isometry3d& cameraToRobot);

  const Intrinsics& intrinsics() const { return k_; }
  const Eigen::Isometry3d& cameraToRobot() const { return pose_; }

  // Ray through continuous image point (u, v) in the camera frame (x component 1, not normalised).
  Eigen::Vector3d pixelToRay(double u, double v) const;
  // Image point of a camera-frame direction with positive x; nullopt when x <= 0 (behind the camera).
  std::optional<Eigen::Vector2d> rayToPixel(const Eigen::Vector3d& rayCamera) const;

  // Robot-frame point to image point; nullopt when the point is not in front of the camera. The result
  // may lie outside the image.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& pointRobot) const;
  // Image point to the ground plane z = 0 (robot frame x, y); nullopt when the ray does not go down.
  std::optional<Eigen::Vector2d> imageToGround(double u, double v) const;
  // Image point to the horizontal plane z = height (e.g. the ball centre's height).
  std::optional<Eigen::Vector2d> imageToPlane(double u, double v, double height) const;

  Horizon horizon() const;

 private:
  Intrinsics k_;
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
};

// A camera pose from the camera's position in the robot frame and its yaw, pitch and roll (radians;
// pitch positive looks down, yaw positive looks left, roll positive tilts the image clockwise as seen
// from behind the camera, i.e. rotation about the optical axis x). R = Rz(yaw) * Ry(pitch) * Rx(roll).
Eigen::Isometry3d cameraPose(const Eigen::Vector3d& position, double yaw, double pitch, double roll = 0);

}  // namespace naovi::geometry
