#include "naomo/motion/keyframes.h"

#include <cstddef>

namespace naomo::motion {

double KeyframeMotion::duration() const {
  double d = 0;
  for (const auto& f : frames) d += f.duration;
  return d;
}

namespace {

// One key frame in degrees, in the order of the joints on each side (the right side's own signs, as
// the robot's joints read): head pitch (head yaw 0); arm ShoulderPitch, ShoulderRoll, ElbowYaw,
// ElbowRoll, WristYaw (hands closed); leg HipYawPitch, HipRoll, HipPitch, KneePitch, AnklePitch,
// AnkleRoll (HipYawPitch is one motor: both legs carry the same value).
struct Row {
  double duration;  // s, to reach this frame from the previous one
  float headPitch;
  float lArm[5], rArm[5];
  float lLeg[6], rLeg[6];
};

JointVector pose(const Row& r) {
  constexpr float kDeg = 3.14159265358979f / 180.0f;
  static constexpr Joint kLArm[5] = {Joint::LShoulderPitch, Joint::LShoulderRoll, Joint::LElbowYaw, Joint::LElbowRoll,
                                     Joint::LWristYaw};
  static constexpr Joint kRArm[5] = {Joint::RShoulderPitch, Joint::RShoulderRoll, Joint::RElbowYaw, Joint::RElbowRoll,
                                     Joint::RWristYaw};
  static constexpr Joint kLLeg[6] = {Joint::LHipYawPitch, Joint::LHipRoll,    Joint::LHipPitch,
                                     Joint::LKneePitch,   Joint::LAnklePitch, Joint::LAnkleRoll};
  static constexpr Joint kRLeg[6] = {Joint::RHipYawPitch, Joint::RHipRoll,    Joint::RHipPitch,
                                     Joint::RKneePitch,   Joint::RAnklePitch, Joint::RAnkleRoll};
  JointVector q{};
  q[index(Joint::HeadPitch)] = r.headPitch * kDeg;
  for (std::size_t k = 0; k < 5; ++k) {
    q[index(kLArm[k])] = r.lArm[k] * kDeg;
    q[index(kRArm[k])] = r.rArm[k] * kDeg;
  }
  for (std::size_t k = 0; k < 6; ++k) {
    q[index(kLLeg[k])] = r.lLeg[k] * kDeg;
    q[index(kRLeg[k])] = r.rLeg[k] * kDeg;
  }
  return q;
}

// The two stand-up motions follow the structure, and take the joint angles and timing, of B-Human's
// published get-up motions ("front" and "back" in Config/Locations/Default/getUpEngine.cfg of
// bhuman/BHumanCodeRelease), with these changes: every angle is clamped to the V4 joint ranges (with
// 0.1 deg to spare; the source relies on the motor board clipping some of them), the head looks
// straight ahead at 29 deg pitch, the hands stay closed, and the sitting frame before the critical
// rise is held for 0.6 s (0.3 s and none in the source) so that the robot comes to rest on its
// seat first: without that hold the rise in MuJoCo was marginal (it fell back in some runs).
// The source runs with balance feedback in its final frames; these run open loop. docs/simulation.md
// gives the measured results.
//
// Because the angles and timings are derived from B-Human's release (Copyright (c) B-Human, released
// under the BSD-style licence in License.md of bhuman/BHumanCodeRelease, whose conditions apply to
// them): this product includes software developed by B-Human (http://www.b-human.de).
//
// kRise, the part both motions end with: sitting upright with the hands behind the hips, the legs
// spread (HipYawPitch -56 .. -65 deg), the left foot tucked under the seat while the right hand and
// leg push, the right leg swung in, a deep squat with the feet together, then the stand pose family.
// clang-format off
constexpr Row kRise[] = {
    {0.5, 29, {119.4, 7.8, -71.1, -31.4, -90}, {119.4, -0.4, 87.5, 22.2, 90}, {-56.3, 15.8, -50, -5.19, 8.8, -12.4}, {-56.3, -19, -49.1, -5.19, 16, -4.7}},
    {0.3, 29, {119.4, -4.8, -85.3, -18.6, -90}, {119.4, -0.9, 87.4, 22.4, 90}, {-65, 41.7, -80.2, 76.5, 49.3, -7.2}, {-65, -32.5, -84, 81.8, 47.1, 1.1}},
    {0.5, 29, {115.8, -7.6, -84.6, -15.9, -90}, {119.4, -39.7, 99.4, 8.2, 90}, {-65.52, 11.7, -29.7, 120.94, -40.9, -18.9}, {-65.52, -20.3, -87.9, 48.2, 52.6, -1}},
    {0.1, 29, {115.8, -7.6, -84.6, -15.9, -90}, {119.4, -39.7, 99.4, 8.2, 90}, {-65.52, 11.7, -29.7, 120.94, -40.9, -18.9}, {-65.52, -20.3, -87.9, 48.2, 52.6, -1}},
    {0.5, 29, {99.7, 21, -84.9, -15, -90}, {107.1, -20.2, 99.1, 8.8, 90}, {-64.8, 4.1, -32.9, 120.94, -57.9, 10}, {-64.8, -15, -18.2, -5.19, 53.3, 4}},
    {0.5, 29, {89.6, 20.6, -84.9, -15, -90}, {99, -0.4, 99, 8.5, 90}, {-43.5, 12.4, -55.3, 120.94, -55.8, 9.1}, {-43.5, 13.6, -44, 95.1, -15.9, 15.1}},
    {0.5, 29, {87.4, 18.9, -85, -14.4, -90}, {81, -11, 99.1, 7.8, 90}, {-32.9, -7.4, -60, 120.94, -48.8, 7.5}, {-32.9, 8.8, -57.1, 120.94, -50.7, -8.8}},
    {0.3, 29, {82, 12.8, -84.1, -12.1, -90}, {75.4, -6.8, 99.2, 6.8, 90}, {0.2, -3.8, -53.3, 120.94, -68.05, 1.9}, {0.2, 5.8, -52.2, 120.94, -67.87, -4.8}},
    {0.5, 29, {90, 11.5, -90, -11.5, -90}, {90, -11.5, 90, 11.5, 90}, {0, 0, -45, 71.4, -35.1, 0}, {0, 0, -45, 71.4, -35.1, 0}},
};
// clang-format on

// A motion: its own rows, then kRise.
template <std::size_t N>
KeyframeMotion make(const char* name, const Row (&rows)[N]) {
  KeyframeMotion m;
  m.name = name;
  for (const Row& r : rows) m.frames.push_back(KeyFrame{r.duration, 1.0f, pose(r)});
  for (const Row& r : kRise) m.frames.push_back(KeyFrame{r.duration, 1.0f, pose(r)});
  return m;
}

// From the front: arms out sideways, the legs spread and turned out, one leg then the other swung
// forward under the body while the arms push (elbows bent, then straight), into the sitting pose
// where kRise begins.
// clang-format off
constexpr Row kFront[] = {
    {0.5, 29, {107.8, 74.4, -35.7, -80.2, -90}, {98.6, -73.7, 5.1, 73.4, 90}, {0, 0, 0, 0, 52.76, 0}, {0, 0, 0, 0, 53.3, 0}},
    {0.3, 29, {107.8, 74.4, -35.7, -80.2, -90}, {98.6, -73.7, 5.1, 73.4, 90}, {-65.52, 39.2, 27.63, -5.19, -11.4, 35.2}, {-65.52, -43.2, 27.63, -5.19, -9, -35.8}},
    {0.2, 29, {116.8, -0.4, 111, -88.4, -90}, {119.4, 17.9, -75.6, 88.4, 90}, {-65.52, 41.5, -87.9, -3.8, 11.1, 32.4}, {-65.52, -45.19, 25.9, -4.7, 17.1, -31.1}},
    {0.2, 29, {118.6, -0.4, 111.6, -88.4, -90}, {119.4, 17.9, -75.4, 88.4, 90}, {-65.52, 40.1, -87.9, -5.19, 10.9, 32.6}, {-65.52, -39.2, -87.9, 120.94, 13.6, -30.8}},
    {0.4, 29, {119.2, -0.4, 111.8, -88.4, -90}, {119.4, 17.9, -75.4, 88.4, 90}, {-65.52, 42.1, -87.9, -5.19, 11.9, 32.5}, {-65.52, -45.19, -87.9, -5.19, 14.7, -23.1}},
    {0.6, 29, {111.7, -4.2, 90.6, -2.1, -90}, {110, 2.6, -76.9, 8.6, 90}, {-29.3, -1.4, -68.1, -0.7, -22.6, 16.4}, {-29.3, -2.3, -74.4, 1.3, 0.1, -17.8}},
};
// clang-format on

// From the back: toes pointed, knees drawn up, the elbows put under the body (arms out, then in, elbow
// roll about -80 deg), the hips pushed up and the legs swung forward, then sitting upright.
// clang-format off
constexpr Row kBack[] = {
    {0.2, 29, {97.8, 13, 1.8, -2.1, -90}, {96.1, -17.7, -19.8, 11.3, 90}, {3.1, -0.4, -6.7, 13.1, 52.76, -4.2}, {3.1, -2.6, -7.8, 16.4, 53.3, 4.6}},
    {0.2, 29, {97.7, 14.9, 1.6, -2.1, -90}, {96.2, -17.1, -20.2, 11.2, 90}, {-4.8, 1.8, -31.9, 84, 41.9, 4}, {-4.8, -1.1, -36.4, 92.7, 37.5, -2.5}},
    {0.2, 29, {119.4, 70.3, 9.1, -88.4, -90}, {119.4, -69.7, -9.1, 88.4, 90}, {1, -7.9, 21.9, 96.9, -3.2, -1.1}, {1, -7, 25.4, 102.7, -12, 1.2}},
    {0.2, 29, {119.4, 8, 9, -88.4, -90}, {119.4, -12.3, -6.9, 85.3, 90}, {-0.2, -8.3, 19.1, 102.1, -5.2, 0.7}, {-0.2, -6.5, 24.4, 107.2, -15.3, 1.4}},
    {0.2, 29, {117.2, 3.7, -1.9, -70.9, -90}, {119.4, -11.4, 6.5, 77.1, 90}, {6, 2.5, 24, 7.9, 52.76, -4.7}, {6, -0.1, 25.7, 7.1, 53.3, 4.9}},
    {0.2, 29, {116.5, 9.4, -0.8, -78.9, -90}, {112.5, -11.3, -7.8, 78.4, 90}, {3, 3.5, -6.1, -5.19, 52.76, -4.3}, {3, 4, -4.8, -5.19, 53.3, 4.5}},
    {0.5, 29, {119.4, 10.3, 18.7, -79.6, -90}, {119.4, -13.4, -23.9, 81.7, 90}, {5.3, 4.6, -48.9, -5.19, 52.76, 1.6}, {5.3, 1.9, -47.6, -5.19, 53.3, 1.1}},
    {0.3, 29, {112.2, -8.6, -3.3, -15.9, -90}, {115.3, 10.7, -2.6, 15.6, 90}, {-26.7, -1.6, -87.9, -1.5, -68.05, 0.4}, {-26.7, 0.7, -87.9, -2, -67.87, -2.7}},
    {0.6, 29, {112.2, -8.6, -3.3, -15.9, -90}, {115.3, 10.7, -2.6, 15.6, 90}, {-26.7, -1.6, -87.9, -1.5, -68.05, 0.4}, {-26.7, 0.7, -87.9, -2, -67.87, -2.7}},
};
// clang-format on

}  // namespace

const KeyframeMotion& standUpFront() {
  static const KeyframeMotion m = make("standUpFront", kFront);
  return m;
}
const KeyframeMotion& standUpBack() {
  static const KeyframeMotion m = make("standUpBack", kBack);
  return m;
}

}  // namespace naomo::motion
