#include "naomo/motion/walk_engine.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "naomo/kinematics/balance.h"
#include "naomo/kinematics/ik.h"

namespace naomo::motion {

namespace {
constexpr double kPi = 3.14159265358979323846;
double wrapAngle(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}
double smooth(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3 - 2 * s);
}
Pose2 lerp(const Pose2& a, const Pose2& b, double s) {
  return {a.x + (b.x - a.x) * s, a.y + (b.y - a.y) * s, wrapAngle(a.theta + wrapAngle(b.theta - a.theta) * s)};
}
Eigen::Isometry3d soleIso(const Pose2& p, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.x, p.y, z);
  t.linear() = Eigen::AngleAxisd(p.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}
double moveToward(double v, double target, double maxDelta) {
  if (target > v + maxDelta) return v + maxDelta;
  if (target < v - maxDelta) return v - maxDelta;
  return target;
}
}  // namespace

Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrapAngle(a.theta + b.theta)};
}

Pose2 relative(const Pose2& from, const Pose2& to) {
  const double c = std::cos(from.theta), s = std::sin(from.theta);
  const double dx = to.x - from.x, dy = to.y - from.y;
  return {c * dx + s * dy, -s * dx + c * dy, wrapAngle(to.theta - from.theta)};
}

// ---------------------------------------------------------------------------------------------
void PreviewController::design(double dt, double zc, std::size_t horizon, double q, double r) {
  if (!(dt > 0) || !(zc > 0) || horizon < 2 || !(q > 0) || !(r > 0))
    throw std::invalid_argument("PreviewController::design: dt, zc, q, r must be positive and horizon >= 2");
  A_ << 1, dt, dt * dt / 2, 0, 1, dt, 0, 0, 1;
  B_ << dt * dt * dt / 6, dt * dt / 2, dt;
  C_ << 1, 0, -zc / kGravity;
  // Augmented system (Katayama et al.): state (accumulated error, x).
  Eigen::Matrix4d At = Eigen::Matrix4d::Zero();
  At(0, 0) = 1;
  At.block<1, 3>(0, 1) = C_.transpose() * A_;
  At.block<3, 3>(1, 1) = A_;
  Eigen::Vector4d Bt;
  Bt(0) = C_.dot(B_);
  Bt.tail<3>() = B_;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = q;
  Eigen::Matrix4d P = Q;
  for (int it = 0; it < 20000; ++it) {
    const double s = r + Bt.dot(P * Bt);
    const Eigen::Matrix4d Pn = At.transpose() * P * At - (At.transpose() * P * Bt) * (Bt.transpose() * P * At) / s + Q;
    const double change = (Pn - P).cwiseAbs().maxCoeff();
    P = Pn;
    if (change < 1e-12 * std::max(1.0, P.cwiseAbs().maxCoeff())) break;
  }
  const double s = r + Bt.dot(P * Bt);
  const Eigen::RowVector4d K = (Bt.transpose() * P * At) / s;
  gi_ = K(0);
  gx_ = K.tail<3>();
  const Eigen::Matrix4d Ac = At - Bt * K;
  Eigen::Vector4d X = P * Eigen::Vector4d::UnitX();
  gd_.assign(horizon, 0.0);
  for (std::size_t j = 0; j < horizon; ++j) {
    gd_[j] = -Bt.dot(X) / s;
    X = Ac.transpose() * X;
  }
}

double PreviewController::step(Eigen::Vector3d& x, double& e, const double* ref) const {
  e += C_.dot(x) - ref[0];
  double u = -gi_ * e - gx_.dot(x);
  for (std::size_t j = 0; j < gd_.size(); ++j) u -= gd_[j] * ref[j + 1];
  x = A_ * x + B_ * u;
  return C_.dot(x);
}

