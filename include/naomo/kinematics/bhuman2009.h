// B-Human 2009 joint data (the 2009 log in ../shared/data/bhuman2009): their 22 joint names and sign
// conventions, converted to naokit's JointVector (Aldebaran's order and signs).
// Conventions (config/Robots/Nao/jointCalibration.cfg and the data README): headTilt = -HeadPitch,
// legLeft1 = -LHipRoll, legLeft5 = -LAnkleRoll; legLeft0 and legRight0 are the shared HipYawPitch.
// Arms are not converted (their 2009 arm joints have offsets and a different zero posture): the
// returned vector has 0 for the arms and hands.
#pragma once

#include <array>
#include <string_view>

#include "naomo/joints.h"

namespace naomo {

inline constexpr std::array<std::string_view, 22> kBHuman2009JointNames = {
    "headPan",   "headTilt",  "armLeft0",  "armLeft1",  "armLeft2",  "armLeft3", "armRight0", "armRight1",
    "armRight2", "armRight3", "legLeft0",  "legLeft1",  "legLeft2",  "legLeft3", "legLeft4",  "legLeft5",
    "legRight0", "legRight1", "legRight2", "legRight3", "legRight4", "legRight5"};

JointVector fromBHuman2009(const std::array<double, 22>& bhuman);

}  // namespace naomo
