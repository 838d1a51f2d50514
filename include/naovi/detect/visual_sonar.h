// The visual sonar: rays over the ground from the robot's feet outward, projected into the image
// through the camera matrix (from NaoMo's kinematics, on both feet or on one support leg), each scanned
// to the first pixel that is neither field nor line (a run of such pixels, against noise). The nearest
// such point per ray is an obstacle's foot on the ground. A polar obstacle map (angle bins of distance)
// keeps what was seen while the robot moves: odometry moves the remembered obstacle points, their
// confidence decays with time, and rays that see free ground clear what lies before their end.
//
// Frames: robot frame (x forward, y left, origin on the ground between the feet); bearings in radians,
// counter-clockwise from x. See docs/camera-model.md.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "naovi/color/lut.h"
#include "naovi/detect/percepts.h"
#include "naovi/geometry/camera_model.h"
#include "naovi/image.h"

namespace naomo {
class Kinematics;
}

namespace naovi::detect {

struct VisualSonarConfig {
  int rays = 31;                // rays spread evenly over the camera's ground footprint's bearings
  double maxBearing_rad = 1.0;  // rays are limited to bearings in [-max, max] (robot frame)
  double nearDistance = 0.12;   // scan start: just in front of the feet (metres from the origin)
  double farDistance = 3.0;     // scan end
  int minObstacleRun = 3;       // consecutive non-field pixels (along the ray) that make an obstacle
  int samplesPerRay = 24;       // ground points per ray projected into the image (the curve's chords)
  // Field lines are white, and so are the Nao robots. A white run along the ray is a line unless its
  // ground extent exceeds maxLineRun (a 5 cm line crossing the ray at 5 degrees or more spans under
  // 0.6 m, the 0.6 m centre circle touching the ray about 0.5 m; a Nao's white legs, 0.28 m up to the
  // waist band, seen from 0.5 m height span more than their distance) or it ends in an obstacle pixel
  // (the team-coloured waist band above the white legs); then the obstacle starts where the white run
  // started. A straight line running along the ray is reported as an obstacle (documented limitation).
  double maxLineRun = 0.7;  // metres on the ground
  // The 1-based LUT class indices of the field (green) and of the lines (white): a pixel of any other
  // class, or of no class, is an obstacle pixel. Set from the LUT's "green" and "white" by VisualSonar's
  // LUT constructor.
  std::vector<std::uint8_t> fieldClasses;
  std::vector<std::uint8_t> lineClasses;
};

struct SonarRay {
  double bearing_rad = 0;
  bool seen = false;                     // some ground of this ray between near and far distance lies in the image
  double seenFrom = 0;                   // ground distance of the ray's first pixel in the image
  double freeTo = 0;                     // ground distance up to which the ray saw only field (or to the obstacle)
  bool obstacle = false;                 // an obstacle pixel run was found
  double obstacleDistance = 0;           // its ground distance from the robot origin
  Eigen::Vector2d obstacleGround{0, 0};  // robot frame
  Eigen::Vector2d obstaclePixel{0, 0};   // image point of the run's first pixel
};

struct VisualSonarScan {
  std::int64_t timestamp_us = 0;
  std::vector<SonarRay> rays;
};

class VisualSonar {
 public:
  // Throws std::invalid_argument for a bad config (rays < 1, distances not 0 < near < far, run < 1,
  // samples < 2, maxLineRun <= 0, no field classes).
  explicit VisualSonar(VisualSonarConfig config);
  // Field and line classes from the LUT's "green" and "white" (throws std::invalid_argument when the LUT
  // has no "green").
  VisualSonar(VisualSonarConfig config, const color::Classifier& lut);
  const VisualSonarConfig& config() const { return cfg_; }