// ---------------------------------------------------------------------------------------------
WalkEngine::WalkEngine(const Kinematics& kin, const WalkParameters& p, double dt) : kin_(kin), p_(p), dt_(dt) {
  if (!(dt > 0) || !(p.stepDuration > 2 * dt) || !(p.doubleSupportRatio >= 0 && p.doubleSupportRatio < 0.9) ||
      !(p.hipHeight > 0.1 && p.hipHeight < 0.26) || !(p.footSeparation > 0.05) || !(p.previewTime > 0.2) ||
      p.comIterations < 0 || p.comIterations > 4)
    throw std::invalid_argument(
        "WalkEngine: parameters out of range (stepDuration > 2 cycles, doubleSupportRatio "
        "0..0.9, hipHeight 0.1..0.26 m, footSeparation > 0.05 m, previewTime > 0.2 s, comIterations 0..4)");
  stepCycles_ = std::max(3, static_cast<int>(std::lround(p.stepDuration / dt)));
  dsCycles_ = std::clamp(static_cast<int>(std::lround(p.stepDuration * p.doubleSupportRatio / dt)), 0, stepCycles_ - 2);
  hipZ_ = -kin_.model().joint("LHipYawPitch").origin.translation().z();
  buildMassTree();
  // CoM of the stand pose in the torso frame (feet below the hips, torso pitched by torsoPitch): the
  // first guess of the torso's offset, refined every cycle by solveBody.
  comInTorso_ = comOf(standPose());
  comInTorso_ = comOf(standPose());
  zc_ = p_.hipHeight + hipZ_ + comInTorso_.z();
  const std::size_t n = static_cast<std::size_t>(std::lround(p.previewTime / dt));
  preview_.design(dt, zc_, n, p.qWeight, p.rWeight);
  refX_.assign(n + 1, 0.0);
  refY_.assign(n + 1, 0.0);
  reset();
}

