// The kinematic simulation backend: lag, speed limits, joint limits, sensors, determinism.
#include <gtest/gtest.h>

#include <cmath>

#include "naomo/dcm/kinematic_sim.h"

using namespace naomo;
using namespace naomo::dcm;

TEST(DcmKinematicSim, StepsItsOwnClockWithoutRealTime) {
  KinematicSim sim;
  EXPECT_EQ(sim.getTime(), 0);
  EXPECT_EQ(sim.getTime(20), 20000);
  SensorFrame s;
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(sim.cycle(s, 0), CycleStatus::Ok);
  EXPECT_EQ(s.timestamp_us, 12000000);  // 1000 cycles of 12 ms, instantly
  EXPECT_EQ(s.cycle, 1000u);
}

TEST(DcmKinematicSim, AJointFollowsAsAFirstOrderLagBelowTheSpeedLimit) {
  KinematicSimOptions o;
  o.initialStiffness = 1.0f;
  KinematicSim sim(o);
  // A small step (0.01 rad) stays below the speed limit: pure first-order lag.
  JointVector q{};
  q[index(Joint::HeadYaw)] = 0.01f;
  sim.setPositions(q, sim.getTime(0), UpdateMode::ClearAll);  // at once
  SensorFrame s;
  sim.cycle(s, 0);
  const double expected = 0.01 * (1 - std::exp(-0.012 / 0.02));
  EXPECT_NEAR(s.position[index(Joint::HeadYaw)], expected, 1e-6);
  for (int i = 0; i < 20; ++i) sim.cycle(s, 0);
  EXPECT_NEAR(s.position[index(Joint::HeadYaw)], 0.01, 1e-5);
}

TEST(DcmKinematicSim, LargeStepsAreSpeedLimitedAndJointLimitsHold) {
  KinematicSimOptions o;
  o.initialStiffness = 1.0f;
  KinematicSim sim(o);
  JointVector q{};
  q[index(Joint::LKneePitch)] = 2.0f;
  q[index(Joint::HeadPitch)] = 3.0f;  // beyond its 0.5149 rad limit
  sim.setPositions(q, sim.getTime(0), UpdateMode::ClearAll);
  SensorFrame s, prev;
  sim.cycle(prev, 0);
  const float vmax = KinematicSim::maxSpeed()[index(Joint::LKneePitch)];
  EXPECT_NEAR(prev.position[index(Joint::LKneePitch)], vmax * 0.012f, 1e-5);
  for (int i = 0; i < 200; ++i) {
    sim.cycle(s, 0);
    const float step = s.position[index(Joint::LKneePitch)] - prev.position[index(Joint::LKneePitch)];
    EXPECT_LE(step, vmax * 0.012f + 1e-5f);
    prev = s;
  }
  EXPECT_NEAR(s.position[index(Joint::LKneePitch)], 2.0f, 1e-4);
  EXPECT_FLOAT_EQ(s.position[index(Joint::HeadPitch)], KinematicSim::maxPosition()[index(Joint::HeadPitch)]);
  EXPECT_GT(s.position[index(Joint::LKneePitch)], 0);
}

TEST(DcmKinematicSim, InterpolatedCommandsAreFollowedOverTime) {
  KinematicSimOptions o;
  o.initialStiffness = 1.0f;
  o.lagTau_s = 0.001f;  // almost no lag: the joint tracks the interpolated target
  KinematicSim sim(o);
  const TimedCommand c[] = {{120000, 0.6f}};  // reach 0.6 rad in 120 ms: 5 rad/s, below 8.27
  sim.setCommands(Joint::HeadYaw, Actuator::Position, UpdateMode::ClearAll, c, 1);
  SensorFrame s;
  for (int i = 0; i < 5; ++i) sim.cycle(s, 0);  // t = 60 ms: halfway
  EXPECT_NEAR(s.position[index(Joint::HeadYaw)], 0.3f, 1e-3);
  for (int i = 0; i < 5; ++i) sim.cycle(s, 0);
  EXPECT_NEAR(s.position[index(Joint::HeadYaw)], 0.6f, 1e-3);
}