  // Scans one frame into out (its ray vector is reused: no allocation after the first call). Throws
  // std::invalid_argument when the image does not match the camera model's size. A camera that sees no
  // ground gives rays with seen = false (documented empty result).
  //
  // The rays' pixels (and each pixel's ground point) depend only on the camera model. A frame whose
  // camera model (intrinsics or pose), image stride or pixel format differs from the previous frame's
  // walks the rays directly, stepping and classifying their pixels up to each ray's obstacle (a
  // moving camera: every frame); when the next frame has the same camera model the rays' pixels are
  // kept, and later frames cost one classification per ray pixel. Ground points are computed only
  // where needed, with the camera model's arithmetic inline (geometry::InlineCamera). The
  // result is the same either way (scanReference is the plain version that projects every frame with
  // the camera model's own functions). The cache makes scan() not thread-safe: one VisualSonar per
  // thread.
  void scan(const ImageView& image, const color::Classifier& lut, const geometry::CameraModel& camera,
            VisualSonarScan& out) const;
  // The plain version: projects the rays of this frame as it steps along them (no cache).
  void scanReference(const ImageView& image, const color::Classifier& lut, const geometry::CameraModel& camera,
                     VisualSonarScan& out) const;
  // How often scan() saw the camera model change (each such frame walks the rays directly).
  int rayRebuilds() const { return rebuilds_; }
  // How often scan() kept the rays' pixels (the second frame of an unchanged camera model).
  int rayCaches() const { return builds_; }

 private:
  struct RayPixel {
    std::int32_t yOff, cOff;  // byte offsets of its luma sample and its macropixel's Cb in the image
    std::int16_t u, v;
  };
  struct RayPath {
    double bearing_rad = 0;
    double seenFrom = 0;
    int first = 0, count = 0;  // pixels_[first .. first + count)
  };
  void buildRays(const ImageView& img, const geometry::CameraModel& camera) const;
  template <class Lut>
  void walkRays(const ImageView& img, const Lut& lut, const geometry::CameraModel& camera, VisualSonarScan& out) const;
  template <class Lut>
  void walkDirect(const ImageView& img, const Lut& lut, const geometry::CameraModel& camera,
                  VisualSonarScan& out) const;
  void checkImage(const ImageView& img, const geometry::CameraModel& cam) const;
  VisualSonarConfig cfg_;
  std::array<std::uint8_t, 256> kind_{};  // 0 obstacle, 1 field, 2 line
  // The cache of buildRays (see scan()): camera model, image stride and format.
  mutable std::array<double, 29> key_{};
  mutable bool haveKey_ = false, cached_ = false, anyGround_ = false;
  mutable int rebuilds_ = 0, builds_ = 0;
  mutable std::vector<RayPath> paths_;
  mutable std::vector<RayPixel> pixels_;
  // Per cached pixel: 0 ground point not computed yet, 1 valid, 2 the pixel's ray misses the ground;
  // the ground point (x, y, distance).
  mutable std::vector<std::uint8_t> groundState_;
  mutable std::vector<Eigen::Vector3d> ground_;
};

// The camera model for a frame from the joint angles (NaoMo kinematics): the torso's orientation from
// the support foot (flat on the ground; B-Human 2009's way, usable while standing on one leg) or both.
geometry::CameraModel cameraFromKinematics(const naomo::Kinematics& kin, const std::array<float, 26>& joints,
                                           const geometry::Intrinsics& intrinsics, int cameraId, bool supportLeft);

struct ObstacleMemoryConfig {
  double decayTime_s = 3.0;     // confidence halves every decayTime_s * ln 2
  double minConfidence = 0.3;   // points below are forgotten
  double mergeDistance = 0.08;  // a new point this close to a remembered one reinforces it
  double clearMargin = 0.10;    // free ground must reach this far beyond a point to clear it
  double clearFactor = 0.3;     // confidence multiplier for a point seen through
  int capacity = 256;           // remembered points (the weakest is replaced when full)
};

// The polar obstacle map kept over time.
class ObstacleMemory {
 public:
  struct Point {
    Eigen::Vector2d position;  // robot frame
    double confidence;
  };
  explicit ObstacleMemory(ObstacleMemoryConfig config = {});
  // The robot moved by odometry (dx, dy, dtheta: the new robot frame's pose in the old one) and dt_s
  // passed. Throws std::invalid_argument for non-finite input or negative dt.
  void predict(const Eigen::Vector3d& odometryDelta, double dt_s);
  // Adds the scan's obstacles and clears points its free rays saw through.
  void update(const VisualSonarScan& scan, double rayHalfWidth_rad);
  // Fills map with `bins` bins of binWidth from minAngle: each the nearest remembered point's distance
  // in that bin, ObstacleMap::kFree when none. Throws std::invalid_argument for bins < 1 or width <= 0.
  void fill(ObstacleMap& map, int bins, double minAngle_rad, double binWidth_rad) const;
  const std::vector<Point>& points() const { return points_; }
  void clear() { points_.clear(); }

 private:
  ObstacleMemoryConfig cfg_;
  std::vector<Point> points_;
};

}  // namespace naovi::detect
