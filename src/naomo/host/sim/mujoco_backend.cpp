#include "naomo/sim/mujoco_backend.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

namespace naomo::sim {

namespace {
constexpr double kG = 9.80665;
constexpr double kPi = 3.14159265358979323846;
constexpr float kOffStiffness = 0.01f;  // below this the motor is switched off
constexpr double kSonarMin = 0.25, kSonarMax = 2.55;

// MuJoCo prints warnings to stdout by default; the tools print JSON there.
void warningToStderr(const char* msg) { std::fprintf(stderr, "mujoco warning: %s\n", msg); }

std::array<double, 4> quatFromRotation(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return {q.w(), q.x(), q.y(), q.z()};
}
}  // namespace

const char* toString(StartPose p) {
  switch (p) {
    case StartPose::Standing:
      return "standing";
    case StartPose::LyingFront:
      return "lying-front";
    case StartPose::LyingBack:
      return "lying-back";
  }
  return "unknown";
}

struct MuJoCoBackend::Impl {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::int64_t step_us = 1000;
  std::array<int, kJointCount> qadr{}, vadr{}, act{}, enc{};
  std::array<double, kJointCount> kp{}, kv{}, stall{}, effort{};
  // Peak torque limit (stall x reduction x torqueScale), the thermal budget's size and its state
  // (both in s x ((tau / rated)^2 - 1), see MuJoCoOptions::peakBudget_s).
  std::array<double, kJointCount> peak{}, heatMax{}, heat{};
  std::array<int, dcm::kFsrCount> fsr{};
  int accel = -1, gyro = -1, torso = -1, floor = -1, lsole = -1, rsole = -1;
  int ball = -1, ballQpos = -1, ballDof = -1;  // the optional ball (body "ball" with a free joint)
  Eigen::Vector3d pushForce{0, 0, 0};
  double pushUntil = -1;
  double timeOffset = 0;  // d->time at the end of settling
  Eigen::Vector3d prevCom{0, 0, 0};
  double prevComTime = -1;
  Eigen::Vector3d comVel{0, 0, 0};
  bool unstable = false;

