#include <gtest/gtest.h>

#include <cmath>

#include "naomo/model/robot_model.h"
#include "test_util.h"

using namespace naomo;

TEST(RobotModel, VersionNames) {
  EXPECT_EQ(versionFromName("V40"), NaoVersion::V40);
  EXPECT_EQ(versionFromName("v4.0"), NaoVersion::V40);
  EXPECT_EQ(versionFromName("V3.2"), NaoVersion::V32);
  EXPECT_EQ(versionFromName("6"), NaoVersion::V60);
  EXPECT_FALSE(versionFromName("V99").has_value());
  EXPECT_FALSE(versionFromName("").has_value());
  EXPECT_STREQ(toString(NaoVersion::V50), "V50");
}

TEST(RobotModel, PublishedLinkLengths) {
  // Aldebaran "H25 - Links" (V3.3 and later) and the camera page, as in NAO_FACTS.md.
  const RobotModel m = RobotModel::load(NaoVersion::V40, NAOMO_MODEL_DIR);
  EXPECT_DOUBLE_EQ(m.joint("HeadYaw").origin.translation().z(), 0.1265);
  EXPECT_TRUE(m.joint("LShoulderPitch").origin.translation().isApprox(Eigen::Vector3d(0, 0.098, 0.1)));
  EXPECT_TRUE(m.joint("LElbowYaw").origin.translation().isApprox(Eigen::Vector3d(0.105, 0.015, 0)));
  EXPECT_TRUE(m.joint("RHand").origin.translation().isApprox(Eigen::Vector3d(0.05775, 0, -0.01231)));
  EXPECT_DOUBLE_EQ(m.joint("LSole_fixedjoint").origin.translation().z(), -0.04519);
  EXPECT_DOUBLE_EQ(m.joint("LAnklePitch").origin.translation().z(), -0.1029);
  EXPECT_NEAR(m.joint("CameraBottom_fixedjoint").origin.translation().x(), 0.05071, 1e-12);
  const RobotModel v32 = RobotModel::load(NaoVersion::V32, NAOMO_MODEL_DIR);
  EXPECT_DOUBLE_EQ(v32.joint("LSole_fixedjoint").origin.translation().z(), -0.04511);
  EXPECT_TRUE(v32.joint("LElbowYaw").origin.translation().isApprox(Eigen::Vector3d(0.09, 0, 0)));
}

TEST(RobotModel, MassesArePlausible) {
  // Whole-robot masses: V3.2 4.83592 kg, V3.3 4.996 kg, V4 5.19535 kg (Aldebaran masses pages).
  EXPECT_NEAR(RobotModel::load(NaoVersion::V32, NAOMO_MODEL_DIR).totalMass(), 4.83592, 0.002);
  EXPECT_NEAR(RobotModel::load(NaoVersion::V33, NAOMO_MODEL_DIR).totalMass(), 4.996, 0.015);
  EXPECT_NEAR(RobotModel::load(NaoVersion::V40, NAOMO_MODEL_DIR).totalMass(), 5.19535, 0.002);
}

TEST(RobotModel, HeadPitchDependsOnYaw) {
  const auto z = headPitchLimits(0);
  EXPECT_NEAR(z.first, -38.5 * M_PI / 180, 1e-9);
  EXPECT_NEAR(z.second, 29.51 * M_PI / 180, 1e-9);
  const auto y = headPitchLimits(-87.49 * M_PI / 180);
  EXPECT_NEAR(y.first, -18.91 * M_PI / 180, 1e-9);
  EXPECT_NEAR(y.second, 11.46 * M_PI / 180, 1e-9);
  const auto mid = headPitchLimits(0.5 * (27.85 + 43.32) * M_PI / 180);
  EXPECT_NEAR(mid.first, 0.5 * (-38.5 - 31.4) * M_PI / 180, 1e-9);
}

TEST(RobotModel, BadFiles) {
  EXPECT_THROW(RobotModel::fromUrdfFile("/nonexistent/nao.urdf"), ModelError);
  EXPECT_THROW(RobotModel::fromUrdfString("<robot name='x'><link name='torso'/>", "broken.urdf"), ModelError);
  // A URDF without the legs: loading works, building the kinematics names the missing link.
  const std::string noLegs =
      "<robot name='x'><link name='torso'/><link name='Neck'/><link name='Head'/>"
      "<joint name='HeadYaw' type='revolute'><parent link='torso'/><child link='Neck'/><axis xyz='0 0 1'/>"
      "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint>"
      "<joint name='HeadPitch' type='revolute'><parent link='Neck'/><child link='Head'/><axis xyz='0 1 0'/>"
      "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>";
  const RobotModel m = RobotModel::fromUrdfString(noLegs, "nolegs.urdf");
  try {
    Kinematics k(m);
    FAIL() << "no error for a model without arms and legs";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("nolegs.urdf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("l_gripper"), std::string::npos) << e.what();
  }
  EXPECT_THROW(m.joint("LHipRoll"), ModelError);
}