TEST(DcmKinematicSim, WithoutStiffnessJointsHoldAndRHipYawPitchFollowsTheLeft) {
  KinematicSim sim;  // stiffness 0
  JointVector q{};
  q[index(Joint::HeadYaw)] = 1.0f;
  sim.setPositions(q, sim.getTime(0));
  SensorFrame s;
  for (int i = 0; i < 10; ++i) sim.cycle(s, 0);
  EXPECT_FLOAT_EQ(s.position[index(Joint::HeadYaw)], 0.0f);
  JointVector k;
  k.fill(1.0f);
  sim.setStiffness(k, sim.getTime(0));
  q[index(Joint::LHipYawPitch)] = -0.3f;
  q[index(Joint::RHipYawPitch)] = 0.5f;  // ignored: one motor
  sim.setPositions(q, sim.getTime(0));
  for (int i = 0; i < 100; ++i) sim.cycle(s, 0);
  EXPECT_NEAR(s.position[index(Joint::HeadYaw)], 1.0f, 1e-4);
  EXPECT_NEAR(s.position[index(Joint::LHipYawPitch)], -0.3f, 1e-4);
  EXPECT_FLOAT_EQ(s.position[index(Joint::RHipYawPitch)], s.position[index(Joint::LHipYawPitch)]);
}

TEST(DcmKinematicSim, SensorsFollowFromTheState) {
  KinematicSim sim;
  SensorFrame s;
  sim.cycle(s, 0);
  EXPECT_NEAR(s.accelerometer[2], 9.80665f, 1e-4);
  EXPECT_NEAR(s.accelerometer[0], 0.0f, 1e-6);
  float total = 0;
  for (float f : s.fsr) total += f;
  EXPECT_NEAR(total, 5.3f, 1e-4);
  sim.setTorsoAngles(0.0f, 0.5f);  // leaning forward
  sim.cycle(s, 0);
  EXPECT_NEAR(s.accelerometer[0], -9.80665 * std::sin(0.5), 1e-4);
  EXPECT_NEAR(s.gyroscope[1], 0.5 / 0.012, 1e-2);
  sim.cycle(s, 0);
  EXPECT_NEAR(s.gyroscope[1], 0.0f, 1e-6);
  EXPECT_FLOAT_EQ(s.angles[1], 0.5f);
  sim.setTouch(bit(Touch::LFootLeft) | bit(Touch::ChestButton));
  sim.setSonar(0.4f, 1.2f);
  const float before = s.batteryCharge;
  sim.cycle(s, 0);
  EXPECT_EQ(s.touch, 0x11u);
  EXPECT_FLOAT_EQ(s.sonarLeft, 0.4f);
  EXPECT_LT(s.batteryCharge, before);
  EXPECT_LT(s.batteryCurrent, 0.0f);
}

TEST(DcmKinematicSim, TwoRunsAreIdentical) {
  auto run = [] {
    KinematicSimOptions o;
    o.initialStiffness = 1.0f;
    KinematicSim sim(o);
    std::vector<float> trace;
    SensorFrame s;
    for (int i = 0; i < 100; ++i) {
      JointVector q{};
      for (std::size_t j = 0; j < kJointCount; ++j) q[j] = 0.5f * std::sin(0.1f * static_cast<float>(i + j));
      sim.setPositions(q, sim.getTime(20));
      sim.cycle(s, 0);
      trace.insert(trace.end(), s.position.begin(), s.position.end());
    }
    return trace;
  };
  EXPECT_EQ(run(), run());
}

TEST(DcmBackend, CommandErrorsNameTheActuator) {
  KinematicSim sim;
  std::vector<TimedCommand> c(513);
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = {static_cast<std::int64_t>(i + 1) * 1000, 0.1f};
  try {
    sim.setCommands(Joint::RAnkleRoll, Actuator::Stiffness, UpdateMode::Merge, c.data(), c.size());
    FAIL();
  } catch (const CommandError& e) {
    EXPECT_NE(std::string(e.what()).find("RAnkleRoll/Hardness/Actuator"), std::string::npos) << e.what();
  }
  sim.setCommands(Joint::RAnkleRoll, Actuator::Stiffness, UpdateMode::Merge, c.data(), 512);
  EXPECT_EQ(sim.pending(Joint::RAnkleRoll, Actuator::Stiffness), 512u);
}