  ~Impl() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
  int id(int type, const std::string& name, const std::string& file, const char* what) const {
    const int i = mj_name2id(m, type, name.c_str());
    if (i < 0) throw std::runtime_error(file + ": the model has no " + what + " '" + name + "'");
    return i;
  }
};

MuJoCoBackend::MuJoCoBackend(MuJoCoOptions o) : opt_(std::move(o)), impl_(std::make_unique<Impl>()) {
  mju_user_warning = warningToStderr;
  const std::string& file = opt_.modelFile;
  if (file.empty()) throw std::invalid_argument("MuJoCoBackend: no model file given");
  char err[1000] = "";
  impl_->m = mj_loadXML(file.c_str(), nullptr, err, sizeof err);
  if (!impl_->m) throw std::runtime_error(file + ": MuJoCo could not load the model: " + err);
  mjModel* m = impl_->m;
  impl_->d = mj_makeData(m);
  const double ts = m->opt.timestep;
  impl_->step_us = static_cast<std::int64_t>(std::llround(ts * 1e6));
  if (impl_->step_us <= 0 || std::fabs(static_cast<double>(impl_->step_us) - ts * 1e6) > 1e-6)
    throw std::runtime_error(file + ": the time step " + std::to_string(ts) + " s is not a whole number of us");
  if (!(opt_.torqueScale > 0) || !std::isfinite(opt_.torqueScale))
    throw std::invalid_argument("MuJoCoBackend: torqueScale must be positive");
  if (!(opt_.peakBudget_s >= 0) || !std::isfinite(opt_.peakBudget_s))
    throw std::invalid_argument("MuJoCoBackend: peakBudget_s must be finite and not negative");
  if (opt_.period_us <= 0 || opt_.period_us % impl_->step_us != 0)
    throw std::invalid_argument("MuJoCoBackend: period " + std::to_string(opt_.period_us) +
                                " us is not a positive multiple of the physics step (" +
                                std::to_string(impl_->step_us) + " us)");
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const std::string jn(kJointNames[i]);
    const int j = impl_->id(mjOBJ_JOINT, jn, file, "joint");
    impl_->qadr[i] = m->jnt_qposadr[j];
    impl_->vadr[i] = m->jnt_dofadr[j];
    min_[i] = static_cast<float>(m->jnt_range[2 * j]);
    max_[i] = static_cast<float>(m->jnt_range[2 * j + 1]);
    impl_->enc[i] = m->sensor_adr[impl_->id(mjOBJ_SENSOR, jn + "_encoder", file, "sensor")];
    if (static_cast<Joint>(i) == Joint::RHipYawPitch) {
      impl_->act[i] = -1;  // one motor with LHipYawPitch (equality constraint in the model)
      continue;
    }
    const int a = impl_->id(mjOBJ_ACTUATOR, jn, file, "actuator");
    impl_->act[i] = a;
    if (m->nuser_actuator < 2)
      throw std::runtime_error(file + ": actuator '" + jn + "' lacks user=\"stall_torque no_load_speed\"");
    impl_->kp[i] = m->actuator_gainprm[a * mjNGAIN];
    impl_->kv[i] = -m->actuator_biasprm[a * mjNBIAS + 2];
    impl_->effort[i] = m->actuator_forcerange[2 * a + 1] * opt_.torqueScale;
    impl_->stall[i] = m->actuator_user[a * m->nuser_actuator];
    if (!(impl_->kp[i] > 0) || !(impl_->effort[i] > 0) || !(impl_->stall[i] > 0))
      throw std::runtime_error(file + ": actuator '" + jn + "' needs kp > 0, a force range and a stall torque");
    impl_->peak[i] = std::max(impl_->effort[i], impl_->stall[i] * opt_.torqueScale);
    const double ratio = impl_->peak[i] / impl_->effort[i];
    impl_->heatMax[i] = opt_.peakBudget_s * (ratio * ratio - 1.0);
  }
  static const char* kFsrNames[dcm::kFsrCount] = {"LFsrFrontLeft", "LFsrFrontRight", "LFsrRearLeft", "LFsrRearRight",
                                                  "RFsrFrontLeft", "RFsrFrontRight", "RFsrRearLeft", "RFsrRearRight"};
  for (std::size_t k = 0; k < dcm::kFsrCount; ++k) impl_->fsr[k] = impl_->id(mjOBJ_SITE, kFsrNames[k], file, "site");
  impl_->accel = m->sensor_adr[impl_->id(mjOBJ_SENSOR, "accelerometer", file, "sensor")];
  impl_->gyro = m->sensor_adr[impl_->id(mjOBJ_SENSOR, "gyro", file, "sensor")];
  impl_->torso = impl_->id(mjOBJ_BODY, "torso", file, "body");
  impl_->floor = impl_->id(mjOBJ_GEOM, "floor", file, "geom");
  impl_->lsole = impl_->id(mjOBJ_GEOM, "L_sole", file, "geom");
  impl_->rsole = impl_->id(mjOBJ_GEOM, "R_sole", file, "geom");
  // An optional ball (the scene files nao*_ball.xml): a body "ball" with a free joint. It is not part
  // of the robot: placing, the contacts, the FSRs and the total mass leave it out.
  impl_->ball = mj_name2id(m, mjOBJ_BODY, "ball");
  if (impl_->ball >= 0) {
    const int j = m->body_jntadr[impl_->ball];
    if (m->body_jntnum[impl_->ball] != 1 || j < 0 || m->jnt_type[j] != mjJNT_FREE)
      throw std::runtime_error(file + ": body 'ball' needs exactly one free joint");
    impl_->ballQpos = m->jnt_qposadr[j];
    impl_->ballDof = m->jnt_dofadr[j];
  }
  reset(StartPose::Standing, standPose(), 1.0f);
}

MuJoCoBackend::~MuJoCoBackend() = default;

double MuJoCoBackend::physicsStep_s() const { return impl_->m->opt.timestep; }

double MuJoCoBackend::totalMass() const {
  double sum = 0;
  for (int b = 0; b < impl_->m->nbody; ++b)
    if (b != impl_->ball) sum += impl_->m->body_mass[b];
  return sum;
}

