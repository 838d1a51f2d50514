// The MuJoCo backend on the project's Nao model: loading, standing, servos, sensors, determinism,
// lying detection, pushes and bad input. Expected values come from physics and the published figures
// (mass of the URDF, g, joint speeds), never from what the simulation printed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>

#include "naomo/kinematics/kinematics.h"
#include "naomo/model/robot_model.h"
#include "naomo/sim/mujoco_backend.h"

namespace {

using naomo::Joint;
using naomo::JointVector;
using naomo::dcm::SensorFrame;
using naomo::sim::MuJoCoBackend;
using naomo::sim::MuJoCoOptions;
using naomo::sim::StartPose;

constexpr double kG = 9.80665;

MuJoCoOptions options(std::int64_t period_us = 20000) {
  MuJoCoOptions o;
  o.modelFile = std::string(NAOMO_MJCF_DIR) + "/naoV40.xml";
  o.period_us = period_us;
  return o;
}

float fsrSum(const SensorFrame& s, std::size_t from = 0, std::size_t n = 8) {
  float sum = 0;
  for (std::size_t k = from; k < from + n; ++k) sum += s.fsr[k];
  return sum;
}

TEST(MuJoCoBackend, ModelLoadsWithTheUrdfMass) {
  MuJoCoBackend sim(options());
  const naomo::RobotModel urdf = naomo::RobotModel::load(naomo::NaoVersion::V40, NAOMO_MODEL_DIR);
  EXPECT_NEAR(sim.totalMass(), urdf.totalMass(), 1e-6);
  EXPECT_NE(sim.describe().find("MuJoCo"), std::string::npos);
  EXPECT_DOUBLE_EQ(sim.physicsStep_s(), 0.001);
  // The model's joint ranges are the URDF's.
  for (std::size_t i = 0; i < naomo::kJointCount; ++i) {
    const auto& j = urdf.joint(naomo::kJointNames[i]);
    EXPECT_NEAR(sim.minPosition()[i], j.lower, 1e-6) << naomo::kJointNames[i];
    EXPECT_NEAR(sim.maxPosition()[i], j.upper, 1e-6) << naomo::kJointNames[i];
  }
}

TEST(MuJoCoBackend, TheV50ModelLoadsAndStands) {
  MuJoCoOptions o = options();
  o.modelFile = std::string(NAOMO_MJCF_DIR) + "/naoV50.xml";
  MuJoCoBackend sim(o);
  const naomo::RobotModel urdf = naomo::RobotModel::load(naomo::NaoVersion::V50, NAOMO_MODEL_DIR);
  EXPECT_NEAR(sim.totalMass(), urdf.totalMass(), 1e-6);
  SensorFrame s;
  for (int c = 0; c < 50; ++c) sim.cycle(s, 0);
  EXPECT_NEAR(fsrSum(s), sim.totalMass(), 0.03 * sim.totalMass());
  EXPECT_LT(std::fabs(sim.truth().pitch), 0.05);
}

TEST(MuJoCoBackend, CentreOfMassMatchesTheUrdfKinematics) {
  // The MJCF's bodies, joints and masses against naomo::Kinematics on the URDF, at random angles.
  MuJoCoOptions o = options();
  o.settle_s = 0;  // look right after the reset, before any physics step
  MuJoCoBackend sim(o);
  const naomo::Kinematics kin(naomo::RobotModel::load(naomo::NaoVersion::V40, NAOMO_MODEL_DIR));
  std::mt19937 rng(8);
  for (int trial = 0; trial < 20; ++trial) {
    JointVector q{};
    for (std::size_t i = 0; i < naomo::kJointCount; ++i)
      q[i] = std::uniform_real_distribution<float>(sim.minPosition()[i], sim.maxPosition()[i])(rng);
    q[naomo::index(Joint::RHipYawPitch)] = q[naomo::index(Joint::LHipYawPitch)];
    sim.reset(trial % 2 ? StartPose::LyingBack : StartPose::Standing, q, 0.0f);
    const auto t = sim.truth();
    const Eigen::Vector3d inTorso = t.torsoRot.transpose() * (t.com - t.torsoPos);
    EXPECT_LT((inTorso - kin.com(q)).norm(), 1e-6) << "trial " << trial;
  }
}

TEST(MuJoCoBackend, StandsStillForFiveSecondsInTheStandPose) {
  MuJoCoBackend sim(options());
  SensorFrame s;
  sim.cycle(s, 0);
  const auto start = sim.truth();
  const JointVector q = MuJoCoBackend::standPose();
  for (int c = 0; c < 250; ++c) {
    sim.setPositions(q, sim.getTime(20));
    ASSERT_EQ(sim.cycle(s, 0), naomo::dcm::CycleStatus::Ok) << sim.lastError();
  }
  const auto end = sim.truth();
  EXPECT_NEAR(end.time_s, 5.02, 1e-9);
  EXPECT_LT(std::fabs(end.roll), 0.05);
  EXPECT_LT(std::fabs(end.pitch), 0.05);
  EXPECT_LT((end.com - start.com).norm(), 0.01) << "the robot moved while standing";
  EXPECT_TRUE(end.leftFootContact && end.rightFootContact);
  EXPECT_FALSE(end.otherContact);
  EXPECT_GT(end.com.z(), 0.2);
}

TEST(MuJoCoBackend, SensorsArePlausibleWhenStanding) {
  MuJoCoBackend sim(options());
  SensorFrame s;
  for (int c = 0; c < 50; ++c) sim.cycle(s, 0);
  const double a = std::sqrt(s.accelerometer[0] * s.accelerometer[0] + s.accelerometer[1] * s.accelerometer[1] +
                             s.accelerometer[2] * s.accelerometer[2]);
  EXPECT_NEAR(a, kG, 0.1);
  EXPECT_GT(s.accelerometer[2], 9.6);  // upright: gravity's reaction along the torso's z
  for (float g : s.gyroscope) EXPECT_LT(std::fabs(g), 0.02f);
  // The feet carry the whole robot, about equally.
  EXPECT_NEAR(fsrSum(s), sim.totalMass(), 0.03 * sim.totalMass());
  EXPECT_NEAR(fsrSum(s, 0, 4), fsrSum(s, 4, 4), 0.15 * sim.totalMass());
  for (float f : s.fsr) EXPECT_GE(f, 0.0f);
  // Encoders read the stand pose (the servos sag a little under load).
  const JointVector q = MuJoCoBackend::standPose();
  for (std::size_t i = 0; i < naomo::kJointCount; ++i) EXPECT_NEAR(s.position[i], q[i], 0.05) << naomo::kJointNames[i];
  EXPECT_FLOAT_EQ(s.position[naomo::index(Joint::RHipYawPitch)], s.position[naomo::index(Joint::LHipYawPitch)]);
  EXPECT_EQ(s.timestamp_us, 50 * 20000);
  EXPECT_FLOAT_EQ(s.sonarLeft, 2.55f);  // nothing in front
}

TEST(MuJoCoBackend, ServosTrackWithinTheMotorSpeed) {
  MuJoCoBackend sim(options());
  SensorFrame s;
  sim.cycle(s, 0);
  // A step of the head: it must move no faster than the published no-load speed (8.27 rad/s) and
  // arrive within 0.3 s.
  JointVector q = MuJoCoBackend::standPose();
  q[naomo::index(Joint::HeadYaw)] = 1.0f;
  sim.setPositions(q, sim.getTime(0));
  float prev = s.position[0], maxSpeed = 0;
  for (int c = 0; c < 15; ++c) {
    sim.cycle(s, 0);
    maxSpeed = std::max(maxSpeed, std::fabs(s.position[0] - prev) / 0.02f);
    prev = s.position[0];
  }
  EXPECT_NEAR(s.position[0], 1.0f, 0.01f);
  EXPECT_LE(maxSpeed, 8.27f * 1.02f);
  EXPECT_GT(maxSpeed, 2.0f);
  // A ramp of the left shoulder, 1 rad in 1 s, streamed every cycle: followed within the servo lag.
  const std::size_t sp = naomo::index(Joint::LShoulderPitch);
  float worst = 0;
  for (int c = 1; c <= 50; ++c) {
    q[sp] = 1.4f - 0.02f * static_cast<float>(c);
    sim.setPositions(q, sim.getTime(20));
    sim.cycle(s, 0);
    if (c > 5) worst = std::max(worst, std::fabs(s.position[sp] - (q[sp] + 0.02f)));
  }
  EXPECT_LT(worst, 0.05f);
}

TEST(MuJoCoBackend, StiffnessZeroLetsTheRobotCollapse) {
  MuJoCoBackend sim(options());
  SensorFrame s;
  sim.cycle(s, 0);
  JointVector off{};
  sim.setStiffness(off, sim.getTime(20));
  for (int c = 0; c < 100; ++c) sim.cycle(s, 0);
  EXPECT_LT(sim.truth().com.z(), 0.15) << "without stiffness the legs must not carry the robot";
  for (float st : s.stiffness) EXPECT_EQ(st, 0.0f);
}

TEST(MuJoCoBackend, TwoRunsAreBitIdentical) {
  auto run = [](std::vector<SensorFrame>& frames) {
    MuJoCoBackend sim(options());
    SensorFrame s;
    JointVector q = MuJoCoBackend::standPose();
    for (int c = 0; c < 100; ++c) {
      q[naomo::index(Joint::HeadYaw)] = 0.8f * std::sin(0.1f * static_cast<float>(c));
      q[naomo::index(Joint::LShoulderPitch)] = 1.0f + 0.5f * std::cos(0.13f * static_cast<float>(c));
      sim.setPositions(q, sim.getTime(20));
      if (c == 40) sim.push(Eigen::Vector3d(3, 2, 0), 0.1);
      sim.cycle(s, 0);
      frames.push_back(s);
    }
  };
  std::vector<SensorFrame> a, b;
  run(a);
  run(b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(std::memcmp(a[i].position.data(), b[i].position.data(), sizeof(float) * naomo::kJointCount), 0) << i;
    EXPECT_EQ(std::memcmp(a[i].accelerometer.data(), b[i].accelerometer.data(), sizeof(float) * 3), 0) << i;
    EXPECT_EQ(std::memcmp(a[i].gyroscope.data(), b[i].gyroscope.data(), sizeof(float) * 3), 0) << i;
    EXPECT_EQ(std::memcmp(a[i].fsr.data(), b[i].fsr.data(), sizeof(float) * 8), 0) << i;
    EXPECT_EQ(std::memcmp(a[i].angles.data(), b[i].angles.data(), sizeof(float) * 3), 0) << i;
  }
}

TEST(MuJoCoBackend, LyingFrontAndBackAreSeenByTheImu) {
  MuJoCoBackend sim(options());
  SensorFrame s;
  sim.reset(StartPose::LyingFront, MuJoCoBackend::lyingPose(), 0.5f);
  for (int c = 0; c < 25; ++c) sim.cycle(s, 0);
  EXPECT_GT(s.angles[1], 1.2f);          // pitched forward
  EXPECT_LT(s.accelerometer[0], -8.0f);  // gravity's reaction along the torso's -x
  EXPECT_LT(fsrSum(s), 0.5f);            // the feet carry nothing
  EXPECT_TRUE(sim.truth().otherContact);
  sim.reset(StartPose::LyingBack, MuJoCoBackend::lyingPose(), 0.5f);
  for (int c = 0; c < 25; ++c) sim.cycle(s, 0);
  EXPECT_LT(s.angles[1], -1.2f);
  EXPECT_GT(s.accelerometer[0], 8.0f);
  EXPECT_LT(fsrSum(s), 0.5f);
}

TEST(MuJoCoBackend, PushesActOnTheTorso) {
  SensorFrame s;
  {
    MuJoCoBackend sim(options());
    sim.cycle(s, 0);
    sim.push(Eigen::Vector3d(-40, 0, 0), 0.2);  // 8 N s backwards: far beyond what the feet resist
    for (int c = 0; c < 75; ++c) sim.cycle(s, 0);
    EXPECT_LT(sim.truth().pitch, -0.6) << "the robot should fall backwards";
  }
  {
    MuJoCoBackend sim(options());
    sim.cycle(s, 0);
    sim.push(Eigen::Vector3d(-4, 0, 0), 0.1);  // 0.4 N s: a nudge
    for (int c = 0; c < 75; ++c) sim.cycle(s, 0);
    EXPECT_LT(std::fabs(sim.truth().pitch), 0.1);
  }
}

TEST(MuJoCoBackend, LiftingAFootWithoutShiftingTheWeightTipsTheRobot) {
  // Physics, not kinematics: with the CoM between the feet, the right sole alone cannot carry the
  // robot (the CoM lies 12 mm beyond its inner edge), so it tips onto the lifted left foot.
  MuJoCoBackend sim(options());
  SensorFrame s;
  sim.cycle(s, 0);
  JointVector q = MuJoCoBackend::standPose();
  q[naomo::index(Joint::LHipPitch)] -= 0.3f;
  q[naomo::index(Joint::LKneePitch)] += 0.6f;
  q[naomo::index(Joint::LAnklePitch)] -= 0.3f;
  sim.setPositions(q, sim.getTime(200));
  bool lifted = false, landedAgain = false;
  for (int c = 0; c < 75; ++c) {
    sim.cycle(s, 0);
    const auto t = sim.truth();
    if (c < 15 && !t.leftFootContact) lifted = true;
    if (lifted && c >= 25 && t.leftFootContact) landedAgain = true;
  }
  EXPECT_TRUE(lifted);
  EXPECT_TRUE(landedAgain) << "the robot balanced on one foot with its CoM outside the sole";
  EXPECT_LT(sim.truth().roll, -0.1);  // tipped towards the left (negative roll: the left side down)
}

TEST(MuJoCoBackend, OtherCyclePeriodsAndCommandLimits) {
  for (std::int64_t p : {10000, 12000}) {
    MuJoCoBackend sim(options(p));
    SensorFrame s;
    sim.cycle(s, 0);
    sim.cycle(s, 0);
    EXPECT_EQ(s.timestamp_us, 2 * p);
    EXPECT_EQ(sim.getTime(5), 2 * p + 5000);
  }
  MuJoCoBackend sim(options());
  SensorFrame s;
  EXPECT_EQ(sim.maxCommandLimitViolation(), 0.0);
  JointVector q = MuJoCoBackend::standPose();
  q[naomo::index(Joint::LKneePitch)] = 2.5f;  // 0.387 rad beyond the knee's range
  sim.setPositions(q, sim.getTime(20));
  for (int c = 0; c < 10; ++c) sim.cycle(s, 0);
  EXPECT_NEAR(sim.maxCommandLimitViolation(), 2.5 - 121.04 * M_PI / 180, 1e-4);  // published knee range
  EXPECT_EQ(sim.maxCommandLimitViolationJoint(), static_cast<int>(naomo::index(Joint::LKneePitch)));
  EXPECT_LE(s.position[naomo::index(Joint::LKneePitch)], 2.112528f + 0.02f);  // the servo stops at the range
}

TEST(MuJoCoBackend, TheMotorsHoldTheirPeakTorqueOnlyBriefly) {
  // Lying on the back, the left arm is pressed into the floor (ShoulderPitch commanded 0.55 rad past
  // the arm along the body): the servo asks for far more than the motor can give. From cold the
  // limit is the peak, the published stall torque x reduction (15.1 mN m x 150.27 = 2.27 N m); the
  // thermal budget (1.5 s at the peak) then runs out and the limit falls to the rated torque, the
  // URDF effort (1.33 N m); resting refills it.
  MuJoCoBackend sim(options());
  JointVector q = MuJoCoBackend::lyingPose();
  sim.reset(StartPose::LyingBack, q, 1.0f);
  const std::size_t sp = naomo::index(Joint::LShoulderPitch);
  EXPECT_NEAR(sim.torqueLimit(Joint::LShoulderPitch), 2.27, 0.01);
  q[sp] = 2.05f;
  sim.setPositions(q, sim.getTime(0));
  SensorFrame s;
  float peakCurrent = 0;  // the current proxy: 1 at the rated torque
  for (int c = 0; c < 25; ++c) {
    sim.cycle(s, 0);
    peakCurrent = std::max(peakCurrent, s.current[sp]);
  }
  EXPECT_GT(peakCurrent, 1.6f);                   // 2.27 / 1.33 = 1.71 at the peak
  for (int c = 0; c < 200; ++c) sim.cycle(s, 0);  // 4 s more pressing
  EXPECT_NEAR(sim.torqueLimit(Joint::LShoulderPitch), 1.33, 0.03);
  EXPECT_LT(s.current[sp], 1.05f);
  EXPECT_GT(s.current[sp], 0.9f);  // still pressing, at the rated torque
  q[sp] = 1.5f;                    // rest: the budget refills at 1 per second (2.9 of it)
  sim.setPositions(q, sim.getTime(0));
  for (int c = 0; c < 200; ++c) sim.cycle(s, 0);
  EXPECT_NEAR(sim.torqueLimit(Joint::LShoulderPitch), 2.27, 0.01);
  // Without a budget the limit is always the rated torque.
  MuJoCoOptions o = options();
  o.peakBudget_s = 0;
  MuJoCoBackend rated(o);
  EXPECT_NEAR(rated.torqueLimit(Joint::LShoulderPitch), 1.33, 0.01);
  EXPECT_NEAR(rated.torqueLimit(Joint::LKneePitch), 3.02, 0.01);
  o.peakBudget_s = -1;
  EXPECT_THROW(MuJoCoBackend{o}, std::invalid_argument);
}

TEST(MuJoCoBackend, BadInputIsReported) {
  MuJoCoOptions o = options();
  o.modelFile = "/nonexistent/nao.xml";
  try {
    MuJoCoBackend sim(o);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/nao.xml"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MuJoCoBackend(options(20500)), std::invalid_argument);
  EXPECT_THROW(MuJoCoBackend(options(0)), std::invalid_argument);
  MuJoCoBackend sim(options());
  EXPECT_THROW(sim.push(Eigen::Vector3d(NAN, 0, 0), 0.1), std::invalid_argument);
  JointVector bad = MuJoCoBackend::standPose();
  bad[3] = NAN;  // NaN entries mean "no command"
  sim.setPositions(bad, sim.getTime(20));
  SensorFrame s;
  EXPECT_EQ(sim.cycle(s, 0), naomo::dcm::CycleStatus::Ok);
  for (float v : s.position) EXPECT_TRUE(std::isfinite(v));
}

}  // namespace
