#include "naomo/kinematics/ik.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace naomo {

namespace {

Eigen::Matrix3d rotX(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d rotY(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d rotZ(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

Eigen::Vector3d rotationVector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(r).normalized());
  return aa.angle() * aa.axis();
}

void requireFinite(const Eigen::Isometry3d& t, const char* what) {
  if (!isFinite(t)) throw std::invalid_argument(std::string(what) + ": the target pose has a non-finite entry");
}

struct LegGeometry {
  Eigen::Vector3d hip;
  double thigh = 0, tibia = 0, sy = 1;
  Eigen::Isometry3d soleInAnkle = Eigen::Isometry3d::Identity();
};

LegGeometry legGeometry(const Kinematics& kin, LegSide side) {
  const RobotModel& m = kin.model();
  const bool left = side == LegSide::Left;
  const std::string s = left ? "L" : "R";
  LegGeometry g;
  g.sy = left ? 1.0 : -1.0;
  const JointModel& hyp = m.joint(s + "HipYawPitch");
  const JointModel& knee = m.joint(s + "KneePitch");
  const JointModel& ankle = m.joint(s + "AnklePitch");
  auto straight = [&](const JointModel& j) {
    const Eigen::Vector3d t = j.origin.translation();
    if (std::fabs(t.x()) > 1e-12 || std::fabs(t.y()) > 1e-12 || !j.origin.linear().isIdentity(1e-12))
      throw ModelError(m.source() + ": analytic leg IK needs joint '" + j.name + "' straight below its parent");
    return -t.z();
  };
  if (hyp.parent != m.root() || !hyp.origin.linear().isIdentity(1e-12))
    throw ModelError(m.source() + ": analytic leg IK needs '" + hyp.name + "' on the torso, unrotated");
  const Eigen::Vector3d expectAxis(0, std::sqrt(0.5), -g.sy * std::sqrt(0.5));
  if ((hyp.axis - expectAxis).norm() > 1e-5)
    throw ModelError(m.source() + ": analytic leg IK needs the HipYawPitch axis (0, 1, " + (left ? "-1" : "1") +
                     ")/sqrt(2)");
  for (const char* n : {"HipRoll", "HipPitch", "AnkleRoll"}) {
    const JointModel& j = m.joint(s + n);
    if (!j.origin.isApprox(Eigen::Isometry3d::Identity(), 1e-12))
      throw ModelError(m.source() + ": analytic leg IK needs joint '" + j.name + "' at its parent's origin");
  }
  g.hip = hyp.origin.translation();
  g.thigh = straight(knee);
  g.tibia = straight(ankle);
  // Ankle (AnkleRoll child) -> sole.
  const auto path = m.pathTo(left ? "l_sole" : "r_sole");
  bool after = false;
  for (const JointModel* j : path) {
    if (after) g.soleInAnkle = g.soleInAnkle * j->origin;
    if (j->name == s + "AnkleRoll") after = true;
  }
  return g;
}

Chain legChain(LegSide s) { return s == LegSide::Left ? Chain::LLeg : Chain::RLeg; }

void evaluate(const Kinematics& kin, Chain c, const Eigen::Isometry3d& target, bool positionOnly, IkResult& r) {
  r.achieved = kin.fkUnchecked(c, r.q.data());
  r.positionError = (r.achieved.translation() - target.translation()).norm();
  r.rotationError = positionOnly ? 0.0 : rotationAngle(r.achieved.linear(), target.linear());
}

IkResult legAnalytic(const Kinematics& kin, LegSide side, const Eigen::Isometry3d& target, const double* fixedHyp) {
  requireFinite(target, "leg IK");
  if (fixedHyp && !std::isfinite(*fixedHyp)) throw std::invalid_argument("leg IK: HipYawPitch is not finite");
  const LegGeometry g = legGeometry(kin, side);
  const Chain c = legChain(side);
  IkResult r;
  std::string note;
  const Eigen::Isometry3d A = target * g.soleInAnkle.inverse();
  Eigen::Isometry3d P = A;
  P.translation() -= g.hip;
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  M.linear() = rotX(-g.sy * M_PI / 4);
  M = M * P;
  Eigen::Vector3d v = M.inverse().translation();  // hip in the ankle frame
  const double l1 = g.thigh, l2 = g.tibia;
  double d = v.norm();
  const double dMax = l1 + l2, dMin = std::fabs(l1 - l2);
  if (d > dMax) {
    note = "target too far from the hip (" + std::to_string(d) + " m > " + std::to_string(dMax) + " m)";
    v *= dMax / d;
    d = dMax;
  } else if (d < dMin) {
    note = "target too close to the hip";
    v = d > 1e-12 ? Eigen::Vector3d(v * (dMin / d)) : Eigen::Vector3d(0, 0, dMin);
    d = dMin;
  }
  const double cosKnee = std::clamp((d * d - l1 * l1 - l2 * l2) / (2 * l1 * l2), -1.0, 1.0);
  // Four branches: knee bent forwards or backwards, ankle roll with the hip above or below the ankle.
  // The one inside the limits that meets the target best wins.
  bool haveBest = false, bestClamped = false;
  double bestErr = 0;
  std::string bestNote;
  for (int branch = 0; branch < 4; ++branch) {
    const double q3 = (branch & 1) ? -std::acos(cosKnee) : std::acos(cosKnee);
    const double q5 = (branch & 2) ? std::atan2(-v.y(), -v.z()) : std::atan2(v.y(), v.z());
    const Eigen::Vector3d vp = rotX(q5) * v;
    const double q4 = wrap(std::atan2(-l1 * std::sin(q3), l2 + l1 * std::cos(q3)) - std::atan2(vp.x(), vp.z()));
    const Eigen::Matrix3d N = M.linear() * rotX(-q5) * rotY(-(q3 + q4));
    double q0, b, cc;
    if (!fixedHyp) {
      q0 = -g.sy * std::atan2(-N(0, 1), N(1, 1));
      b = std::atan2(N(2, 1), std::hypot(N(2, 0), N(2, 2)));
      cc = std::atan2(-N(2, 0), N(2, 2));
    } else {
      q0 = *fixedHyp;
      const Eigen::Matrix3d Np = rotZ(g.sy * q0) * N;
      b = std::atan2(Np(2, 1), Np(1, 1));
      cc = std::atan2(Np(0, 2), Np(0, 0));
    }
    IkResult cand;
    cand.q = {q0, wrap(b + g.sy * M_PI / 4), cc, q3, wrap(q4), wrap(q5)};
    double clamped[6];
    std::copy(cand.q.begin(), cand.q.end(), clamped);
    kin.clampToLimits(c, clamped);
    bool wasClamped = false;
    std::string cnote = note;
    for (std::size_t i = 0; i < 6; ++i) {
      if (clamped[i] != cand.q[i]) {
        if (cnote.empty()) cnote = "joint " + std::string(name(chainJoints(c)[i])) + " clamped into its limits";
        wasClamped = true;
      }
      cand.q[i] = clamped[i];
    }
    evaluate(kin, c, target, false, cand);
    const double err = cand.positionError + 0.1 * cand.rotationError + (wasClamped ? 1.0 : 0.0);
    if (!haveBest || err < bestErr) {
      haveBest = true;
      bestErr = err;
      r = cand;
      bestClamped = wasClamped;
      bestNote = cnote;
    }
    // The usual branch (knee forwards, hip above the ankle) meeting the target ends the search.
    if (!wasClamped && cand.positionError <= kIkPositionTolerance && cand.rotationError <= kIkRotationTolerance) break;
  }
  note = bestNote;
  const bool wasClamped = bestClamped;
  r.reachable = r.positionError <= kIkPositionTolerance && r.rotationError <= kIkRotationTolerance;
  if (!r.reachable && !fixedHyp && (wasClamped || !note.empty())) {
    // Move towards the target inside the limits.
    DlsOptions o;
    o.maxIterations = 100;
    IkResult refined = solveDls(kin, c, target, r.q.data(), o);
    if (refined.positionError + 0.1 * refined.rotationError < r.positionError + 0.1 * r.rotationError) r = refined;
    r.reachable = r.positionError <= kIkPositionTolerance && r.rotationError <= kIkRotationTolerance;
  }
  if (!r.reachable) r.note = note.empty() ? "the target is not consistent with the given HipYawPitch" : note;
  return r;
}

}  // namespace

double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Quaterniond q(a.transpose() * b);
  return 2 * std::atan2(q.vec().norm(), std::fabs(q.w()));
}