std::string MuJoCoBackend::describe() const {
  return "MuJoCo " + std::string(mj_versionString()) + " physics (" + opt_.modelFile + ", " +
         std::to_string(opt_.period_us) + " us period, " + std::to_string(impl_->step_us) + " us steps)";
}

JointVector MuJoCoBackend::standPose() {
  JointVector q{};
  auto set = [&q](Joint j, float v) { q[index(j)] = v; };
  set(Joint::LShoulderPitch, 1.40f), set(Joint::RShoulderPitch, 1.40f);
  set(Joint::LShoulderRoll, 0.15f), set(Joint::RShoulderRoll, -0.15f);
  set(Joint::LElbowYaw, -1.20f), set(Joint::RElbowYaw, 1.20f);
  set(Joint::LElbowRoll, -0.50f), set(Joint::RElbowRoll, 0.50f);
  for (Joint j : {Joint::LHipPitch, Joint::RHipPitch}) set(j, -0.43f);
  for (Joint j : {Joint::LKneePitch, Joint::RKneePitch}) set(j, 0.86f);
  for (Joint j : {Joint::LAnklePitch, Joint::RAnklePitch}) set(j, -0.43f);
  return q;
}

JointVector MuJoCoBackend::lyingPose() {
  JointVector q{};
  auto set = [&q](Joint j, float v) { q[index(j)] = v; };
  set(Joint::LShoulderPitch, 1.50f), set(Joint::RShoulderPitch, 1.50f);
  set(Joint::LShoulderRoll, 0.10f), set(Joint::RShoulderRoll, -0.10f);
  set(Joint::LElbowRoll, -0.10f), set(Joint::RElbowRoll, 0.10f);
  return q;
}

void MuJoCoBackend::placeOnGround(StartPose pose, double yaw, double roll, double pitch) {
  mjModel* m = impl_->m;
  mjData* d = impl_->d;
  // Orientation: standing, the left sole flat on the ground; lying, the torso pitched by +-90 deg.
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  d->qpos[0] = d->qpos[1] = d->qpos[2] = 0;
  d->qpos[3] = 1, d->qpos[4] = d->qpos[5] = d->qpos[6] = 0;
  mj_kinematics(m, d);
  if (pose == StartPose::Standing) {
    Eigen::Matrix3d sole;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) sole(i, j) = d->geom_xmat[9 * impl_->lsole + 3 * i + j];
    r = sole.transpose();
  } else {
    r = Eigen::AngleAxisd(pose == StartPose::LyingFront ? kPi / 2 : -kPi / 2, Eigen::Vector3d::UnitY())
            .toRotationMatrix();
  }
  r = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * r *
      Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()).toRotationMatrix() *
      Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const auto q = quatFromRotation(r);
  for (int i = 0; i < 4; ++i) d->qpos[3 + i] = q[static_cast<std::size_t>(i)];
  mj_kinematics(m, d);
  // Lowest point of the robot's geoms (boxes by their corners, spheres and capsules by their radius).
  double minZ = std::numeric_limits<double>::infinity();
  Eigen::Vector2d centre(0, 0);
  for (int g = 0; g < m->ngeom; ++g) {
    if (g == impl_->floor || (impl_->ball >= 0 && m->geom_bodyid[g] == impl_->ball)) continue;
    const double* p = d->geom_xpos + 3 * g;
    const double* x = d->geom_xmat + 9 * g;
    const double* s = m->geom_size + 3 * g;
    if (m->geom_type[g] == mjGEOM_BOX) {
      for (int c = 0; c < 8; ++c) {
        const double sx = (c & 1) ? s[0] : -s[0], sy = (c & 2) ? s[1] : -s[1], sz = (c & 4) ? s[2] : -s[2];
        minZ = std::min(minZ, p[2] + x[6] * sx + x[7] * sy + x[8] * sz);
      }
    } else if (m->geom_type[g] == mjGEOM_SPHERE) {
      minZ = std::min(minZ, p[2] - s[0]);
    } else if (m->geom_type[g] == mjGEOM_CAPSULE) {
      // Axis along the geom's z, half length s[1].
      minZ = std::min(minZ, p[2] - std::fabs(x[8]) * s[1] - s[0]);
    }
  }
  if (pose == StartPose::Standing) {
    centre = 0.5 * (Eigen::Vector2d(d->geom_xpos[3 * impl_->lsole], d->geom_xpos[3 * impl_->lsole + 1]) +
                    Eigen::Vector2d(d->geom_xpos[3 * impl_->rsole], d->geom_xpos[3 * impl_->rsole + 1]));
  } else {
    centre = Eigen::Vector2d(d->subtree_com[3 * impl_->torso], d->subtree_com[3 * impl_->torso + 1]);
  }
  d->qpos[0] = -centre.x();
  d->qpos[1] = -centre.y();
  d->qpos[2] = -minZ + (pose == StartPose::Standing ? 0.0002 : 0.005);
}

