// The renderer: a ray per pixel centre against the ground (carpet, lines), the ball (sphere), the goal
// posts and crossbars (cylinders) and robots (a vertical cylinder with a team-coloured waist band), then
// lighting, noise and blur; and the ground truth.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "naovi/geometry/camera_model.h"
#include "naovi/image.h"
#include "naovi/render/scene.h"

namespace naovi::render {

struct ObjectTruth {
  std::string kind;  // "ball", "post", "robot"
  Class cls = None;
  Eigen::Vector3d field{0, 0, 0};  // base (post, robot) or centre (ball) in the field frame
  Eigen::Vector3d robot{0, 0, 0};  // the same in the observer's robot frame
  bool inFront = false;            // the reference point is in front of the camera
  Eigen::Vector2d image{0, 0};     // its image point (when inFront; may lie outside the image)
  Eigen::Vector2d imageTop{0, 0};  // posts and robots: image of the top centre
  double imageRadius = 0;          // ball: approximate radius in pixels (fx * r / distance)
  long visiblePixels = 0;          // pixels whose centre ray hits this object first
};

struct SegmentTruth {
  LineSegment field;
  bool visible = false;          // some part is in front of the camera
  Eigen::Vector2d imageA{0, 0};  // image endpoints of the part in front of the camera
  Eigen::Vector2d imageB{0, 0};
};

struct Truth {
  int width = 0, height = 0;
  // The horizon computed by the renderer on its own (bisection on the ray elevation at the image's two
  // edges, u = 0 and u = width), independent of CameraModel::horizon.
  geometry::Horizon::Case horizonCase = geometry::Horizon::Case::InsideImage;
  double horizonLeft = 0, horizonRight = 0;  // rows; only meaningful for InsideImage and the edges found
  // Per column: the first row whose pixel-centre ray hits the carpet (occluders ignored); -1 if none.
  std::vector<int> fieldBoundary;
  // Per column: the first row whose visible class is green; -1 if none.
  std::vector<int> firstGreen;
  std::vector<std::uint8_t> classes;  // width * height, one Class per luma sample
  std::vector<ObjectTruth> objects;
  std::vector<SegmentTruth> lines;
  double centreCircleRadius = 0;
};

// Renders scene into out (resized to the camera's image size, YUYV, pixel aspect from the intrinsics)
// and fills truth. Throws std::invalid_argument for an invalid camera model.
void renderScene(const Scene& scene, const geometry::CameraModel& camera, Image& out, Truth& truth);

// The truth as JSON (one object); classesFile is the name written for the per-pixel class map (PGM).
std::string truthToJson(const Truth& truth, const Scene& scene, const geometry::CameraModel& camera,
                        const std::string& frameFile, const std::string& classesFile);

// Plausible YUV values of each class under neutral light (what the renderer paints, before shading).
struct Yuv {
  std::uint8_t y, u, v;
};
Yuv classColour(Class c);

// File writers (throw std::runtime_error naming the file on failure): raw YUYV bytes, a binary PGM of
// the class map (one byte per luma sample), a PNG preview (RGB through the thesis's integer
// conversion; rows repeated `rowRepeat` times, e.g. 2 for the 2009 frames' tall pixels).
void writeRaw(const std::string& path, const ImageView& img);
void writePgm(const std::string& path, const std::uint8_t* data, int width, int height);
void writePng(const std::string& path, const ImageView& img, int rowRepeat = 1);
// PNG of a class map painted in the classes' display colours.
void writeClassPng(const std::string& path, const std::uint8_t* classes, int width, int height, int rowRepeat = 1);

}  // namespace naovi::render
