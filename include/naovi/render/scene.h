// Synthetic scenes of the 2009 Standard Platform League field, rendered as YUV422 frames with exact
// ground truth. Robot-side code (no OpenCV), so tests under qemu use it too.
//
// Frames: the field frame has its origin at the centre spot, x towards the yellow goal (by default), y
// left, z up. The observing robot stands at `observer` (x, y, heading) in the field frame; the camera
// pose is given camera-to-robot (naovi::geometry::CameraModel). Truth positions are given in both the
// field frame and the observer's robot frame.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace naovi::render {

// Colour classes of the 2009 field, in the order of the project's LUTs (0 = no class).
enum Class : std::uint8_t { None = 0, Green = 1, White = 2, Orange = 3, Yellow = 4, Blue = 5, Red = 6, RobotBlue = 7 };
constexpr int kClassCount = 8;
const char* className(int cls);  // "none", "green", ... "robotblue"; "?" outside [0, kClassCount)

// Field dimensions in metres (defaults: B-Human's 2009 field.cfg).
struct FieldDims {
  double halfLength = 3.0;        // xPosOpponentGroundline
  double halfWidth = 2.0;         // yPosLeftSideline
  double carpetHalfLength = 3.7;  // xPosOpponentFieldBorder
  double carpetHalfWidth = 2.7;   // yPosLeftFieldBorder
  double penaltyAreaX = 2.4;      // xPosOpponentPenaltyArea
  double penaltyAreaHalfWidth = 1.5;
  double goalPostX = 3.05;     // xPosOpponentGoalpost
  double goalHalfWidth = 0.7;  // yPosLeftGoal
  double throwInX = 1.2;       // xPosThrowInPointOpponentHalf
  double lineWidth = 0.05;
  double goalPostRadius = 0.05;
  double centreCircleRadius = 0.6;
  double goalHeight = 0.8;
  double ballRadius = 0.043;

  // Reads the [dimensions] section of a B-Human field.cfg (values in mm, a value may be another key,
  // optionally negated). Throws std::runtime_error naming the file, line and key on a bad or missing value.
  static FieldDims fromBHumanConfig(const std::string& path);
};

struct LineSegment {
  Eigen::Vector2d a, b;  // field frame, centre line of the painted line
};
// The painted lines as straight segments (field border, centre line, penalty areas, throw-in marks);
// the centre circle is separate (FieldDims::centreCircleRadius).
std::vector<LineSegment> fieldLineSegments(const FieldDims& f);

struct RobotSpec {
  Eigen::Vector2d position{0, 0};  // field frame, metres
  Class team = Red;                // Red or RobotBlue: the colour of its waist band
};

struct Lighting {
  double gain = 1.0;      // multiplies Y
  double offset = 0;      // added to Y
  double du = 0, dv = 0;  // added to U and V (a colour cast)
};

struct Effects {
  double noiseSigma = 0;   // Gaussian noise on Y, U and V (standard deviation in code values)
  int blurPasses = 0;      // passes of a [1 2 1]/4 separable blur on the Y and chroma planes
  std::uint32_t seed = 1;  // noise seed (the rendering is deterministic for a given seed)
};

struct Scene {
  FieldDims field;
  Eigen::Vector3d observer{0, 0, 0};  // the observing robot's (x, y, heading) in the field frame
  bool hasBall = true;
  Eigen::Vector2d ball{1.0, 0.0};  // field frame
  std::vector<RobotSpec> robots;
  bool yellowAtPositiveX = true;  // which goal is yellow (the other is blue)
  bool showGoals = true;
  bool showCarpet = true;  // false: no field at all (the "no green" bad-input case)
  Lighting lighting;
  Effects effects;
};

}  // namespace naovi::render
