// The forward kick on the MuJoCo Nao (docs/simulation.md): NaoMo's MotionController stands, kicks with
// the right foot and stands again, in the scene with the SPL ball (mjcf/naoV40_ball.xml) in front of
// that foot. It must not fall, every streamed command stays inside the joint ranges, the kick foot
// leaves the ground (one-foot phase), and the ball is moved forward by the foot.
#include <gtest/gtest.h>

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

TEST(MuJoCoKick, TheBallSceneLeavesTheRobotUnchanged) {
  // The ball is not part of the robot: same mass, the FSRs carry only the robot, the ball resting on
  // the floor is no "other contact", and it lies still at its radius (32.5 mm) above the floor.
  naomo::sim::MuJoCoOptions plain, ball;
  plain.modelFile = std::string(NAOMO_MJCF_DIR) + "/naoV40.xml";
  ball.modelFile = std::string(NAOMO_MJCF_DIR) + "/naoV40_ball.xml";
  MuJoCoBackend a(plain), b(ball);
  EXPECT_NEAR(b.totalMass(), a.totalMass(), 1e-9);
  EXPECT_FALSE(a.truth().hasBall);
  b.reset(naomo::sim::StartPose::Standing, MuJoCoBackend::standPose(), 1.0f);
  naomo::dcm::SensorFrame f;
  for (int i = 0; i < 25; ++i) ASSERT_EQ(b.cycle(f, 0), naomo::dcm::CycleStatus::Ok);
  const auto t = b.truth();
  ASSERT_TRUE(t.hasBall);
  EXPECT_NEAR(t.ballPos.z(), 0.0325, 0.002);
  EXPECT_LT(t.ballVel.norm(), 0.01);
  EXPECT_GT(t.ballPos.x(), 0.1);  // in front of the robot
  EXPECT_FALSE(t.otherContact) << b.floorContacts();
  float load = 0;
  for (float v : f.fsr) load += v;
  EXPECT_NEAR(load, b.totalMass(), 0.03 * b.totalMass());
}

TEST(MuJoCoKick, KicksTheBallForwardWithoutFalling) {
  const naomo::Kinematics kin(naomo::RobotModel::load(naomo::NaoVersion::V40, NAOMO_MODEL_DIR));
  naomo::sim::MuJoCoOptions o;
  o.modelFile = std::string(NAOMO_MJCF_DIR) + "/naoV40_ball.xml";
  MuJoCoBackend sim(o);
  MotionController mc(kin);
  sim.reset(naomo::sim::StartPose::Standing, mc.walk().standPose(), 1.0f);
  naomo::dcm::SensorFrame frame;
  bool fell = false, rightFootUp = false, sawKick = false, done = false;
  double maxTilt = 0;
  auto step = [&] {
    ASSERT_EQ(sim.cycle(frame, 0), naomo::dcm::CycleStatus::Ok) << sim.lastError();
    mc.cycle(frame, sim);
    const auto t = sim.truth();
    maxTilt = std::max({maxTilt, std::fabs(t.roll), std::fabs(t.pitch)});
    if (std::fabs(t.roll) > 0.8 || std::fabs(t.pitch) > 0.8 || t.otherContact) fell = true;
    if (mc.state() == MotionState::Kick && t.leftFootContact && !t.rightFootContact) rightFootUp = true;
  };
  for (int i = 0; i < 100; ++i) step();  // Init: 2 s into the stand pose
  ASSERT_EQ(mc.state(), MotionState::Stand);
  const auto ball0 = sim.truth();
  ASSERT_TRUE(ball0.hasBall) << "naoV40_ball.xml has no body 'ball'";
  EXPECT_TRUE(mc.kick(naomo::motion::KickFoot::Right).accepted);
  for (int i = 0; i < 300 && !done; ++i) {  // the kick takes 3.2 s; at most 6 s
    step();
    sawKick = sawKick || mc.state() == MotionState::Kick;
    done = sawKick && mc.state() == MotionState::Stand;
  }
  for (int i = 0; i < 25; ++i) step();  // 0.5 s standing after it
  const auto end = sim.truth();
  EXPECT_TRUE(done) << "the kick did not return to Stand within 6 s; state " << naomo::motion::toString(mc.state());
  EXPECT_FALSE(fell) << "max tilt " << maxTilt << " rad";
  EXPECT_LT(maxTilt, 0.3);
  EXPECT_TRUE(rightFootUp) << "the kick foot never left the ground";
  EXPECT_EQ(mc.status().falls, 0u);
  EXPECT_LT(sim.maxCommandLimitViolation(), 1e-6);
  // The ball went forward (the foot hit it): at least 20 cm in x within 0.5 s of the end of the kick,
  // and more forward than sideways.
  const Eigen::Vector3d d = end.ballPos - ball0.ballPos;
  EXPECT_GT(d.x(), 0.2) << "ball moved (" << d.x() << ", " << d.y() << ") m";
  EXPECT_GT(d.x(), 3 * std::fabs(d.y()));
  // The robot stands where it kicked (its CoM within 5 cm of the start).
  EXPECT_LT((end.com - ball0.com).head<2>().norm(), 0.05);
}

}  // namespace
