// The camera matrix: the pose of a camera in the robot frame on the ground (x forward, y left, z up,
// origin on the ground between the feet), from joint angles, the torso's orientation and a per-robot
// calibration. This is the API NaoVi uses (cameraToRobot()).
//
// Camera frame: x along the optical axis, y left, z up (image u runs along -y, v along -z).
// naomo::CameraId has the same values as naovi::CameraId (Top = 0, Bottom = 1): convert with
// static_cast<naomo::CameraId>(naovi_id).
#pragma once

#include <Eigen/Geometry>
#include <array>

#include "naomo/joints.h"
#include "naomo/kinematics/kinematics.h"

namespace naomo {

enum class CameraId : unsigned char { Top = 0, Bottom = 1 };
inline Chain cameraChain(CameraId c) { return c == CameraId::Top ? Chain::CameraTop : Chain::CameraBottom; }

// Torso orientation from the inertial unit, as NAOqi's InertialSensor/AngleX and AngleY (rad):
// R_torso = RotY(pitch) * RotX(roll), no yaw.
struct ImuAngles {
  double roll = 0;   // AngleX
  double pitch = 0;  // AngleY
};

// Per-robot corrections. Camera corrections turn the camera frame: C' = C * RotZ(yaw) RotY(pitch) RotX(roll).
// Body corrections turn the torso: R' = RotY(bodyPitch) RotX(bodyRoll) R. Joint offsets are added to
// the measured angles before the kinematics.
struct CameraCorrection {
  double roll = 0, pitch = 0, yaw = 0;
};
struct Calibration {
  std::array<CameraCorrection, 2> camera{};  // indexed by CameraId
  double bodyRoll = 0, bodyPitch = 0;
  JointVector jointOffsets{};
};

enum class SupportFoot { Left, Right };
enum class TorsoSource {
  Imu,          // orientation from ImuAngles (NAOqi's AngleX/AngleY)
  SupportFoot,  // the support sole is flat on the ground (B-Human 2009's way); ImuAngles ignored
};

// Foot pressure (any unit, e.g. kg as NAOqi's FSR values): front-left, front-right, rear-left, rear-right.
struct FootPressure {
  std::array<double, 4> left{}, right{};
};
// The foot that carries more weight (ties: left). NaN entries count as 0.
SupportFoot supportFootFromFsr(const FootPressure& p);
// True for each foot whose total pressure exceeds `minTotal` (contact for the support polygon).
std::array<bool, 2> feetInContact(const FootPressure& p, double minTotal);

struct CameraMatrixOptions {
  TorsoSource torsoSource = TorsoSource::Imu;
  SupportFoot support = SupportFoot::Left;
};

// Pose of the torso in the robot frame. The robot frame's z is up, its x the torso's x projected onto
// the ground; its origin is on the ground (the support sole's plane) below the midpoint of the two soles.
// Throws std::invalid_argument for non-finite input.
Eigen::Isometry3d torsoToRobot(const Kinematics& kin, const JointVector& q, const ImuAngles& imu,
                               const Calibration& calib, const CameraMatrixOptions& options = {});

// Camera pose in the torso frame (joint offsets and the camera correction applied).
Eigen::Isometry3d cameraToTorso(const Kinematics& kin, const JointVector& q, const Calibration& calib, CameraId camera);

// Camera pose in the robot frame: torsoToRobot * cameraToTorso. The NaoVi entry point.
Eigen::Isometry3d cameraToRobot(const Kinematics& kin, const JointVector& q, const ImuAngles& imu,
                                const Calibration& calib, CameraId camera, const CameraMatrixOptions& options = {});

// The thesis' support-foot-to-camera transform (camera pose in the support sole's frame) and its
// inverse (the support sole in the camera frame).
Eigen::Isometry3d supportFootToCamera(const Kinematics& kin, const JointVector& q, const Calibration& calib,
                                      CameraId camera, SupportFoot support);
Eigen::Isometry3d cameraToSupportFoot(const Kinematics& kin, const JointVector& q, const Calibration& calib,
                                      CameraId camera, SupportFoot support);

}  // namespace naomo
