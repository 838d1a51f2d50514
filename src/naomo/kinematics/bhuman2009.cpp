#include "naomo/kinematics/bhuman2009.h"

#include <cmath>
#include <stdexcept>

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

namespace {

Eigen::Vector3d rotationVector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd a(r);
  return a.angle() * a.axis();
}

Eigen::Matrix3d fromRotationVector(const Eigen::Vector3d& v) {
  const double n = v.norm();
  return n < 1e-15 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(n, v / n).toRotationMatrix();
}

}  // namespace

Eigen::Isometry3d bhuman2009TorsoToRobot(const Kinematics& kin, const JointVector& q0, const Calibration& calib) {
  JointVector q;
  for (std::size_t i = 0; i < kJointCount; ++i) q[i] = q0[i] + calib.jointOffsets[i];
  const Eigen::Isometry3d left = kin.fk(Chain::LLeg, q), right = kin.fk(Chain::RLeg, q);  // throws for NaN
  const Eigen::Matrix3d rc = fromRotationVector(
      0.5 * (rotationVector(left.linear().transpose()) + rotationVector(right.linear().transpose())));
  constexpr double kCarpetFactor = 0.3;
  const double angleX = std::atan2(-(1 - kCarpetFactor) * rc(1, 2), rc(2, 2));
  const double angleY = std::atan2(rc(0, 2), rc(2, 2));
  Eigen::Matrix3d r = fromRotationVector(Eigen::Vector3d(angleX, angleY, 0));
  if (!std::isfinite(calib.bodyRoll) || !std::isfinite(calib.bodyPitch))
    throw std::invalid_argument("camera matrix: the body correction is not finite");
  r = (Eigen::AngleAxisd(calib.bodyPitch, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(calib.bodyRoll, Eigen::Vector3d::UnitX()))
          .toRotationMatrix() *
      r;
  const Eigen::Vector3d sl = r * left.translation(), sr = r * right.translation();
  const double ground = std::min(sl.z(), sr.z());
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = Eigen::Vector3d(-0.5 * (sl.x() + sr.x()), -0.5 * (sl.y() + sr.y()), -ground);
  return t;
}

Eigen::Isometry3d bhuman2009CameraToRobot(const Kinematics& kin, const JointVector& q, const Calibration& calib,
                                          CameraId camera) {
  return bhuman2009TorsoToRobot(kin, q, calib) * cameraToTorso(kin, q, calib, camera);
}

}  // namespace naomo