void MuJoCoBackend::reset(StartPose pose, const JointVector& q, float stiffness) { reset(pose, q, stiffness, 0, 0, 0); }

void MuJoCoBackend::reset(StartPose pose, const JointVector& qIn, float stiffness, double yaw, double roll,
                          double pitch) {
  if (!std::isfinite(yaw) || !std::isfinite(roll) || !std::isfinite(pitch))
    throw std::invalid_argument("MuJoCoBackend::reset: non-finite orientation offset");
  mjModel* m = impl_->m;
  mjData* d = impl_->d;
  mj_resetData(m, d);
  JointVector q{};
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const float v = std::isfinite(qIn[i]) ? qIn[i] : 0.0f;
    q[i] = std::clamp(v, min_[i], max_[i]);
  }
  q[index(Joint::RHipYawPitch)] = q[index(Joint::LHipYawPitch)];
  for (std::size_t i = 0; i < kJointCount; ++i) d->qpos[impl_->qadr[i]] = q[i];
  placeOnGround(pose, yaw, roll, pitch);
  mj_forward(m, d);
  stiffness = std::clamp(std::isfinite(stiffness) ? stiffness : 0.0f, 0.0f, 1.0f);
  JointVector s{};
  s.fill(stiffness);
  impl_->pushUntil = -1;
  impl_->unstable = false;
  impl_->heat.fill(0.0);  // cold motors
  // Settle with the servos holding q (the timelines restart afterwards). The clock keeps running
  // across resets (a robot's clock never goes back), and settling takes no clock time.
  if (!started_) now_us_ = opt_.start_us, started_ = true;
  resetTimelines(now_us_, q, s);
  const auto settleSteps = static_cast<std::int64_t>(std::llround(opt_.settle_s * 1e6)) / impl_->step_us;
  for (std::int64_t k = 0; k < settleSteps; ++k) step(now_us_);
  impl_->timeOffset = d->time;
  impl_->heat.fill(0.0);
  resetTimelines(now_us_, q, s);
  target_ = q;
  stiffness_ = s;
  maxViolation_ = 0;
  maxViolationJoint_ = -1;
  charge_ = 1.0;
  impl_->prevComTime = -1;
  impl_->comVel.setZero();
}

double MuJoCoBackend::torqueLimit(Joint j) const {
  std::size_t i = index(j);
  if (j == Joint::RHipYawPitch) i = index(Joint::LHipYawPitch);
  const double hmax = impl_->heatMax[i];
  if (!(hmax > 0)) return impl_->effort[i];
  // Full peak until three quarters of the budget are spent, then linearly down to the rated torque.
  const double f = std::clamp((hmax - impl_->heat[i]) / (0.25 * hmax), 0.0, 1.0);
  return impl_->effort[i] + (impl_->peak[i] - impl_->effort[i]) * f;
}

void MuJoCoBackend::push(const Eigen::Vector3d& force_N, double duration_s) {
  if (!force_N.allFinite() || !std::isfinite(duration_s) || duration_s < 0)
    throw std::invalid_argument("MuJoCoBackend::push: non-finite force or negative duration");
  impl_->pushForce = force_N;
  impl_->pushUntil = impl_->d->time + duration_s;
}

