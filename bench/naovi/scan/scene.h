// The rendered QVGA frame that the scan benchmarks (scan_bench.cpp) and the callgrind driver
// (scan_ipp.cpp) share: V3 camera 0.5 m high, pitch 0.22 rad, looking down the field at the ball, a
// robot and the yellow goal; noise 2, one blur pass; a BitLut of boxes around the renderer's colours
// (a stand-in for a calibrated LUT: same table size, same cost per pixel).
#pragma once

#include "naovi/color/lut.h"
#include "naovi/geometry/camera_model.h"
#include "naovi/render/renderer.h"

namespace naovi::benchscene {

// The camera poses of the benchmarks: 0 the frame above (0.5 m, pitch 0.22 rad), 1 pitched down a lot
// (0.45 m, 0.5 rad: ground from 0.5 m to 2.7 m ahead), 2 nearly level (0.55 m, 0.05 rad: the horizon
// at row 102, the field boundary below it). Same field, ball and robot.
struct Pose {
  double height, pitch;
};
constexpr Pose kPoses[] = {{0.5, 0.22}, {0.45, 0.5}, {0.55, 0.05}};
constexpr int kPoseCount = 3;

struct Scene {
  geometry::CameraModel camera;
  Image image;
  render::Truth truth;
  color::BitLut lut;
  explicit Scene(int pose = 0)
      : camera(geometry::Intrinsics::naoV3(320, 240),
               geometry::cameraPose(Eigen::Vector3d(0.05, 0, kPoses[pose].height), 0.05, kPoses[pose].pitch)) {
    render::Scene s;
    s.observer = Eigen::Vector3d(0.8, 0.2, 0.0);
    s.ball = Eigen::Vector2d(1.9, 0.1);
    s.robots.push_back({Eigen::Vector2d(2.4, -0.5), render::RobotBlue});
    s.effects.noiseSigma = 2;
    s.effects.blurPasses = 1;
    render::renderScene(s, camera, image, truth);
    lut.setBox(lut.findClass("green"), 40, 160, 80, 120, 65, 105);
    lut.setBox(lut.findClass("white"), 170, 255, 110, 150, 105, 150);
    lut.setBox(lut.findClass("orange"), 60, 220, 0, 80, 170, 255);
    lut.setBox(lut.findClass("yellow"), 140, 255, 0, 60, 120, 180);
    lut.setBox(lut.findClass("blue"), 40, 130, 170, 230, 70, 115);
    lut.setBox(lut.findClass("red"), 40, 130, 90, 120, 190, 240);
    lut.setBox(lut.findClass("robotblue"), 30, 100, 160, 200, 95, 125);
  }
};

inline Scene& scene(int pose = 0) {
  static Scene s0(0), s1(1), s2(2);
  return pose == 1 ? s1 : pose == 2 ? s2 : s0;
}

}  // namespace naovi::benchscene
