// The Nao's 26 joints in Aldebaran's order (as NAOqi's ALMotion lists the body joints of the H25,
// with LHipYawPitch and RHipYawPitch as two entries of the one motor). Every joint vector in naokit
// (blackboard keys, logs, joint streaming, kinematics) uses this order and radians.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace naomo {

enum class Joint : std::size_t {
  HeadYaw,
  HeadPitch,
  LShoulderPitch,
  LShoulderRoll,
  LElbowYaw,
  LElbowRoll,
  LWristYaw,
  LHand,
  LHipYawPitch,
  LHipRoll,
  LHipPitch,
  LKneePitch,
  LAnklePitch,
  LAnkleRoll,
  RHipYawPitch,
  RHipRoll,
  RHipPitch,
  RKneePitch,
  RAnklePitch,
  RAnkleRoll,
  RShoulderPitch,
  RShoulderRoll,
  RElbowYaw,
  RElbowRoll,
  RWristYaw,
  RHand,
};

inline constexpr std::size_t kJointCount = 26;

using JointVector = std::array<float, kJointCount>;

inline constexpr std::array<std::string_view, kJointCount> kJointNames = {
    "HeadYaw",       "HeadPitch",    "LShoulderPitch", "LShoulderRoll", "LElbowYaw",   "LElbowRoll",  "LWristYaw",
    "LHand",         "LHipYawPitch", "LHipRoll",       "LHipPitch",     "LKneePitch",  "LAnklePitch", "LAnkleRoll",
    "RHipYawPitch",  "RHipRoll",     "RHipPitch",      "RKneePitch",    "RAnklePitch", "RAnkleRoll",  "RShoulderPitch",
    "RShoulderRoll", "RElbowYaw",    "RElbowRoll",     "RWristYaw",     "RHand",
};

constexpr std::size_t index(Joint j) { return static_cast<std::size_t>(j); }
constexpr std::string_view name(Joint j) { return kJointNames[index(j)]; }
std::optional<Joint> jointFromName(std::string_view name);

}  // namespace naomo