JointVector WalkEngine::standPose() const {
  JointVector q{};
  q[index(Joint::LShoulderPitch)] = 1.45f;
  q[index(Joint::LShoulderRoll)] = 0.20f;
  q[index(Joint::LElbowYaw)] = -1.2f;
  q[index(Joint::LElbowRoll)] = -0.45f;
  q[index(Joint::RShoulderPitch)] = 1.45f;
  q[index(Joint::RShoulderRoll)] = -0.20f;
  q[index(Joint::RElbowYaw)] = 1.2f;
  q[index(Joint::RElbowRoll)] = 0.45f;
  Eigen::Isometry3d torso = Eigen::Isometry3d::Identity();
  torso.linear() = Eigen::AngleAxisd(p_.torsoPitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d off = torso.linear() * Eigen::Vector3d(comInTorso_.x() + p_.comOffsetX, comInTorso_.y(), 0);
  torso.translation() = Eigen::Vector3d(p_.zmpOffsetX - off.x(), -off.y(), p_.hipHeight + hipZ_);
  solveBody(torso, soleIso({0, p_.footSeparation / 2, 0}, 0), soleIso({0, -p_.footSeparation / 2, 0}, 0),
            Eigen::Vector2d(p_.zmpOffsetX - p_.comOffsetX, 0), p_.comTracking ? 4 : 0, q);
  return q;
}

void WalkEngine::buildMassTree() {
  const RobotModel& m = kin_.model();
  const auto& links = m.links();
  const auto& joints = m.joints();
  auto linkIndex = [&](const std::string& name) {
    for (std::size_t i = 0; i < links.size(); ++i)
      if (links[i].name == name) return static_cast<int>(i);
    return -1;
  };
  const int root = linkIndex(m.root());
  if (root < 0) throw std::invalid_argument("WalkEngine: the model's root link '" + m.root() + "' has no entry");
  // Parents before children: joints whose parent link is already placed, until none is left.
  std::vector<int> nodeOfLink(links.size(), -2);  // -2: not reached, -1: the root
  nodeOfLink[static_cast<std::size_t>(root)] = -1;
  std::vector<MassNode> tree;
  std::vector<bool> used(joints.size(), false);
  for (bool added = true; added;) {
    added = false;
    for (std::size_t j = 0; j < joints.size(); ++j) {
      if (used[j]) continue;
      const int pl = linkIndex(joints[j].parent), cl = linkIndex(joints[j].child);
      if (pl < 0 || cl < 0 || nodeOfLink[static_cast<std::size_t>(pl)] == -2) continue;
      used[j] = true;
      added = true;
      MassNode n;
      n.parent = nodeOfLink[static_cast<std::size_t>(pl)];
      n.R = joints[j].origin.linear();
      n.p = joints[j].origin.translation();
      n.axis = joints[j].axis;
      const auto jv = jointFromName(joints[j].name);
      n.joint = (!joints[j].fixed && jv) ? static_cast<int>(index(*jv)) : -1;
      n.mass = links[static_cast<std::size_t>(cl)].mass;
      n.com = links[static_cast<std::size_t>(cl)].com;
      nodeOfLink[static_cast<std::size_t>(cl)] = static_cast<int>(tree.size());
      tree.push_back(n);
    }
  }
  // Keep the links with mass and their ancestors.
  std::vector<bool> keep(tree.size(), false);
  for (std::size_t i = tree.size(); i-- > 0;) {
    if (tree[i].mass > 0) keep[i] = true;
    if (keep[i] && tree[i].parent >= 0) keep[static_cast<std::size_t>(tree[i].parent)] = true;
  }
  std::vector<int> remap(tree.size(), -1);
  massTree_.clear();
  totalMass_ = links[static_cast<std::size_t>(root)].mass;
  rootMassMoment_ = links[static_cast<std::size_t>(root)].mass * links[static_cast<std::size_t>(root)].com;
  for (std::size_t i = 0; i < tree.size(); ++i) {
    if (!keep[i]) continue;
    MassNode n = tree[i];
    n.parent = n.parent >= 0 ? remap[static_cast<std::size_t>(n.parent)] : -1;
    remap[i] = static_cast<int>(massTree_.size());
    massTree_.push_back(n);
    totalMass_ += n.mass;
  }
  if (massTree_.size() > kMaxMassNodes || !(totalMass_ > 0))
    throw std::invalid_argument("WalkEngine: the model has " + std::to_string(massTree_.size()) +
                                " links with mass (at most " + std::to_string(kMaxMassNodes) +
                                ") and a total mass of " + std::to_string(totalMass_) + " kg (must be positive)");
}

Eigen::Vector3d WalkEngine::comOf(const JointVector& q) const {
  std::array<Eigen::Matrix3d, kMaxMassNodes> R;
  std::array<Eigen::Vector3d, kMaxMassNodes> P;
  Eigen::Vector3d sum = rootMassMoment_;
  for (std::size_t i = 0; i < massTree_.size(); ++i) {
    const MassNode& n = massTree_[i];
    Eigen::Matrix3d rl = n.R;
    if (n.joint >= 0)
      rl = rl * Eigen::AngleAxisd(static_cast<double>(q[static_cast<std::size_t>(n.joint)]), n.axis).toRotationMatrix();
    if (n.parent < 0) {
      R[i] = rl;
      P[i] = n.p;
    } else {
      const std::size_t pi = static_cast<std::size_t>(n.parent);
      R[i] = R[pi] * rl;
      P[i] = P[pi] + R[pi] * n.p;
    }
    sum += n.mass * (P[i] + R[i] * n.com);
  }
  return sum / totalMass_;
}

bool WalkEngine::solveBody(Eigen::Isometry3d& torso, const Eigen::Isometry3d& leftSole,
                           const Eigen::Isometry3d& rightSole, const Eigen::Vector2d& comXY, int iterations,
                           JointVector& q) const {
  bool ok = legJoints(torso, leftSole, rightSole, q);
  for (int it = 0; it < iterations; ++it) {
    const Eigen::Vector3d c = torso * comOf(q);
    torso.translation().x() += comXY.x() - c.x();
    torso.translation().y() += comXY.y() - c.y();
    ok = legJoints(torso, leftSole, rightSole, q);
  }
  return ok;
}

void WalkEngine::reset() {
  state_ = WalkState{};
  state_.leftFoot = {0, p_.footSeparation / 2, 0};
  state_.rightFoot = {0, -p_.footSeparation / 2, 0};
  cx_ = Eigen::Vector3d(p_.zmpOffsetX, 0, 0);
  cy_ = Eigen::Vector3d(0, 0, 0);
  ex_ = ey_ = 0;
  planCount_ = 0;
  cycleInStep_ = 0;
  inStep_ = false;
  restCycles_ = 1 << 20;
  target_ = vel_ = Velocity{};
  restFrom_ = Eigen::Vector2d(p_.zmpOffsetX, 0);
  std::fill(refX_.begin(), refX_.end(), p_.zmpOffsetX);
  std::fill(refY_.begin(), refY_.end(), 0.0);
  state_.com = Eigen::Vector2d(p_.zmpOffsetX, 0);
  comCorrX_ = comCorrY_ = 0;  // comInTorso_ is the stand pose's own CoM: no correction at rest
  const Eigen::Isometry3d t0 = torsoGuess();
  torsoR_ = t0.linear();
  torsoP_ = t0.translation();
}

Eigen::Vector2d WalkEngine::footCentre(const Pose2& sole) const {
  const Pose2 c = compose(sole, {p_.zmpOffsetX, 0, 0});
  return {c.x, c.y};
}

Velocity WalkEngine::accelerated(const Velocity& v) const {
  return {moveToward(v.vx, target_.vx, p_.maxAccX * dt_), moveToward(v.vy, target_.vy, p_.maxAccY * dt_),
          moveToward(v.omega, target_.omega, p_.maxAccOmega * dt_)};
}

void WalkEngine::advanceVelocity() { vel_ = accelerated(vel_); }

namespace {
bool isZero(const Velocity& v) { return v.vx == 0 && v.vy == 0 && v.omega == 0; }
}  // namespace

WalkEngine::Step WalkEngine::nextStep(const Step& prev, const Velocity& v) const {
  Step s;
  s.leftSwing = !prev.leftSwing;
  s.support = prev.swingTo;
  s.swingFrom = prev.support;
  s.zmpFrom = footCentre(prev.support);
  s.first = false;
  const double T = stepCycles_ * dt_;
  const double side = s.leftSwing ? 1.0 : -1.0;  // the swing foot's side
  // Centre between the feet as seen from the support foot.
  const Pose2 centre = compose(s.support, {0, side * p_.footSeparation / 2, 0});
  if (isZero(v) && isZero(target_)) {
    s.closing = true;
    s.swingTo = compose(centre, {0, side * p_.footSeparation / 2, 0});
    return s;
  }
  s.closing = false;
  const double dx = v.vx * T;
  // Sideways and turning: the leading foot steps twice as far, the other one closes.
  const double dy = (v.vy * side > 0) ? 2 * v.vy * T : 0.0;
  const double dth = (v.omega * side > 0) ? 2 * v.omega * T : 0.0;
  s.swingTo = compose(compose(centre, {dx, dy, dth}), {0, side * p_.footSeparation / 2, 0});
  return s;
}

void WalkEngine::planFuture() {
  // plan_[0] is the step in execution (when inStep_); the rest follow from the current velocity.
  const int horizon = static_cast<int>(refX_.size());
  int covered = inStep_ ? (plan_[0].first ? startCycles() : dsCycles_) + stepCycles_ - dsCycles_ - cycleInStep_ : 0;
  planCount_ = inStep_ ? 1 : 0;
  if (!inStep_) return;
  // The velocity each step will start with: the previous step ends in the cycle covered - 1 cycles from
  // now, when vel_ has moved toward the target that many times (the same steps as advanceVelocity, so
  // the plan and the execution agree to the bit). A change of the command, a stop above all, so shows
  // in the preview at once rather than when the step starts.
  Velocity v = vel_;
  int advanced = 0;
  while (planCount_ < kPlanSize && covered < horizon && !plan_[planCount_ - 1].closing) {
    const Step& prev = plan_[planCount_ - 1];
    for (; advanced < covered - 1; ++advanced) v = accelerated(v);
    Step s = nextStep(prev, v);
    // Already side by side after prev: nothing more to do.
    if (s.closing) {
      const Pose2 rel = relative(s.swingFrom, s.swingTo);
      if (std::fabs(rel.x) < 1e-4 && std::fabs(rel.y) < 1e-4 && std::fabs(rel.theta) < 1e-4) break;
    }
    plan_[planCount_++] = s;
    covered += stepCycles_;
  }
}

int WalkEngine::startCycles() const { return std::max(dsCycles_, 2 * stepCycles_); }

void WalkEngine::fillReference() {
  const std::size_t n = refX_.size();
  std::size_t j = 0;
  int offset = cycleInStep_;
  Eigen::Vector2d last = restFrom_;
  Pose2 a = state_.leftFoot, b = state_.rightFoot;
  if (inStep_) {
    for (std::size_t k = 0; k < planCount_ && j < n; ++k) {
      const Step& s = plan_[k];
      const int ds = s.first ? startCycles() : dsCycles_;
      const int total = ds + (stepCycles_ - dsCycles_);
      const Eigen::Vector2d to = footCentre(s.support);
      for (int c = offset; c < total && j < n; ++c, ++j) {
        // The first step holds the ZMP for half its double support (so the preview sees the shift
        // coming), then shifts it; later steps shift it over the whole double support.
        const int hold = s.first ? ds / 2 : 0;
        const double u = c < hold ? 0.0 : static_cast<double>(c + 1 - hold) / (ds + 1 - hold);
        const Eigen::Vector2d z = c < ds ? Eigen::Vector2d(s.zmpFrom + (to - s.zmpFrom) * u) : to;
        refX_[j] = z.x();
        refY_[j] = z.y();
      }
      offset = 0;
      last = to;
      a = s.support;
      b = s.swingTo;
    }
  }
  // After the plan: at rest, the ZMP moves to the midpoint of the feet.
  const Eigen::Vector2d fa = footCentre(a), fb = footCentre(b);
  const Eigen::Vector2d mid = 0.5 * (fa + fb);
  const int restTransition = std::max(2, startCycles());
  int rc = inStep_ ? 0 : restCycles_;
  for (; j < n; ++j, ++rc) {
    const double s = std::min(1.0, static_cast<double>(rc + 1) / restTransition);
    const Eigen::Vector2d z = last + (mid - last) * s;
    refX_[j] = z.x();
    refY_[j] = z.y();
  }
}

void WalkEngine::step(JointVector& q, double gyroX, double gyroY) {
  advanceVelocity();
  if (!inStep_ && !(isZero(target_) && isZero(vel_))) {
    // Start walking: the leading foot (sideways or turning) first, else the left.
    Step s;
    const bool rightFirst = (target_.vy < 0) || (target_.vy == 0 && target_.omega < 0);
    Step prev;  // a virtual previous step whose swing foot landed as the new support
    prev.leftSwing = rightFirst;
    prev.support = rightFirst ? state_.rightFoot : state_.leftFoot;
    prev.swingTo = rightFirst ? state_.leftFoot : state_.rightFoot;
    s = nextStep(prev, vel_.vx == 0 && vel_.vy == 0 && vel_.omega == 0 ? Velocity{1e-9, 0, 0} : vel_);
    s.first = true;
    s.closing = false;
    s.zmpFrom = Eigen::Vector2d(refX_[0], refY_[0]);
    if (restCycles_ == (1 << 20)) s.zmpFrom = 0.5 * (footCentre(state_.leftFoot) + footCentre(state_.rightFoot));
    plan_[0] = s;
    inStep_ = true;
    cycleInStep_ = 0;
  }
  planFuture();
  fillReference();
  const double zx = preview_.step(cx_, ex_, refX_.data());
  const double zy = preview_.step(cy_, ey_, refY_.data());

  // Feet.
  double lift = 0;
  bool leftSupport = true, rightSupport = true;
  double phase = 0;
  if (inStep_) {
    Step& s = plan_[0];
    const int ds = s.first ? startCycles() : dsCycles_;
    const int ss = stepCycles_ - dsCycles_;
    const int c = cycleInStep_ + 1;  // the instant at the end of this cycle
    phase = static_cast<double>(c) / (ds + ss);
    Pose2 swing = s.swingFrom;
    if (c > ds) {
      const double u = static_cast<double>(c - ds) / ss;
      swing = lerp(s.swingFrom, s.swingTo, smooth(u));
      lift = p_.stepHeight * 0.5 * (1 - std::cos(2 * kPi * u));
      if (c < ds + ss) (s.leftSwing ? leftSupport : rightSupport) = false;
    }
    (s.leftSwing ? state_.leftFoot : state_.rightFoot) = swing;
    (s.leftSwing ? state_.rightFoot : state_.leftFoot) = s.support;
    if (++cycleInStep_ >= ds + ss) {
      const Step done = s;
      (done.leftSwing ? state_.leftFoot : state_.rightFoot) = done.swingTo;
      ++state_.steps;
      bool more = false;
      if (!done.closing) {
        const Step next = nextStep(done, vel_);
        const Pose2 rel = relative(next.swingFrom, next.swingTo);
        const bool sideBySide =
            next.closing && std::fabs(rel.x) < 1e-4 && std::fabs(rel.y) < 1e-4 && std::fabs(rel.theta) < 1e-4;
        if (!sideBySide) {
          plan_[0] = next;
          cycleInStep_ = 0;
          more = true;
        }
      }
      if (!more) {
        inStep_ = false;
        restCycles_ = 0;
        restFrom_ = footCentre(done.support);
      }
    }
  } else if (restCycles_ < (1 << 20)) {
    ++restCycles_;
  }
  state_.leftSupport = leftSupport;
  state_.rightSupport = rightSupport;
  state_.swingHeight = lift;
  state_.phase = phase;
  state_.com = Eigen::Vector2d(cx_(0), cy_(0));
  state_.comVel = Eigen::Vector2d(cx_(1), cy_(1));
  state_.zmp = Eigen::Vector2d(zx, zy);
  state_.zmpRef = Eigen::Vector2d(refX_[0], refY_[0]);
  state_.velocity = vel_;
  const Pose2 mid = lerp(state_.leftFoot, state_.rightFoot, 0.5);
  state_.odometry = mid;
  state_.walking = inStep_ || restCycles_ < stepCycles_ + startCycles() ||
                   (state_.com - state_.zmpRef).norm() > 0.003 || state_.comVel.norm() > 0.01;

  // Legs through the IK.
  const bool leftSwinging = inStep_ && !leftSupport;
  Eigen::Isometry3d torso = torsoGuess();
  const Eigen::Isometry3d l = soleIso(state_.leftFoot, leftSwinging ? lift : 0.0);
  const Eigen::Isometry3d r = soleIso(state_.rightFoot, (inStep_ && !rightSupport) ? lift : 0.0);
  const double yaw = lerp(state_.leftFoot, state_.rightFoot, 0.5).theta;
  const Eigen::Vector2d comXY = state_.com - p_.comOffsetX * Eigen::Vector2d(std::cos(yaw) * std::cos(p_.torsoPitch),
                                                                             std::sin(yaw) * std::cos(p_.torsoPitch));
  if (p_.comTracking) {
    // Start from the correction of the last cycle (it changes by about a millimetre per cycle), refine it
    // comIterations times, and carry the remaining error over to the next cycle.
    const double c = std::cos(yaw), sn = std::sin(yaw);
    torso.translation().x() += c * comCorrX_ - sn * comCorrY_;
    torso.translation().y() += sn * comCorrX_ + c * comCorrY_;
    state_.ikReachable = solveBody(torso, l, r, comXY, p_.comIterations, q);
    const Eigen::Vector3d com = torso * comOf(q);
    const Eigen::Vector3d guess = torsoGuess().translation();
    const double ex = torso.translation().x() - guess.x() + comXY.x() - com.x();
    const double ey = torso.translation().y() - guess.y() + comXY.y() - com.y();
    comCorrX_ = c * ex + sn * ey;
    comCorrY_ = -sn * ex + c * ey;
  } else {
    state_.ikReachable = legJoints(torso, l, r, q);
  }
  torsoR_ = torso.linear();
  torsoP_ = torso.translation();
  // Gyro feedback at the ankles (damps the torso's pitch and roll rates).
  const float dp = static_cast<float>(p_.gyroPitchGain * gyroY), dr = static_cast<float>(p_.gyroRollGain * gyroX);
  q[index(Joint::LAnklePitch)] += dp;
  q[index(Joint::RAnklePitch)] += dp;
  q[index(Joint::LAnkleRoll)] += dr;
  q[index(Joint::RAnkleRoll)] += dr;
  // Arm swing against the feet.
  if (p_.armSwing != 0) {
    const Pose2 lr = relative(state_.odometry, state_.leftFoot), rr = relative(state_.odometry, state_.rightFoot);
    q[index(Joint::LShoulderPitch)] = static_cast<float>(1.45 + p_.armSwing * rr.x);
    q[index(Joint::RShoulderPitch)] = static_cast<float>(1.45 + p_.armSwing * lr.x);
  }
}

Eigen::Isometry3d WalkEngine::torsoGuess() const {
  const double yaw = lerp(state_.leftFoot, state_.rightFoot, 0.5).theta;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() =
      (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p_.torsoPitch, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  const Eigen::Vector3d comOff = t.linear() * Eigen::Vector3d(comInTorso_.x() + p_.comOffsetX, comInTorso_.y(), 0);
  t.translation() = Eigen::Vector3d(state_.com.x() - comOff.x(), state_.com.y() - comOff.y(), p_.hipHeight + hipZ_);
  return t;
}

bool WalkEngine::legJoints(const Eigen::Isometry3d& torso, const Eigen::Isometry3d& leftSole,
                           const Eigen::Isometry3d& rightSole, JointVector& q) const {
  const Eigen::Isometry3d inv = torso.inverse();
  const LegsIkResult r = solveLegs(kin_, inv * leftSole, inv * rightSole, 0.5);
  const auto& lj = chainJoints(Chain::LLeg);
  const auto& rj = chainJoints(Chain::RLeg);
  for (std::size_t i = 0; i < 6; ++i) {
    q[index(lj[i])] = static_cast<float>(r.left.q[i]);
    q[index(rj[i])] = static_cast<float>(r.right.q[i]);
  }
  q[index(Joint::LHipYawPitch)] = q[index(Joint::RHipYawPitch)] = static_cast<float>(r.hipYawPitch);
  return r.left.positionError < 1e-3 && r.right.positionError < 1e-3;
}

}  // namespace naomo::motion
