// B-Human 2009 joint data (the 2009 log in ../shared/data/bhuman2009): their 22 joint names and sign
// conventions, converted to naokit's JointVector (Aldebaran's order and signs).
// Conventions (config/Robots/Nao/jointCalibration.cfg and the data README): headTilt = -HeadPitch,
// legLeft1 = -LHipRoll, legLeft5 = -LAnkleRoll; legLeft0 and legRight0 are the shared HipYawPitch.
// Arms are not converted (their 2009 arm joints have offsets and a different zero posture): the
// returned vector has 0 for the arms and hands.
#pragma once

#include <array>
#include <string_view>

#include "naomo/joints.h"
#include "naomo/kinematics/camera_matrix.h"

namespace naomo {

inline constexpr std::array<std::string_view, 22> kBHuman2009JointNames = {
    "headPan",   "headTilt",  "armLeft0",  "armLeft1",  "armLeft2",  "armLeft3", "armRight0", "armRight1",
    "armRight2", "armRight3", "legLeft0",  "legLeft1",  "legLeft2",  "legLeft3", "legLeft4",  "legLeft5",
    "legRight0", "legRight1", "legRight2", "legRight3", "legRight4", "legRight5"};

JointVector fromBHuman2009(const std::array<double, 22>& bhuman);

// B-Human 2009's torso orientation and robot frame, as their code computed them (SensorFilter,
// AngleEstimator, InertiaMatrixProvider, CameraMatrixProvider of their 2009 release), at the steady
// state of their angle filter (the log has too few samples to run the filter itself):
// - the kinematic torso orientation is the mean of the rotation vectors of the torso in each foot's
//   frame (their code averages both legs: it compares the left foot with itself when choosing one);
// - it enters their filter as a gravity direction whose y component (roll) is scaled by 0.7 (their
//   calculatedAccCarpetFactor 0.3); the filter's angleX = atan2(-0.7 r12, r22), angleY = atan2(r02, r22);
// - the torso rotation is the rotation vector (angleX, angleY, 0): no yaw;
// - the support foot is the lower one in that frame (not the foot sensors), the origin on the ground
//   below the midpoint of the soles.
// Body corrections of `calib` are applied as in torsoToRobot. Throws std::invalid_argument for
// non-finite angles.
Eigen::Isometry3d bhuman2009TorsoToRobot(const Kinematics& kin, const JointVector& q, const Calibration& calib);
// bhuman2009TorsoToRobot * cameraToTorso.
Eigen::Isometry3d bhuman2009CameraToRobot(const Kinematics& kin, const JointVector& q, const Calibration& calib,
                                          CameraId camera);

}  // namespace naomo
