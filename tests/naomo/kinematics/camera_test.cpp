#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "naomo/kinematics/camera_matrix.h"
#include "test_util.h"

using namespace naomo;
using naomo_test::kinematics;

TEST(CameraMatrix, StandingZeroPose) {
  const Kinematics& kin = kinematics(NaoVersion::V40);
  JointVector q{};
  const Eigen::Isometry3d t = cameraToRobot(kin, q, ImuAngles{}, Calibration{}, CameraId::Bottom);
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(0.05071, 0, 0.33309 + 0.1265 + 0.01774), 1e-12));
  EXPECT_NEAR(std::atan2(-t.linear()(2, 0), t.linear()(0, 0)), 39.7 * M_PI / 180, 1e-9);
  const Eigen::Isometry3d top = cameraToRobot(kin, q, ImuAngles{}, Calibration{}, CameraId::Top);
  EXPECT_NEAR(top.translation().z(), 0.33309 + 0.1265 + 0.06364, 1e-12);
}

TEST(CameraMatrix, ImuPitchTurnsTheCamera) {
  const Kinematics& kin = kinematics(NaoVersion::V50);
  JointVector q{};
  q[index(Joint::HeadYaw)] = 0.4f;
  const Eigen::Isometry3d level = cameraToRobot(kin, q, ImuAngles{}, Calibration{}, CameraId::Top);
  const Eigen::Isometry3d tilted = cameraToRobot(kin, q, ImuAngles{0.05, 0.1}, Calibration{}, CameraId::Top);
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  EXPECT_TRUE(tilted.linear().isApprox(R * level.linear(), 1e-12));
  // The support sole stays on the ground (z = 0 in the robot frame).
  const Eigen::Isometry3d toRobot = torsoToRobot(kin, q, ImuAngles{0.05, 0.1}, Calibration{});
  EXPECT_NEAR((toRobot * kin.fk(Chain::LLeg, q)).translation().z(), 0, 1e-12);
}

TEST(CameraMatrix, CalibrationAndInverse) {
  const Kinematics& kin = kinematics(NaoVersion::V40);
  JointVector q{};
  q[index(Joint::HeadPitch)] = 0.2f;
  q[index(Joint::LKneePitch)] = q[index(Joint::RKneePitch)] = 0.6f;
  q[index(Joint::LHipPitch)] = q[index(Joint::RHipPitch)] = -0.3f;
  q[index(Joint::LAnklePitch)] = q[index(Joint::RAnklePitch)] = -0.3f;
  Calibration cal;
  cal.camera[1].pitch = 0.01;
  const Eigen::Isometry3d a = cameraToTorso(kin, q, Calibration{}, CameraId::Bottom);
  const Eigen::Isometry3d b = cameraToTorso(kin, q, cal, CameraId::Bottom);
  EXPECT_NEAR(Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle(), 0.01, 1e-12);
  EXPECT_TRUE(a.translation().isApprox(b.translation(), 1e-15));
  Calibration off;
  off.jointOffsets[index(Joint::HeadPitch)] = -0.2f;
  JointVector q0 = q;
  q0[index(Joint::HeadPitch)] = 0;
  EXPECT_TRUE(
      cameraToTorso(kin, q, off, CameraId::Top).isApprox(cameraToTorso(kin, q0, Calibration{}, CameraId::Top), 1e-7));
  const Eigen::Isometry3d f2c = supportFootToCamera(kin, q, cal, CameraId::Bottom, SupportFoot::Left);
  const Eigen::Isometry3d c2f = cameraToSupportFoot(kin, q, cal, CameraId::Bottom, SupportFoot::Left);
  EXPECT_TRUE((f2c * c2f).isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  // Support-foot mode: the sole is flat on the ground.
  CameraMatrixOptions o;
  o.torsoSource = TorsoSource::SupportFoot;
  q[index(Joint::LAnkleRoll)] = 0.1f;
  const Eigen::Isometry3d toRobot = torsoToRobot(kin, q, ImuAngles{}, Calibration{}, o);
  const Eigen::Isometry3d sole = toRobot * kin.fk(Chain::LLeg, q);
  EXPECT_TRUE(sole.linear().col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_NEAR(sole.translation().z(), 0, 1e-12);
}

TEST(CameraMatrix, BadInput) {
  const Kinematics& kin = kinematics(NaoVersion::V40);
  JointVector q{};
  q[index(Joint::RKneePitch)] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(cameraToRobot(kin, q, ImuAngles{}, Calibration{}, CameraId::Top), std::invalid_argument);
  JointVector ok{};
  EXPECT_THROW(cameraToRobot(kin, ok, ImuAngles{std::nan(""), 0}, Calibration{}, CameraId::Top), std::invalid_argument);
}
