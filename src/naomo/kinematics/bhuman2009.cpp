#include "naomo/kinematics/bhuman2009.h"

namespace naomo {

JointVector fromBHuman2009(const std::array<double, 22>& b) {
  JointVector q{};
  auto set = [&q](Joint j, double v) { q[index(j)] = static_cast<float>(v); };
  set(Joint::HeadYaw, b[0]);
  set(Joint::HeadPitch, -b[1]);
  set(Joint::LHipYawPitch, b[10]);
  set(Joint::LHipRoll, -b[11]);
  set(Joint::LHipPitch, b[12]);
  set(Joint::LKneePitch, b[13]);
  set(Joint::LAnklePitch, b[14]);
  set(Joint::LAnkleRoll, -b[15]);
  set(Joint::RHipYawPitch, b[16]);
  set(Joint::RHipRoll, b[17]);
  set(Joint::RHipPitch, b[18]);
  set(Joint::RKneePitch, b[19]);
  set(Joint::RAnklePitch, b[20]);
  set(Joint::RAnkleRoll, b[21]);
  return q;
}

}  // namespace naomo
