// The walk engine: a linear inverted pendulum with ZMP preview control (Kajita et al. 2003,
// "Biped walking pattern generation by using preview control of zero-moment point"), footsteps planned
// from an omnidirectional velocity command (vx, vy, omega) with acceleration limits, swing-foot
// trajectories and the analytic leg IK (naomo::solveLegs), plus gyro feedback at the ankles.
//
// Frames: the walk runs in its own odometry frame on the ground (x forward, y left, z up at start-up,
// origin below the midpoint of the soles when the walk was reset). Each step lasts stepDuration: first
// single support (the swing foot lifts, moves to its target and lands), then double support (the ZMP
// moves onto the new support foot). The ZMP reference sits under the support foot in single support and
// moves linearly in double support; the preview controller computes the CoM that realises it, and the
// torso follows the CoM. When the command is zero the engine makes one closing step (feet side by side)
// and comes to rest in double support: standing() then says so. Nothing here allocates after
// construction.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "naomo/joints.h"
#include "naomo/kinematics/kinematics.h"

namespace naomo::motion {

// A pose on the ground: position (m) and heading (rad).
struct Pose2 {
  double x = 0, y = 0, theta = 0;
};
Pose2 compose(const Pose2& a, const Pose2& b);  // a then b in a's frame
Pose2 relative(const Pose2& from, const Pose2& to);

struct Velocity {
  double vx = 0, vy = 0, omega = 0;  // m/s, m/s, rad/s in the robot frame
};

struct WalkParameters {
  double stepDuration = 0.30;            // s, one step (single + double support); rounded to whole cycles
  double doubleSupportRatio = 0.2;       // share of the step in double support
  double stepHeight = 0.025;             // m, swing foot lift
  double footSeparation = 0.10;          // m, between the sole centres when standing
  double hipHeight = 0.225;              // m, hip joints above the soles (knees bent)
  double torsoPitch = 0.05;              // rad, forward lean of the torso
  double zmpOffsetX = 0.015;             // m, ZMP reference ahead of the ankle
  double comOffsetX = 0.0;               // m, extra CoM shift (trims the model's CoM)
  double previewTime = 1.2;              // s, preview horizon
  double qWeight = 1.0, rWeight = 1e-6;  // preview cost: ZMP error weight and jerk weight
  // Command limits (the command is clamped to these, and the clamp reported).
  double maxVx = 0.25, minVx = -0.12, maxVy = 0.12, maxOmega = 1.0;  // m/s, m/s, rad/s
  double maxAccX = 0.4, maxAccY = 0.4, maxAccOmega = 2.0;            // per second
  double gyroPitchGain = 0.05, gyroRollGain = 0.05;                  // rad per rad/s at the ankles
  double armSwing = 0.0;                                             // rad of shoulder pitch per m of foot travel
  // Whole-body CoM tracking: the torso is moved so that the CoM of the whole commanded body (legs,
  // arms, head, from the model's masses) is where the LIPM's CoM is, not a fixed point of the torso.
  // Each cycle starts from the last cycle's correction and refines it comIterations times (an IK solve
  // each); what remains is carried over to the next cycle. false: the stand pose's fixed CoM offset.
  bool comTracking = true;
  int comIterations = 1;  // 0..4
};

// What the engine planned and computed this cycle (walk odometry frame).
struct WalkState {
  Pose2 leftFoot, rightFoot;  // sole poses on the ground (the swing foot's projection)
  double swingHeight = 0;     // m above the ground
  Eigen::Vector2d com{0, 0}, comVel{0, 0};
  Eigen::Vector2d zmp{0, 0};                     // ZMP of the LIPM (what the CoM trajectory realises)
  Eigen::Vector2d zmpRef{0, 0};                  // the reference at this instant
  bool leftSupport = true, rightSupport = true;  // feet planned on the ground
  bool walking = false;                          // false: at rest in double support
  Velocity velocity;                             // after acceleration limits
  double phase = 0;                              // 0..1 within the current step
  std::uint64_t steps = 0;                       // steps completed
  Pose2 odometry;                                // the midpoint of the feet
  bool ikReachable = true;                       // both legs' IK met the targets
};

// Kajita's preview controller for one axis of the cart-table model, state (x, x', x''), input jerk.
class PreviewController {
 public:
  PreviewController() = default;
  // dt: cycle (s); zc: CoM height (m); horizon: preview steps. Gains by iterating the Riccati equation.
  void design(double dt, double zc, std::size_t horizon, double q, double r);
  // One step: x = (pos, vel, acc), e the accumulated ZMP error, ref[0..horizon) the future ZMP
  // reference (ref[0] = now). Updates x and e; returns the ZMP of the new state.
  double step(Eigen::Vector3d& x, double& e, const double* ref) const;
  double zmpOf(const Eigen::Vector3d& x) const { return C_.dot(x); }
  std::size_t horizon() const { return gd_.size(); }