IkResult solveLeg(const Kinematics& kin, LegSide side, const Eigen::Isometry3d& soleTarget) {
  return legAnalytic(kin, side, soleTarget, nullptr);
}

IkResult solveLegWithHipYawPitch(const Kinematics& kin, LegSide side, const Eigen::Isometry3d& soleTarget,
                                 double hipYawPitch) {
  return legAnalytic(kin, side, soleTarget, &hipYawPitch);
}

LegsIkResult solveLegs(const Kinematics& kin, const Eigen::Isometry3d& leftSole, const Eigen::Isometry3d& rightSole,
                       double ratio) {
  if (!std::isfinite(ratio) || ratio < 0 || ratio > 1) throw std::invalid_argument("leg IK: ratio must be in [0, 1]");
  const IkResult l = solveLeg(kin, LegSide::Left, leftSole);
  const IkResult r = solveLeg(kin, LegSide::Right, rightSole);
  LegsIkResult out;
  out.hipYawPitch = ratio * l.q[0] + (1 - ratio) * r.q[0];
  out.left = solveLegWithHipYawPitch(kin, LegSide::Left, leftSole, out.hipYawPitch);
  out.right = solveLegWithHipYawPitch(kin, LegSide::Right, rightSole, out.hipYawPitch);
  return out;
}

