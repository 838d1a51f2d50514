// KinematicSim: the default joint-streaming backend for tests and the demo. Deterministic and stepped:
// each cycle() advances a simulated clock by one period (no sleeping, no real time). Each joint moves
// toward its interpolated command as a first-order lag (time constant lagTau_s) limited to its maximum
// speed, and stays inside its joint limits; a joint with stiffness below 0.01 holds still. The sensors
// are derived from that state (see docs/hardware.md): positions, commanded stiffness, a current
// proportional to the position error, the accelerometer from the torso angles, equal foot loads,
// constant sonar, a draining battery. RHipYawPitch is the same motor as LHipYawPitch and follows it.
#pragma once

#include "naomo/dcm/backend.h"

namespace naomo::dcm {

struct KinematicSimOptions {
  std::int64_t period_us = 12000;  // LoLA's 83 Hz (NAOqi's DCM on V3 to V5: 10000)
  std::int64_t start_us = 0;
  float lagTau_s = 0.02f;
  JointVector initialPosition{};  // rad (zero: the robot stands straight)
  float initialStiffness = 0.0f;
  float massKg = 5.3f;  // split over the 8 foot sensors
  float sonarLeft_m = 2.55f, sonarRight_m = 2.55f;
  float batteryCapacity_Ah = 2.15f;
};

class KinematicSim : public JointBackend {
 public:
  explicit KinematicSim(KinematicSimOptions o = {});
  std::int64_t getTime(int offset_ms = 0) const override { return now_us_ + std::int64_t{offset_ms} * 1000; }
  // Always CycleStatus::Ok: the simulation never waits.
  CycleStatus cycle(SensorFrame& out, int timeout_ms = 0) override;
  std::string describe() const override;

  // Test hooks: the torso's roll and pitch (rad) seen by the IMU, touch bits, sonar distances.
  void setTorsoAngles(float roll, float pitch) { roll_ = roll, pitch_ = pitch; }
  void setTouch(std::uint32_t bits) { touch_ = bits; }
  void setSonar(float left_m, float right_m) { opt_.sonarLeft_m = left_m, opt_.sonarRight_m = right_m; }
  const JointVector& positions() const { return q_; }

  // Published joint limits (rad) and maximum speeds (rad/s) of the H25 V4 and later.
  static const JointVector& minPosition();
  static const JointVector& maxPosition();
  static const JointVector& maxSpeed();

 private:
  KinematicSimOptions opt_;
  std::int64_t now_us_;
  std::uint64_t cycles_ = 0;
  JointVector q_{}, stiffness_{}, target_{};
  float roll_ = 0, pitch_ = 0, prevRoll_ = 0, prevPitch_ = 0;
  std::uint32_t touch_ = 0;
  double charge_ = 1.0;
};

}  // namespace naomo::dcm
