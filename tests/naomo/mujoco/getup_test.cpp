// Stand-up on the MuJoCo Nao through the MotionController: the robot starts lying (face down or face
// up), the controller must detect the fall from its IMU and foot sensors, go Falling -> Lying ->
// StandUp -> Init -> Stand on its own (safety layer on, 20 ms cycle), and then stand upright: torso
// tilt below 15 deg and the CoM within 2 cm of its standing height, for 1 s. Besides the exact start
// poses, each side is also tried from a perturbed one (turned about the vertical, rolled and pitched a
// little, and with every joint of the lying pose offset). No streamed command may leave the joint
// ranges. (Each case simulates 9 to 19 s: about 1 to 2.5 s of CPU natively.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "naomo/kinematics/kinematics.h"
#include "naomo/model/robot_model.h"
#include "naomo/motion/motion_controller.h"
#include "naomo/sim/mujoco_backend.h"

namespace {

using naomo::motion::MotionController;
using naomo::motion::MotionState;
using naomo::sim::MuJoCoBackend;
using naomo::sim::StartPose;

constexpr double kPi = 3.14159265358979323846;

const naomo::Kinematics& kin() {
  static const naomo::Kinematics k(naomo::RobotModel::load(naomo::NaoVersion::V40, NAOMO_MODEL_DIR));
  return k;
}

naomo::sim::MuJoCoOptions options() {
  naomo::sim::MuJoCoOptions o;
  o.modelFile = std::string(NAOMO_MJCF_DIR) + "/naoV40.xml";
  return o;
}

double tiltOf(const naomo::sim::SimTruth& t) { return std::acos(std::clamp(t.torsoRot(2, 2), -1.0, 1.0)); }

// The CoM height of the robot standing in the controller's stand pose (after Init), m.
double standingComHeight() {
  static const double z = [] {
    MuJoCoBackend sim(options());
    MotionController mc(kin());
    sim.reset(StartPose::Standing, mc.walk().standPose(), 1.0f);
    naomo::dcm::SensorFrame f;
    for (int c = 0; c < 100; ++c) {
      sim.cycle(f, 0);
      mc.cycle(f, sim);
    }
    EXPECT_EQ(mc.state(), MotionState::Stand);
    return sim.truth().com.z();
  }();
  return z;
}

struct Outcome {
  bool up = false;     // upright for 1 s within the time limit
  double upAt_s = -1;  // when the upright second began
  bool sawStandUp = false, sawLying = false;
  double maxViolation = 0;
  std::string last;  // the controller's last event
  double tiltDeg = 0, comError = 0;
};

// Lies in `pose` (with the orientation offsets and the joint offsets added to the lying pose), then
// runs a fresh controller until the robot has been upright for 1 s or `limit_s` has passed.
Outcome standUp(StartPose pose, double limit_s, double yaw = 0, double roll = 0, double pitch = 0,
                double jointOffset = 0) {
  const double zStand = standingComHeight();
  MuJoCoBackend sim(options());
  naomo::JointVector q = MuJoCoBackend::lyingPose();
  for (std::size_t i = 0; i < naomo::kJointCount; ++i)
    q[i] += static_cast<float>(jointOffset * std::sin(1.7 * static_cast<double>(i) + 0.3));
  sim.reset(pose, q, 0.1f, yaw, roll, pitch);
  MotionController mc(kin());  // autoStandUp is on by default
  naomo::dcm::SensorFrame f;
  Outcome o;
  double upFor = 0;
  const int cycles = static_cast<int>(std::lround(limit_s / mc.dt()));
  for (int c = 1; c <= cycles; ++c) {
    EXPECT_EQ(sim.cycle(f, 0), naomo::dcm::CycleStatus::Ok) << sim.lastError();
    mc.cycle(f, sim);
    o.sawLying = o.sawLying || mc.state() == MotionState::Lying;
    o.sawStandUp = o.sawStandUp || mc.state() == MotionState::StandUp;
    const auto t = sim.truth();
    o.tiltDeg = tiltOf(t) * 180 / kPi;
    o.comError = std::fabs(t.com.z() - zStand);
    const bool up = o.sawStandUp && mc.state() == MotionState::Stand && o.tiltDeg < 15.0 && o.comError < 0.02;
    if (up && upFor == 0) o.upAt_s = c * mc.dt();
    upFor = up ? upFor + mc.dt() : 0;
    if (upFor >= 1.0 - 1e-9) {
      o.up = true;
      break;
    }
  }
  o.maxViolation = sim.maxCommandLimitViolation();
  o.last = mc.status().lastEvent;
  return o;
}

void expectUp(const Outcome& o, const char* what) {
  EXPECT_TRUE(o.sawLying) << what << ": the controller never reported lying";
  EXPECT_TRUE(o.sawStandUp) << what << ": the controller never ran the stand-up";
  EXPECT_TRUE(o.up) << what << ": not upright for 1 s (tilt " << o.tiltDeg << " deg, CoM " << o.comError
                    << " m from the standing height; last event: " << o.last << ")";
  EXPECT_LT(o.maxViolation, 1e-6) << what << ": a command left the joint range";
}

// The exact starts: the controller's first attempt must succeed (about 8 s from lying to Stand).
TEST(MuJoCoGetUp, StandsUpFromTheFront) {
  const Outcome o = standUp(StartPose::LyingFront, 10.5);
  expectUp(o, "front");
}

TEST(MuJoCoGetUp, StandsUpFromTheBack) {
  const Outcome o = standUp(StartPose::LyingBack, 10.5);
  expectUp(o, "back");
}

// Perturbed starts: up within 19 s, which leaves room for the controller's one retry (a failed
// attempt ends in Falling, then Lying and a new stand-up).
TEST(MuJoCoGetUp, StandsUpFromAPerturbedFrontStart) {
  const Outcome o = standUp(StartPose::LyingFront, 19.0, 2.1, 0.1, -0.06, 0.1);
  expectUp(o, "front, perturbed");
}

TEST(MuJoCoGetUp, StandsUpFromAPerturbedBackStart) {
  const Outcome o = standUp(StartPose::LyingBack, 19.0, 4.4, -0.12, 0.05, 0.1);
  expectUp(o, "back, perturbed");
}

}  // namespace