IkResult solveDls(const Kinematics& kin, Chain c, const Eigen::Isometry3d& target, const double* seed,
                  const DlsOptions& o) {
  requireFinite(target, "DLS IK");
  const std::size_t n = chainDof(c);
  const Eigen::Index rows = o.positionOnly ? 3 : 6;
  IkResult cur;
  for (std::size_t i = 0; i < n; ++i) {
    cur.q[i] = seed ? seed[i] : 0.5 * (kin.lower(c, i) + kin.upper(c, i));
    if (!std::isfinite(cur.q[i])) throw std::invalid_argument("DLS IK: the seed has a non-finite angle");
  }
  if (o.respectLimits) kin.clampToLimits(c, cur.q.data());
  auto cost = [&](const IkResult& r) { return r.positionError + (o.positionOnly ? 0 : 0.1 * r.rotationError); };
  evaluate(kin, c, target, o.positionOnly, cur);
  IkResult best = cur;
  Eigen::VectorXd e(rows);
  for (int it = 0; it < o.maxIterations; ++it) {
    e.head<3>() = o.positionWeight * (target.translation() - cur.achieved.translation());
    if (!o.positionOnly)
      e.tail<3>() = o.rotationWeight * rotationVector(target.linear() * cur.achieved.linear().transpose());
    if (e.norm() < 1e-13) break;
    Eigen::MatrixXd Jm = kin.jacobian(c, cur.q.data()).topRows(rows);
    Jm.topRows(3) *= o.positionWeight;
    if (!o.positionOnly) Jm.bottomRows(3) *= o.rotationWeight;
    const Eigen::MatrixXd A = Jm * Jm.transpose() + o.damping * o.damping * Eigen::MatrixXd::Identity(rows, rows);
    const Eigen::VectorXd dq = Jm.transpose() * A.ldlt().solve(e);
    for (std::size_t i = 0; i < n; ++i) cur.q[i] += dq(static_cast<Eigen::Index>(i));
    if (o.respectLimits) kin.clampToLimits(c, cur.q.data());
    evaluate(kin, c, target, o.positionOnly, cur);
    if (cost(cur) < cost(best)) best = cur;
    if (dq.norm() < 1e-14) break;
  }
  best.reachable = best.positionError <= kIkPositionTolerance && best.rotationError <= kIkRotationTolerance;
  best.note = best.reachable ? "" : "damped least squares stopped at the nearest pose it found";
  return best;
}

IkResult solveArm(const Kinematics& kin, Chain arm, const Eigen::Vector3d& handTarget) {
  if (arm != Chain::LArm && arm != Chain::RArm) throw std::invalid_argument("arm IK: chain must be LArm or RArm");
  if (!handTarget.allFinite()) throw std::invalid_argument("arm IK: the target has a non-finite entry");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = handTarget;
  DlsOptions o;
  o.positionOnly = true;
  o.damping = 1e-2;
  IkResult best;
  bool first = true;
  const double s = arm == Chain::LArm ? 1.0 : -1.0;
  const double seeds[4][5] = {{0, 0.3 * s, 0, -0.5 * s, 0},
                              {1.0, 0.5 * s, -1.0 * s, -1.0 * s, 0},
                              {-1.0, 0.2 * s, 1.0 * s, -0.3 * s, 0},
                              {0.5, 1.0 * s, 0, -1.2 * s, 0}};
  for (const auto& seed : seeds) {
    IkResult r = solveDls(kin, arm, t, seed, o);
    if (first || r.positionError < best.positionError) best = r;
    first = false;
    if (best.reachable) break;
  }
  return best;
}

LookAtResult lookAt(const Kinematics& kin, Chain camera, const Eigen::Vector3d& target) {
  if (camera != Chain::CameraTop && camera != Chain::CameraBottom)
    throw std::invalid_argument("look-at: chain must be CameraTop or CameraBottom");
  if (!target.allFinite()) throw std::invalid_argument("look-at: the target has a non-finite entry");
  const double zero[2] = {0, 0};
  const Eigen::Isometry3d head0 = kin.fkReference(Chain::Head, zero);
  const Eigen::Isometry3d cam = head0.inverse() * kin.fkReference(camera, zero);  // camera in the HeadPitch frame
  const double cx = cam.translation().x(), cz = cam.translation().z();
  const double tilt = std::atan2(-cam.linear()(2, 0), cam.linear()(0, 0));
  const Eigen::Vector3d v = target - head0.translation();
  LookAtResult r;
  r.yaw = std::atan2(v.y(), v.x());
  const double horiz = std::hypot(v.x(), v.y()), h = v.z();
  const double R = std::hypot(horiz, h);
  const double k = cx * std::sin(tilt) + cz * std::cos(tilt);
  bool solvable = R > std::fabs(k) + 1e-9;
  double phi = 0;
  if (solvable) phi = std::asin(k / R) - std::atan2(h, horiz);
  r.pitch = phi - tilt;
  double q[2] = {r.yaw, r.pitch};
  kin.clampToLimits(camera, q);
  r.yaw = q[0];
  r.pitch = q[1];
  const Eigen::Isometry3d pose = kin.fkUnchecked(camera, q);
  const Eigen::Vector3d dir = target - pose.translation();
  const Eigen::Vector3d axis = pose.linear().col(0);
  r.angleError = dir.norm() > 0 ? std::atan2(axis.cross(dir).norm(), axis.dot(dir)) : M_PI;
  r.reachable = solvable && r.angleError < 1e-6;
  return r;
}

}  // namespace naomo