void MuJoCoBackend::step(std::int64_t t_us) {
  mjModel* m = impl_->m;
  mjData* d = impl_->d;
  targetsAt(t_us, target_, stiffness_);
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const double tq = target_[i];
    double excess = 0;
    if (tq < min_[i]) excess = min_[i] - tq;
    if (tq > max_[i]) excess = tq - max_[i];
    if (excess > maxViolation_) maxViolation_ = excess, maxViolationJoint_ = static_cast<int>(i);
    const int a = impl_->act[i];
    if (a < 0) continue;
    const float s = std::isfinite(stiffness_[i]) ? std::clamp(stiffness_[i], 0.0f, 1.0f) : 0.0f;
    mjtNum* gain = m->actuator_gainprm + a * mjNGAIN;
    mjtNum* bias = m->actuator_biasprm + a * mjNBIAS;
    if (s < kOffStiffness) {
      gain[0] = 0, bias[1] = 0, bias[2] = 0;
      d->ctrl[a] = 0;
      continue;
    }
    gain[0] = impl_->kp[i], bias[1] = -impl_->kp[i], bias[2] = -impl_->kv[i];
    const double limit = s * torqueLimit(static_cast<Joint>(i));
    m->actuator_forcerange[2 * a] = -limit;
    m->actuator_forcerange[2 * a + 1] = limit;
    const double q = d->qpos[impl_->qadr[i]];
    const double goal = std::clamp(tq, static_cast<double>(min_[i]), static_cast<double>(max_[i]));
    // The drive saturates (full voltage) at stall torque: clip the error there.
    const double eMax = impl_->stall[i] / impl_->kp[i];
    d->ctrl[a] = q + std::clamp(goal - q, -eMax, eMax);
  }
  mjtNum* xf = d->xfrc_applied + 6 * impl_->torso;
  const bool pushing = d->time < impl_->pushUntil;
  for (int k = 0; k < 3; ++k) xf[k] = pushing ? impl_->pushForce[k] : 0.0;
  mj_step(m, d);
  // The thermal budget: I^2 t above the rated torque drains it, below it refills.
  const double ts = m->opt.timestep;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const int a = impl_->act[i];
    if (a < 0 || !(impl_->heatMax[i] > 0)) continue;
    const double r = d->actuator_force[a] / impl_->effort[i];
    impl_->heat[i] = std::clamp(impl_->heat[i] + (r * r - 1.0) * ts, 0.0, impl_->heatMax[i]);
  }
  if (d->warning[mjWARN_BADQACC].number > 0 && !impl_->unstable) {
    impl_->unstable = true;
    lastError_ = "MuJoCo: the simulation became unstable (bad acceleration) at t = " + std::to_string(d->time) + " s";
  }
}

