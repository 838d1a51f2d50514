// Rendered samples for the robot view classifier (detect/robots.h): one posed box robot
// (render/robot_views.h) per frame, 1 to 3 m in front of an observer somewhere on the field, with a
// random facing and team, the frame classified with classBoxLut() and run through the robot
// detector. The candidate nearest the painted robot's foot (same team, within 0.4 m on the ground) is
// the frame's sample. What `naovi train-views` trains on and the robot tests check against; the
// marker layout is this project's own (robot_views.h), so a model from these samples says nothing
// about real robots' shells.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "naovi/detect/robots.h"

namespace naovi::render {

struct RobotViewSample {
  detect::RobotFeatures features;
  detect::RobotPercept::View view = detect::RobotPercept::View::Unknown;  // from the view angle
  double distance = 0;                                                    // metres, observer to robot
  double footError = 0;  // detected foot point to the truth, over the distance
};

struct RobotViewSampleCounts {
  int frames = 0;
  int visible = 0;   // frames whose robot shows at least 30 marker pixels
  int detected = 0;  // of those, frames with a matching candidate (= samples)
};

// The view label of a view angle (render::viewAngle): front below 30 degrees, back above 150,
// lateral between 60 and 120, Unknown in between (not used for training or rates).
detect::RobotPercept::View viewOfAngle(double angle);

// Samples of `frames` frames from the seed (the same seed gives the same samples). progress, when
// given, is called after each frame with the number done.
std::vector<RobotViewSample> renderRobotViewSamples(std::uint32_t seed, int frames,
                                                    RobotViewSampleCounts* counts = nullptr,
                                                    const std::function<void(int)>& progress = {});

}  // namespace naovi::render
