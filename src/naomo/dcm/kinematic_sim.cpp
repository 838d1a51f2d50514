#include "naomo/dcm/kinematic_sim.h"

#include <algorithm>
#include <cmath>

namespace naomo::dcm {

namespace {
// Aldebaran's H25 joint pages (doc.aldebaran.com/2-5/family/nao_h25/joints_h25.html), V4 and later.
const JointVector kMin = {-2.0857f,   -0.6720f,   -2.0857f,   -0.3142f,   -2.0857f,   -1.5446f,   -1.8238f,
                          0.0f,       -1.145303f, -0.379472f, -1.535889f, -0.092346f, -1.189516f, -0.397880f,
                          -1.145303f, -0.790477f, -1.535889f, -0.103083f, -1.186448f, -0.768992f, -2.0857f,
                          -1.3265f,   -2.0857f,   0.0349f,    -1.8238f,   0.0f};
const JointVector kMax = {2.0857f,   0.5149f,   2.0857f,   1.3265f,   2.0857f,   -0.0349f,  1.8238f,
                          1.0f,      0.740810f, 0.790477f, 0.484090f, 2.112528f, 0.922747f, 0.769001f,
                          0.740810f, 0.379472f, 0.484090f, 2.120198f, 0.932056f, 0.397935f, 2.0857f,
                          0.3142f,   2.0857f,   1.5446f,   1.8238f,   1.0f};
// Approximate no-load speeds of the motors driving each joint (rad/s; hand: fraction per second),
// from the same pages: an upper bound, not what a loaded joint reaches.
const JointVector kSpeed = {8.27f, 7.19f, 8.27f, 7.19f, 8.27f, 7.19f, 24.6f, 8.33f, 4.16f, 4.16f, 6.40f, 6.40f, 6.40f,
                            4.16f, 4.16f, 4.16f, 6.40f, 6.40f, 6.40f, 4.16f, 8.27f, 7.19f, 8.27f, 7.19f, 24.6f, 8.33f};
constexpr float kGravity = 9.80665f;
}  // namespace

const JointVector& KinematicSim::minPosition() { return kMin; }
const JointVector& KinematicSim::maxPosition() { return kMax; }
const JointVector& KinematicSim::maxSpeed() { return kSpeed; }

KinematicSim::KinematicSim(KinematicSimOptions o) : opt_(o), now_us_(o.start_us) {
  for (std::size_t i = 0; i < kJointCount; ++i) q_[i] = std::clamp(o.initialPosition[i], kMin[i], kMax[i]);
  stiffness_.fill(o.initialStiffness);
  target_ = q_;
  resetTimelines(now_us_, q_, stiffness_);
}

std::string KinematicSim::describe() const {
  return "kinematic simulation (" + std::to_string(opt_.period_us) + " us period)";
}

CycleStatus KinematicSim::cycle(SensorFrame& out, int) {
  const double dt = static_cast<double>(opt_.period_us) * 1e-6;
  now_us_ += opt_.period_us;
  ++cycles_;
  targetsAt(now_us_, target_, stiffness_);
  const double lag = 1.0 - std::exp(-dt / static_cast<double>(opt_.lagTau_s));
  const std::size_t lhyp = index(Joint::LHipYawPitch), rhyp = index(Joint::RHipYawPitch);
  double currentSum = 0;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const float s = std::clamp(stiffness_[i], 0.0f, 1.0f);
    stiffness_[i] = s;
    if (i == rhyp) continue;  // follows LHipYawPitch below
    if (s >= 0.01f) {
      const double goal = std::clamp(target_[i], kMin[i], kMax[i]);
      double step = (goal - q_[i]) * lag;
      const double vmax = static_cast<double>(kSpeed[i]) * dt;
      step = std::clamp(step, -vmax, vmax);
      q_[i] = std::clamp(static_cast<float>(q_[i] + step), kMin[i], kMax[i]);
    }
  }
  q_[rhyp] = q_[lhyp];
  stiffness_[rhyp] = stiffness_[lhyp];

  out = SensorFrame{};
  out.timestamp_us = now_us_;
  out.cycle = cycles_;
  out.position = q_;
  out.stiffness = stiffness_;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const float err = std::fabs(std::clamp(target_[i], kMin[i], kMax[i]) - q_[i]);
    out.current[i] = std::min(1.5f, 1.0f * stiffness_[i] * err);  // 1 A per rad of error, at most 1.5 A
    currentSum += out.current[i];
    out.temperature[i] = 35.0f;
  }
  // Specific force in the torso frame for a torso at rest with roll_ about x and pitch_ about y.
  out.accelerometer = {static_cast<float>(-kGravity * std::sin(pitch_)),
                       static_cast<float>(kGravity * std::cos(pitch_) * std::sin(roll_)),
                       static_cast<float>(kGravity * std::cos(pitch_) * std::cos(roll_))};
  out.gyroscope = {static_cast<float>((roll_ - prevRoll_) / dt), static_cast<float>((pitch_ - prevPitch_) / dt), 0.0f};
  prevRoll_ = roll_;
  prevPitch_ = pitch_;
  out.angles = {roll_, pitch_, 0.0f};
  out.fsr.fill(opt_.massKg / static_cast<float>(kFsrCount));
  out.sonarLeft = opt_.sonarLeft_m;
  out.sonarRight = opt_.sonarRight_m;
  out.touch = touch_;
  const double drawn = 1.0 + currentSum;  // A: 1 A for the head board and the rest, plus the motors
  charge_ = std::max(0.0, charge_ - drawn * dt / (3600.0 * static_cast<double>(opt_.batteryCapacity_Ah)));
  out.batteryCharge = static_cast<float>(charge_);
  out.batteryCurrent = static_cast<float>(-drawn);
  out.batteryTemperature = 30.0f;
  return CycleStatus::Ok;
}

}  // namespace naomo::dcm