dcm::CycleStatus MuJoCoBackend::cycle(dcm::SensorFrame& out, int) {
  const mjModel* m = impl_->m;
  const mjData* d = impl_->d;
  const std::int64_t n = opt_.period_us / impl_->step_us;
  for (std::int64_t k = 1; k <= n; ++k) step(now_us_ + k * impl_->step_us);
  now_us_ += opt_.period_us;
  ++cycles_;
  const double dt = static_cast<double>(opt_.period_us) * 1e-6;

  out = dcm::SensorFrame{};
  out.timestamp_us = now_us_;
  out.cycle = cycles_;
  double currentSum = 0;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    // RHipYawPitch is the same motor (and encoder) as LHipYawPitch.
    const std::size_t e = (static_cast<Joint>(i) == Joint::RHipYawPitch) ? index(Joint::LHipYawPitch) : i;
    out.position[i] = static_cast<float>(d->sensordata[impl_->enc[e]]);
    const std::size_t src = (static_cast<Joint>(i) == Joint::RHipYawPitch) ? index(Joint::LHipYawPitch) : i;
    out.stiffness[i] = std::isfinite(stiffness_[src]) ? std::clamp(stiffness_[src], 0.0f, 1.0f) : 0.0f;
    const int a = impl_->act[src];
    // A proxy for the motor current: 1 A at the rated torque (not calibrated against a robot).
    const double tau = a >= 0 ? d->actuator_force[a] : 0.0;
    out.current[i] = a >= 0 ? static_cast<float>(std::fabs(tau) / impl_->effort[src]) : 0.0f;
    currentSum += out.current[i];
    out.temperature[i] = 35.0f;
  }
  for (int k = 0; k < 3; ++k) {
    out.accelerometer[static_cast<std::size_t>(k)] = static_cast<float>(d->sensordata[impl_->accel + k]);
    out.gyroscope[static_cast<std::size_t>(k)] = static_cast<float>(d->sensordata[impl_->gyro + k]);
  }
  const SimTruth t = truth();
  out.angles = {static_cast<float>(t.roll), static_cast<float>(t.pitch), static_cast<float>(t.yaw)};
  fsrForces(out.fsr);
  // Sonar: rays from the chest, 20 degrees to each side, in the torso's horizontal plane.
  for (int side = 0; side < 2; ++side) {
    const double yawS = side == 0 ? 0.35 : -0.35;
    const Eigen::Vector3d origin = t.torsoPos + t.torsoRot * Eigen::Vector3d(0.045, side == 0 ? 0.04 : -0.04, 0.06);
    const Eigen::Vector3d dir = t.torsoRot * Eigen::Vector3d(std::cos(yawS), std::sin(yawS), 0);
    int geom = -1;
    const mjtNum p[3] = {origin.x(), origin.y(), origin.z()}, v[3] = {dir.x(), dir.y(), dir.z()};
    double r = mj_ray(m, d, p, v, nullptr, 1, impl_->torso, &geom);
    if (r < 0 || r > kSonarMax) r = kSonarMax;
    r = std::max(r, kSonarMin);
    (side == 0 ? out.sonarLeft : out.sonarRight) = static_cast<float>(r);
  }
  out.touch = 0;
  const double drawn = 1.0 + currentSum;
  charge_ = std::max(0.0, charge_ - drawn * dt / (3600.0 * 2.15));
  out.batteryCharge = static_cast<float>(charge_);
  out.batteryCurrent = static_cast<float>(-drawn);
  out.batteryTemperature = 30.0f;
  // CoM velocity by differences between cycles (subtree velocities are not computed by mj_step).
  if (impl_->prevComTime >= 0 && d->time > impl_->prevComTime)
    impl_->comVel = (t.com - impl_->prevCom) / (d->time - impl_->prevComTime);
  impl_->prevCom = t.com;
  impl_->prevComTime = d->time;
  return impl_->unstable ? dcm::CycleStatus::Disconnected : dcm::CycleStatus::Ok;
}

void MuJoCoBackend::fsrForces(std::array<float, dcm::kFsrCount>& fsr) const {
  // An FSR measures the force perpendicular to the sole: each sole contact's force is projected on
  // the sole's normal and counted by the FSR whose quarter of the sole (its site) holds the contact.
  const mjModel* m = impl_->m;
  const mjData* d = impl_->d;
  fsr.fill(0.0f);
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (con.geom1 != impl_->floor && con.geom2 != impl_->floor) continue;  // a ball under the foot: not the floor
    const int g = (con.geom1 == impl_->lsole || con.geom1 == impl_->rsole)   ? con.geom1
                  : (con.geom2 == impl_->lsole || con.geom2 == impl_->rsole) ? con.geom2
                                                                             : -1;
    if (g < 0) continue;
    mjtNum f[6];
    mj_contactForce(m, d, c, f);
    // Contact frame rows (normal, tangents) in world coordinates: world force = frame^T f.
    Eigen::Vector3d fw(0, 0, 0);
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) fw[k] += con.frame[3 * r + k] * f[r];
    const int body = m->geom_bodyid[g];
    const double* bx = d->xmat + 9 * body;
    const Eigen::Vector3d rel(con.pos[0] - d->xpos[3 * body], con.pos[1] - d->xpos[3 * body + 1],
                              con.pos[2] - d->xpos[3 * body + 2]);
    // Body frame: local = R^T world (xmat is row-major R).
    Eigen::Vector3d local(0, 0, 0), flocal(0, 0, 0);
    for (int k = 0; k < 3; ++k)
      for (int r = 0; r < 3; ++r) local[k] += bx[3 * r + k] * rel[r], flocal[k] += bx[3 * r + k] * fw[r];
    const double normal = std::fabs(flocal.z());
    const std::size_t first = g == impl_->lsole ? 0 : 4;
    for (std::size_t k = first; k < first + 4; ++k) {
      const int site = impl_->fsr[k];
      const double* sp = m->site_pos + 3 * site;
      const double* ss = m->site_size + 3 * site;
      if (std::fabs(local.x() - sp[0]) <= ss[0] && std::fabs(local.y() - sp[1]) <= ss[1]) {
        fsr[k] += static_cast<float>(normal / kG);
        break;
      }
    }
  }
}

