// MuJoCoBackend: the joint-streaming backend on MuJoCo physics (host only; Debian's libmujoco 2.2).
//
// It drives the project's Nao model (data/robots/mjcf/naoV40.xml, written by data/robots/make_mjcf.py)
// through the same JointBackend interface as the robot: each cycle() advances the physics by one
// period (20 ms by default, 10 or 12 ms configurable) in 1 ms steps; at every step the time-stamped
// commands are interpolated (targetsAt) and fed to the servos, so motion code cannot tell it from the
// robot. Deterministic and headless: no clock, no threads, no rendering; two runs with the same
// commands give bit-identical sensors.
//
//   naomo::sim::MuJoCoOptions o;
//   o.modelFile = ".../data/robots/mjcf/naoV40.xml";
//   naomo::sim::MuJoCoBackend sim(o);
//   sim.reset(naomo::sim::StartPose::Standing, naomo::sim::MuJoCoBackend::standPose(), 1.0f);
//   naomo::dcm::SensorFrame s;
//   sim.cycle(s, 0);
//
// Servos (docs/simulation.md): a DC motor model per joint, torque = clip(kp e, +-stall) - b w clipped
// to +-stiffness * limit; the limit is the motor's peak (stall torque x reduction) while a per-joint
// thermal budget (an I^2 t integrator) lasts, and falls back to the rated torque (the URDF effort)
// when it is spent; stiffness below 0.01 switches the motor off. RHipYawPitch follows
// LHipYawPitch (one motor): its own commands are ignored. Targets are clamped to the joint's range
// (the motor board does the same); how far the commands went outside the range is recorded.
// Sensors: joint encoders, accelerometer and gyro at the inertial board (torso frame), torso roll and
// pitch (and yaw) from the simulated orientation, the eight FSRs in kg (the contact force along the sole's
// normal on each quarter of the sole), sonar by ray casting, the chest button never pressed.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "naomo/dcm/backend.h"

namespace naomo::sim {

struct MuJoCoOptions {
  std::string modelFile;           // MJCF path (required)
  std::int64_t period_us = 20000;  // one cycle; a whole number of physics steps (1 ms each)
  std::int64_t start_us = 0;       // the clock at reset
  double settle_s = 0.5;           // reset lets the robot settle this long (clock not advanced)
  // Multiplies every joint's torque limits (the rated torque, the URDF effort, and the peak, the
  // stall torque x reduction). 1 is the published figure; other values are for sensitivity studies
  // only (docs/simulation.md).
  double torqueScale = 1.0;
  // The thermal (I^2 t) budget of each motor, in seconds at its peak torque: the budget H drains at
  // (tau / rated)^2 - 1 per second while |tau| exceeds the rated torque and refills at the same rate
  // below it; the limit is the full peak for the first three quarters of the budget (1.1 s of stall
  // from cold at 1.5) and falls linearly to the rated torque over the last quarter. An estimate (the motor board's
  // current limit is not published). 0: the limit is always the rated torque (the model before 2026-12-13).
  double peakBudget_s = 1.5;
};

enum class StartPose : std::uint8_t {
  Standing,    // upright on both feet (soles flat on the ground)
  LyingFront,  // face down
  LyingBack,   // face up
};
const char* toString(StartPose p);

// Ground truth for tests and the walk-sim tool (world frame: x, y on the ground, z up).
struct SimTruth {
  double time_s = 0;             // simulated time since reset (settling excluded)
  Eigen::Vector3d com{0, 0, 0};  // whole-robot centre of mass
  Eigen::Vector3d comVel{0, 0, 0};
  Eigen::Vector3d torsoPos{0, 0, 0};
  Eigen::Matrix3d torsoRot = Eigen::Matrix3d::Identity();
  double roll = 0, pitch = 0, yaw = 0;  // torso, rad (R = Rz(yaw) Ry(pitch) Rx(roll))
  Eigen::Vector2d cop{0, 0};            // centre of pressure of the floor contacts (NaN when none)
  double normalForce_N = 0;             // total floor reaction
  bool leftFootContact = false, rightFootContact = false;
  bool otherContact = false;                     // anything but the soles touches the floor
  std::array<Eigen::Vector2d, 8> soleCorners{};  // left sole's four corners, then the right's (ground)
  // The ball, when the model has one (a body "ball" with a free joint, e.g. mjcf/naoV40_ball.xml).
  bool hasBall = false;
  Eigen::Vector3d ballPos{0, 0, 0}, ballVel{0, 0, 0};  // centre (m), linear velocity (m/s)
};

class MuJoCoBackend : public dcm::JointBackend {
 public:
  // Loads the model; throws std::runtime_error naming the file and MuJoCo's message (with line) when
  // it does not load or lacks a joint, actuator or sensor the backend needs, and
  // std::invalid_argument for a period that is not a positive whole number of physics steps.
  explicit MuJoCoBackend(MuJoCoOptions o);
  ~MuJoCoBackend() override;

