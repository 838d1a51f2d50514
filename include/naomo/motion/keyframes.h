// Key-frame motions: joint-space poses reached one after the other with smooth (cubic ease) interpolation,
// each with its duration and stiffness. The stand-up motions from lying on the front and on the back are
// defined here (src/naomo/motion/keyframes.cpp, after B-Human's published get-up motions); the last
// frame of each is the walk's stand pose family (knees bent, arms down). Every frame lies inside the
// joint limits (tested). In MuJoCo both stand up at the 20 ms cycle (docs/simulation.md).
#pragma once

#include <string>
#include <vector>

#include "naomo/joints.h"

namespace naomo::motion {

struct KeyFrame {
  double duration = 0.5;  // s, to reach q from the previous frame
  float stiffness = 1.0f;
  JointVector q{};
};

struct KeyframeMotion {
  std::string name;
  std::vector<KeyFrame> frames;
  double duration() const;
};

const KeyframeMotion& standUpFront();
const KeyframeMotion& standUpBack();

}  // namespace naomo::motion