std::string MuJoCoBackend::floorContacts() const {
  const mjModel* m = impl_->m;
  const mjData* d = impl_->d;
  std::vector<int> seen;
  std::string out;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const int other = con.geom1 == impl_->floor ? con.geom2 : con.geom2 == impl_->floor ? con.geom1 : -1;
    if (other < 0 || std::find(seen.begin(), seen.end(), other) != seen.end()) continue;
    if (impl_->ball >= 0 && m->geom_bodyid[other] == impl_->ball) continue;  // not the robot
    seen.push_back(other);
    const char* n = mj_id2name(m, mjOBJ_GEOM, other);
    if (!out.empty()) out += ' ';
    out += n ? n : ("geom" + std::to_string(other));
  }
  return out;
}

SimTruth MuJoCoBackend::truth() const {
  const mjModel* m = impl_->m;
  const mjData* d = impl_->d;
  SimTruth t;
  t.time_s = d->time - impl_->timeOffset;
  const int b = impl_->torso;
  t.com = Eigen::Vector3d(d->subtree_com[3 * b], d->subtree_com[3 * b + 1], d->subtree_com[3 * b + 2]);
  t.comVel = impl_->comVel;
  t.torsoPos = Eigen::Vector3d(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t.torsoRot(i, j) = d->xmat[9 * b + 3 * i + j];
  const Eigen::Matrix3d& r = t.torsoRot;
  t.pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  t.roll = std::atan2(r(2, 1), r(2, 2));
  t.yaw = std::atan2(r(1, 0), r(0, 0));
  double fz = 0, mx = 0, my = 0;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    int other = -1;
    if (con.geom1 == impl_->floor) other = con.geom2;
    if (con.geom2 == impl_->floor) other = con.geom1;
    if (other < 0 || (impl_->ball >= 0 && m->geom_bodyid[other] == impl_->ball)) continue;
    mjtNum f[6];
    mj_contactForce(m, d, c, f);
    const double fn = f[0] * std::fabs(con.frame[2]);  // normal force's vertical part
    fz += fn;
    mx += fn * con.pos[0];
    my += fn * con.pos[1];
    if (fn <= 0) continue;
    if (other == impl_->lsole)
      t.leftFootContact = true;
    else if (other == impl_->rsole)
      t.rightFootContact = true;
    else
      t.otherContact = true;
  }
  t.normalForce_N = fz;
  if (impl_->ball >= 0) {
    t.hasBall = true;
    t.ballPos = Eigen::Vector3d(d->qpos[impl_->ballQpos], d->qpos[impl_->ballQpos + 1], d->qpos[impl_->ballQpos + 2]);
    t.ballVel = Eigen::Vector3d(d->qvel[impl_->ballDof], d->qvel[impl_->ballDof + 1], d->qvel[impl_->ballDof + 2]);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  t.cop = fz > 1e-6 ? Eigen::Vector2d(mx / fz, my / fz) : Eigen::Vector2d(nan, nan);
  for (int side = 0; side < 2; ++side) {
    const int g = side == 0 ? impl_->lsole : impl_->rsole;
    const double* p = d->geom_xpos + 3 * g;
    const double* x = d->geom_xmat + 9 * g;
    const double* s = m->geom_size + 3 * g;
    static const int kSigns[4][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
    for (int c = 0; c < 4; ++c) {
      const double sx = kSigns[c][0] * s[0], sy = kSigns[c][1] * s[1], sz = -s[2];
      t.soleCorners[static_cast<std::size_t>(4 * side + c)] =
          Eigen::Vector2d(p[0] + x[0] * sx + x[1] * sy + x[2] * sz, p[1] + x[3] * sx + x[4] * sy + x[5] * sz);
    }
  }
  return t;
}

}  // namespace naomo::sim
