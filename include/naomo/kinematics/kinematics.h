// Forward kinematics of the Nao from modified Denavit-Hartenberg tables derived from a RobotModel:
// the five chains on the torso (head, arms, legs), both cameras, every link (whole body), the centre of
// mass and the geometric Jacobians. All poses are in the torso frame (x forward, y left, z up, metres).
//
// D-H convention (Craig's "modified" form): a chain's end pose is
//   base * RotZ(q1) * C2 * RotZ(q2) * ... * Cn * RotZ(qn) * end,  Ci = RotX(alpha) TransX(a) RotZ(theta) TransZ(d)
// with z of each D-H frame along its joint axis (the model's axis direction, so q is the joint angle
// exactly as NAOqi reports it, no sign flips). The tables are derived from the model at q = 0 and
// printed by `naomo dh` (docs/kinematics.md lists them for every version).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "naomo/joints.h"
#include "naomo/model/robot_model.h"

namespace naomo {

enum class Chain { Head, LArm, RArm, LLeg, RLeg, CameraTop, CameraBottom };
inline constexpr std::size_t kChainCount = 7;
inline constexpr std::array<Chain, kChainCount> kAllChains = {
    Chain::Head, Chain::LArm, Chain::RArm, Chain::LLeg, Chain::RLeg, Chain::CameraTop, Chain::CameraBottom};

std::optional<Chain> chainFromName(std::string_view name);  // "Head", "LArm", ..., "CameraBottom"
const char* toString(Chain c);
std::size_t chainDof(Chain c);  // 2, 5, 5, 6, 6, 2, 2
// The chain's joints in Aldebaran's order (the first chainDof(c) entries are valid).
const std::array<Joint, 6>& chainJoints(Chain c);
// The link whose frame is the chain's end point: Head, l_gripper, r_gripper, l_sole, r_sole,
// CameraTop_frame, CameraBottom_frame. Arms end at the hand point (HandOffsetX forward and HandOffsetZ
// down from the wrist, LHand/RHand at 0); legs at the sole (FootHeight below the ankle).
const char* chainEndLink(Chain c);

struct DhRow {
  std::string joint;
  double alpha = 0, a = 0, theta = 0, d = 0;  // rad, m, rad (offset added to q), m
};

struct DhChain {
  Chain chain = Chain::Head;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  // torso -> first D-H frame at q1 = 0
  std::vector<DhRow> rows;                                 // row 0 is the identity (folded into base)
  Eigen::Isometry3d end = Eigen::Isometry3d::Identity();   // last D-H frame -> end point
  std::array<double, 6> lower{}, upper{};                  // joint limits of the chain
};

// Pose of one D-H step, RotX(alpha) TransX(a) RotZ(theta) TransZ(d).
Eigen::Isometry3d dhTransform(double alpha, double a, double theta, double d);

class Kinematics {
 public:
  // Checks that the model has every joint and end link of the seven chains (ModelError otherwise) and
  // derives the D-H tables.
  explicit Kinematics(RobotModel model);

  const RobotModel& model() const { return model_; }
  const DhChain& dh(Chain c) const { return chains_[static_cast<std::size_t>(c)].dh; }

  // FK of one chain from its own joint angles (chainDof(c) values in Aldebaran's order). Throws
  // std::invalid_argument for a wrong count or a non-finite angle. Angles outside the limits are used
  // as given (FK is defined everywhere); use withinLimits() to check them.
  Eigen::Isometry3d fk(Chain c, const std::vector<double>& q) const;
  // FK of one chain, its angles taken from a full joint vector (throws for non-finite entries).
  Eigen::Isometry3d fk(Chain c, const JointVector& q) const;
  // The hot path: q points at chainDof(c) finite angles; allocates nothing, checks nothing.
  Eigen::Isometry3d fkUnchecked(Chain c, const double* q) const;
  // D-H frame of every joint (after its rotation) and the end pose, for Jacobians.
  void fkFrames(Chain c, const double* q, Eigen::Isometry3d* jointFrames, Eigen::Isometry3d* end) const;
  // The plain reference: the product of the model's joint transforms along the URDF tree.
  Eigen::Isometry3d fkReference(Chain c, const double* q) const;

  // Geometric Jacobian of the chain's end point in the torso frame: rows 0-2 linear, 3-5 angular.
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(Chain c, const double* q) const;

  // Whole body: the pose of every link of the model (model().links() order) in the torso frame.
  // Revolute joints take their value from q by name (0 for joints that are not among the 26).
  std::vector<Eigen::Isometry3d> linkPoses(const JointVector& q) const;
  // Centre of mass of the whole robot in the torso frame (m).
  Eigen::Vector3d com(const JointVector& q) const;
  double totalMass() const { return totalMass_; }

  double lower(Chain c, std::size_t i) const { return dh(c).lower[i]; }
  double upper(Chain c, std::size_t i) const { return dh(c).upper[i]; }
  // True when every angle is within its limits (plus tol) and, for the head and cameras, HeadPitch is
  // within the yaw-dependent range of headPitchLimits().
  bool withinLimits(Chain c, const double* q, double tol = 1e-9) const;
  // Clamps the angles into the limits (the head's yaw-dependent pitch range included).
  void clampToLimits(Chain c, double* q) const;

 private:
  struct Step {
    Eigen::Matrix3d R;
    Eigen::Vector3d p;
    int perm[3];  // when R is a signed permutation: column j of R*C is sign[j] * column perm[j] of R
    double sign[3];
    bool isPerm;
  };
  // One D-H step of the hot path, C_i * RotZ(q_i) = RotX(alpha) TransX(a) RotZ(theta + q_i) TransZ(d): a fixed
  // 2x2 update of columns 1 and 2 (cos and sin of alpha, snapped to 0 and +-1 where they are), two column
  // multiples added to the position and one 2x2 update of columns 0 and 1 with the joint's sin and cos.
  struct FastStep {
    double ca, sa, a, d, theta;
  };
  struct ChainData {
    DhChain dh;
    std::vector<Step> steps;  // steps[0] = base, steps[i] = C_{i+1}
    Eigen::Matrix3d endR;
    Eigen::Vector3d endP;
    // The hot path's copy: base rotation (column-major) and position, steps 1..n-1, end.
    double baseR[9], baseP[3], endRc[9], endPc[3];
    std::array<FastStep, 6> fast{};
    bool endIsTranslation = false;
    std::vector<std::size_t> path;   // indices of the URDF joints from the torso to the end link (copy-safe)
    std::array<int, 6> pathIndex{};  // position of each chain joint in path
  };
  void build(Chain c);

  RobotModel model_;
  std::array<ChainData, kChainCount> chains_;
  std::vector<std::size_t> treeOrder_;  // joints, parents first
  std::vector<int> jointVectorIndex_;   // per model joint: index in JointVector or -1
  std::vector<int> childLink_, parentLink_;
  std::size_t rootLink_ = 0;
  double totalMass_ = 0;
};

// Checks a pose for NaN/inf entries (IK targets, camera matrices).
bool isFinite(const Eigen::Isometry3d& t);

}  // namespace naomo