 private:
  Eigen::Matrix3d A_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d B_ = Eigen::Vector3d::Zero(), C_ = Eigen::Vector3d::Zero();
  double gi_ = 0;
  Eigen::RowVector3d gx_ = Eigen::RowVector3d::Zero();
  std::vector<double> gd_;
};

class WalkEngine {
 public:
  WalkEngine(const Kinematics& kin, const WalkParameters& p, double dt);
  const WalkParameters& parameters() const { return p_; }
  double dt() const { return dt_; }
  double comHeight() const { return zc_; }

  // Restarts at rest (feet side by side at the origin of the odometry frame).
  void reset();
  // The target velocity (already clamped by the caller); reached with the acceleration limits.
  // Zero: finish the step, close the feet, come to rest.
  void setTarget(const Velocity& v) { target_ = v; }
  const Velocity& target() const { return target_; }
  bool standing() const { return !state_.walking; }

  // One cycle: advances the plan, the CoM and the feet; writes the leg joints (and shoulder swing)
  // into q (other entries unchanged). gyroX/gyroY: the torso's measured roll and pitch rates (rad/s).
  void step(JointVector& q, double gyroX = 0, double gyroY = 0);
  const WalkState& state() const { return state_; }

  // Torso pose in the odometry frame (3-D) of the latest step() (after the whole-body CoM correction).
  Eigen::Isometry3d torsoPose() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = torsoR_;
    t.translation() = torsoP_;
    return t;
  }
  // The legs' joint angles for given sole poses (odometry frame, z of sole on the ground + lift) and
  // a torso pose; false when the IK did not reach them (the nearest reachable angles are written).
  bool legJoints(const Eigen::Isometry3d& torso, const Eigen::Isometry3d& leftSole, const Eigen::Isometry3d& rightSole,
                 JointVector& q) const;
  // The standing posture this engine walks from (legs and arms), in joint space.
  JointVector standPose() const;
  // CoM in the torso frame at the stand pose (m).
  const Eigen::Vector3d& comInTorso() const { return comInTorso_; }
  // The whole-body CoM of q in the torso frame (m), from the model's link masses; the same figure as
  // Kinematics::com(q) without its allocations (the hot path).
  Eigen::Vector3d comOf(const JointVector& q) const;

 private:
  struct Step {
    bool leftSwing = true;  // which foot moves in this step
    Pose2 swingFrom, swingTo, support;
    bool closing = false;           // the last step: feet end side by side
    bool first = false;             // the first step from rest: a longer double support
    Eigen::Vector2d zmpFrom{0, 0};  // ZMP reference at the start of the step
  };
  int startCycles() const;
  Eigen::Isometry3d torsoGuess() const;  // torso from the LIPM CoM and the stand pose's CoM offset
  void planFuture();
  Step nextStep(const Step& prev, const Velocity& v) const;
  void fillReference();
  void advanceVelocity();
  Velocity accelerated(const Velocity& v) const;  // v moved toward target_ for one cycle
  Eigen::Vector2d footCentre(const Pose2& sole) const;
  // Leg IK for the soles with the torso moved toward putting the whole body's CoM at comXY (ground,
  // odometry frame), `iterations` times; torso is updated. False when the IK did not reach the soles.
  bool solveBody(Eigen::Isometry3d& torso, const Eigen::Isometry3d& leftSole, const Eigen::Isometry3d& rightSole,
                 const Eigen::Vector2d& comXY, int iterations, JointVector& q) const;
  // One link with mass (or an ancestor of one) in tree order: pose = parent * origin * Rot(axis, q).
  struct MassNode {
    int parent = -1;  // index in massTree_, -1: the torso
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitZ();
    int joint = -1;  // JointVector index, -1: fixed
    double mass = 0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
  };
  static constexpr std::size_t kMaxMassNodes = 64;
  void buildMassTree();

  const Kinematics& kin_;
  WalkParameters p_;
  double dt_;
  int stepCycles_ = 15, dsCycles_ = 3;
  double zc_ = 0.26;
  double hipZ_ = 0.085;  // hip joints below the torso origin (m)
  // The torso of the latest step (kept as plain 3x3 and 3x1 members: no 16-byte aligned type in the class).
  Eigen::Matrix3d torsoR_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d torsoP_ = Eigen::Vector3d::Zero();
  double comCorrX_ = 0, comCorrY_ = 0;  // torso correction of the last cycle (torso's yaw frame, m)
  Eigen::Vector3d comInTorso_ = Eigen::Vector3d::Zero();
  std::vector<MassNode> massTree_;
  Eigen::Vector3d rootMassMoment_ = Eigen::Vector3d::Zero();  // torso link: mass * CoM
  double totalMass_ = 0;
  PreviewController preview_;
  Eigen::Vector3d cx_ = Eigen::Vector3d::Zero(), cy_ = Eigen::Vector3d::Zero();
  double ex_ = 0, ey_ = 0;
  std::vector<double> refX_, refY_;
  static constexpr std::size_t kPlanSize = 12;
  std::array<Step, kPlanSize> plan_{};
  std::size_t planCount_ = 0;
  int cycleInStep_ = 0;
  bool inStep_ = false;  // plan_[0] is being executed
  int restCycles_ = 0;
  Eigen::Vector2d restFrom_{0, 0};
  Velocity target_, vel_;
  WalkState state_;
};

}  // namespace naomo::motion
