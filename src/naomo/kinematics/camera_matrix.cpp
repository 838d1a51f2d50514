#include "naomo/kinematics/camera_matrix.h"

#include <cmath>
#include <stdexcept>

namespace naomo {

namespace {

JointVector withOffsets(const JointVector& q, const Calibration& c) {
  JointVector r;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    r[i] = q[i] + c.jointOffsets[i];
    if (!std::isfinite(r[i]))
      throw std::invalid_argument("camera matrix: joint " + std::string(kJointNames[i]) + " is not a finite number");
  }
  return r;
}

Eigen::Matrix3d rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

double total(const std::array<double, 4>& a) {
  double s = 0;
  for (double v : a) s += std::isfinite(v) ? v : 0.0;
  return s;
}

}  // namespace

SupportFoot supportFootFromFsr(const FootPressure& p) {
  return total(p.right) > total(p.left) ? SupportFoot::Right : SupportFoot::Left;
}

std::array<bool, 2> feetInContact(const FootPressure& p, double minTotal) {
  return {total(p.left) > minTotal, total(p.right) > minTotal};
}

Eigen::Isometry3d torsoToRobot(const Kinematics& kin, const JointVector& q0, const ImuAngles& imu,
                               const Calibration& calib, const CameraMatrixOptions& options) {
  const JointVector q = withOffsets(q0, calib);
  const Eigen::Isometry3d left = kin.fk(Chain::LLeg, q), right = kin.fk(Chain::RLeg, q);
  const Eigen::Isometry3d& support = options.support == SupportFoot::Left ? left : right;
  Eigen::Matrix3d R;
  if (options.torsoSource == TorsoSource::Imu) {
    if (!std::isfinite(imu.roll) || !std::isfinite(imu.pitch))
      throw std::invalid_argument("camera matrix: the IMU angles are not finite");
    R = rpy(imu.roll, imu.pitch, 0);
  } else {
    R = support.linear().transpose();
    const Eigen::Vector3d heading = R.col(0);
    R = Eigen::AngleAxisd(-std::atan2(heading.y(), heading.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
  }
  R = rpy(calib.bodyRoll, calib.bodyPitch, 0) * R;
  const Eigen::Vector3d sl = R * left.translation(), sr = R * right.translation();
  const Eigen::Vector3d ss = R * support.translation();
  const Eigen::Vector3d mid = 0.5 * (sl + sr);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = R;
  t.translation() = Eigen::Vector3d(-mid.x(), -mid.y(), -ss.z());
  return t;
}

Eigen::Isometry3d cameraToTorso(const Kinematics& kin, const JointVector& q0, const Calibration& calib,
                                CameraId camera) {
  const JointVector q = withOffsets(q0, calib);
  const CameraCorrection& c = calib.camera[static_cast<std::size_t>(camera)];
  if (!std::isfinite(c.roll) || !std::isfinite(c.pitch) || !std::isfinite(c.yaw))
    throw std::invalid_argument("camera matrix: the camera correction is not finite");
  Eigen::Isometry3d t = kin.fk(cameraChain(camera), q);
  t.linear() = t.linear() * rpy(c.roll, c.pitch, c.yaw);
  return t;
}

Eigen::Isometry3d cameraToRobot(const Kinematics& kin, const JointVector& q, const ImuAngles& imu,
                                const Calibration& calib, CameraId camera, const CameraMatrixOptions& options) {
  return torsoToRobot(kin, q, imu, calib, options) * cameraToTorso(kin, q, calib, camera);
}

Eigen::Isometry3d supportFootToCamera(const Kinematics& kin, const JointVector& q0, const Calibration& calib,
                                      CameraId camera, SupportFoot support) {
  const JointVector q = withOffsets(q0, calib);
  const Eigen::Isometry3d sole = kin.fk(support == SupportFoot::Left ? Chain::LLeg : Chain::RLeg, q);
  return sole.inverse() * cameraToTorso(kin, q0, calib, camera);
}

Eigen::Isometry3d cameraToSupportFoot(const Kinematics& kin, const JointVector& q, const Calibration& calib,
                                      CameraId camera, SupportFoot support) {
  return supportFootToCamera(kin, q, calib, camera, support).inverse();
}

}  // namespace naomo