  std::int64_t getTime(int offset_ms = 0) const override { return now_us_ + std::int64_t{offset_ms} * 1000; }
  // Always CycleStatus::Ok unless the physics became unstable (then Disconnected, lastError() says so).
  dcm::CycleStatus cycle(dcm::SensorFrame& out, int timeout_ms = 0) override;
  std::string describe() const override;

  // Restarts the physics in `pose` with joint angles q (clamped to the ranges) held at `stiffness`;
  // the robot settles for settle_s (no clock time passes), then the timelines hold q. The clock
  // (getTime) keeps running across resets: it starts at start_us on construction and never goes back.
  void reset(StartPose pose, const JointVector& q, float stiffness);
  // The same, with the start orientation perturbed (rad): the torso turned by `yaw` about the world's
  // vertical, and by `roll` and `pitch` about its own x and y axes before it is lowered onto the floor
  // (for robustness tests of the stand-up). Zero offsets are reset(pose, q, stiffness).
  void reset(StartPose pose, const JointVector& q, float stiffness, double yaw, double roll, double pitch);
  // A force (N, world frame) on the torso's centre of mass for duration_s from now.
  void push(const Eigen::Vector3d& force_N, double duration_s);

  SimTruth truth() const;
  // Names of the robot's geoms touching the floor now (diagnostics).
  std::string floorContacts() const;
  // Largest amount (rad) by which an interpolated position command went outside its joint's range.
  double maxCommandLimitViolation() const { return maxViolation_; }
  // The worst of those joints (-1: none).
  int maxCommandLimitViolationJoint() const { return maxViolationJoint_; }
  std::int64_t period_us() const { return opt_.period_us; }
  double physicsStep_s() const;
  double totalMass() const;  // kg, every body of the robot (a ball in the scene left out)

  // A neutral standing posture (knees bent, arms down), for reset and tests.
  static JointVector standPose();
  // Prone and supine postures used by reset(LyingFront / LyingBack) when the caller has none.
  static JointVector lyingPose();

  // The torque limit each joint's motor has now (N m, before the stiffness scaling): between the
  // rated torque and the peak, depending on its thermal budget. RHipYawPitch reports LHipYawPitch's.
  double torqueLimit(Joint j) const;

  // The joint range of the model (rad).
  const JointVector& minPosition() const { return min_; }
  const JointVector& maxPosition() const { return max_; }

 private:
  struct Impl;
  void step(std::int64_t t_us);
  void placeOnGround(StartPose pose, double yaw, double roll, double pitch);
  void fsrForces(std::array<float, dcm::kFsrCount>& fsr) const;
  MuJoCoOptions opt_;
  std::unique_ptr<Impl> impl_;
  std::int64_t now_us_ = 0;
  std::uint64_t cycles_ = 0;
  JointVector target_{}, stiffness_{}, min_{}, max_{};
  double maxViolation_ = 0;
  int maxViolationJoint_ = -1;
  double charge_ = 1.0;
  bool started_ = false;
};

}  // namespace naomo::sim
