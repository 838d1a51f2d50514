// Inverse kinematics: analytic for the legs (coupled HipYawPitch, in the manner of Kofinas et al. 2015
// and B-Human's calcLegJoints), damped least squares for the arms and as the fallback for any chain,
// and a closed-form head look-at for either camera. Targets are in the torso frame.
//
// Unreachable targets are never silently wrong: every result carries `reachable` and the pose it
// actually reaches (from FK), with its position and rotation error. Out-of-limit solutions are clamped
// into the limits and then refined by damped least squares towards the target (a local nearest
// reachable pose, not a global one).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>

#include "naomo/kinematics/kinematics.h"

namespace naomo {

struct IkResult {
  std::array<double, 6> q{};  // the chain's joints in Aldebaran's order (chainDof entries used)
  bool reachable = false;     // the target is met (within the tolerances below) inside the joint limits
  Eigen::Isometry3d achieved = Eigen::Isometry3d::Identity();  // FK of q
  double positionError = 0;                                    // m, |achieved - target|
  double rotationError = 0;  // rad, angle of achieved^-1 * target (0 when only a position was asked)
  std::string note;          // why not reachable (empty when reachable)
};

// Tolerances for `reachable`.
inline constexpr double kIkPositionTolerance = 1e-6;  // m
inline constexpr double kIkRotationTolerance = 1e-6;  // rad

enum class LegSide { Left, Right };

// 6-D sole pose of one leg with its own HipYawPitch (the other leg is ignored). Throws
// std::invalid_argument for a non-finite target.
IkResult solveLeg(const Kinematics& kin, LegSide side, const Eigen::Isometry3d& soleTarget);

// The same with HipYawPitch given (the motor the two legs share): the other five joints are solved
// analytically; position and rotation are then met only if the target is consistent with that angle.
IkResult solveLegWithHipYawPitch(const Kinematics& kin, LegSide side, const Eigen::Isometry3d& soleTarget,
                                 double hipYawPitch);

struct LegsIkResult {
  IkResult left, right;
  double hipYawPitch = 0;  // the shared angle used for both legs
};
// Both legs with one HipYawPitch: ratio * (left leg's own angle) + (1 - ratio) * (right leg's own),
// as B-Human's calcLegJoints does; then each leg is solved with that angle.
LegsIkResult solveLegs(const Kinematics& kin, const Eigen::Isometry3d& leftSole, const Eigen::Isometry3d& rightSole,
                       double ratio = 0.5);

struct DlsOptions {
  int maxIterations = 200;
  double damping = 1e-3;  // lambda^2 of (J^T J + lambda^2 I)
  double positionWeight = 1.0;
  double rotationWeight = 0.1;  // 1/m: how much 1 rad counts against 1 m
  bool positionOnly = false;
  bool respectLimits = true;  // clamp every iterate into the limits
};

// Damped least squares on any chain from `seed` (chainDof values; nullptr: the middle of the limits).
IkResult solveDls(const Kinematics& kin, Chain chain, const Eigen::Isometry3d& target, const double* seed = nullptr,
                  const DlsOptions& options = {});

// Arm: hand point to a position (5-DoF arms cannot reach every orientation); DLS, several seeds.
IkResult solveArm(const Kinematics& kin, Chain arm, const Eigen::Vector3d& handTarget);

struct LookAtResult {
  double yaw = 0, pitch = 0;  // HeadYaw, HeadPitch (within the limits, yaw-dependent pitch included)
  bool reachable = false;     // the camera's optical axis passes through the target
  double angleError = 0;      // rad between the optical axis and the direction to the target
};
// Head angles so that `camera` (Chain::CameraTop or Chain::CameraBottom) looks at a point given in the
// torso frame. Throws std::invalid_argument for another chain or a non-finite point.
LookAtResult lookAt(const Kinematics& kin, Chain camera, const Eigen::Vector3d& targetInTorso);

// Angle of the rotation between two orientations (rad).
double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace naomo
