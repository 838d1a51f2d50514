#include "naomo/kinematics/kinematics.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "naomo/kinematics/fast_trig.h"

namespace naomo {

namespace {

using J = Joint;
const std::array<std::array<Joint, 6>, kChainCount> kChainJoints = {{
    {J::HeadYaw, J::HeadPitch, J::HeadYaw, J::HeadYaw, J::HeadYaw, J::HeadYaw},
    {J::LShoulderPitch, J::LShoulderRoll, J::LElbowYaw, J::LElbowRoll, J::LWristYaw, J::LWristYaw},
    {J::RShoulderPitch, J::RShoulderRoll, J::RElbowYaw, J::RElbowRoll, J::RWristYaw, J::RWristYaw},
    {J::LHipYawPitch, J::LHipRoll, J::LHipPitch, J::LKneePitch, J::LAnklePitch, J::LAnkleRoll},
    {J::RHipYawPitch, J::RHipRoll, J::RHipPitch, J::RKneePitch, J::RAnklePitch, J::RAnkleRoll},
    {J::HeadYaw, J::HeadPitch, J::HeadYaw, J::HeadYaw, J::HeadYaw, J::HeadYaw},
    {J::HeadYaw, J::HeadPitch, J::HeadYaw, J::HeadYaw, J::HeadYaw, J::HeadYaw},
}};
const std::array<std::size_t, kChainCount> kDof = {2, 5, 5, 6, 6, 2, 2};
const std::array<const char*, kChainCount> kChainNames = {"Head", "LArm",      "RArm",        "LLeg",
                                                          "RLeg", "CameraTop", "CameraBottom"};
const std::array<const char*, kChainCount> kEndLinks = {"Head",   "l_gripper",       "r_gripper",         "l_sole",
                                                        "r_sole", "CameraTop_frame", "CameraBottom_frame"};

constexpr double kEps = 1e-12;

Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& z) {
  Eigen::Vector3d t = std::fabs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return (t - z * z.dot(t)).normalized();
}

void checkFinite(Chain c, const double* q, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(q[i]))
      throw std::invalid_argument(std::string("chain ") + toString(c) + ": joint " + std::to_string(i + 1) + " (" +
                                  std::string(name(chainJoints(c)[i])) + ") is not a finite number");
  }
}

}  // namespace

std::optional<Chain> chainFromName(std::string_view n) {
  for (std::size_t i = 0; i < kChainCount; ++i) {
    if (n == kChainNames[i]) return static_cast<Chain>(i);
  }
  return std::nullopt;
}
const char* toString(Chain c) { return kChainNames[static_cast<std::size_t>(c)]; }
std::size_t chainDof(Chain c) { return kDof[static_cast<std::size_t>(c)]; }
const std::array<Joint, 6>& chainJoints(Chain c) { return kChainJoints[static_cast<std::size_t>(c)]; }
const char* chainEndLink(Chain c) { return kEndLinks[static_cast<std::size_t>(c)]; }

Eigen::Isometry3d dhTransform(double alpha, double a, double theta, double d) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(a, -std::sin(alpha) * d, std::cos(alpha) * d);
  return t;
}

bool isFinite(const Eigen::Isometry3d& t) { return t.matrix().allFinite(); }

Kinematics::Kinematics(RobotModel model) : model_(std::move(model)) {
  // Tree order for the whole-body FK.
  const auto& joints = model_.joints();
  const auto& links = model_.links();
  auto linkIndex = [&](const std::string& n) -> int {
    for (std::size_t i = 0; i < links.size(); ++i) {
      if (links[i].name == n) return static_cast<int>(i);
    }
    return -1;
  };
  rootLink_ = static_cast<std::size_t>(linkIndex(model_.root()));
  childLink_.resize(joints.size());
  parentLink_.resize(joints.size());
  jointVectorIndex_.assign(joints.size(), -1);
  for (std::size_t i = 0; i < joints.size(); ++i) {
    childLink_[i] = linkIndex(joints[i].child);
    parentLink_[i] = linkIndex(joints[i].parent);
    if (childLink_[i] < 0 || parentLink_[i] < 0)
      throw ModelError(model_.source() + ": joint '" + joints[i].name + "' connects a link that does not exist");
    if (auto j = jointFromName(joints[i].name)) jointVectorIndex_[i] = static_cast<int>(index(*j));
  }
  std::vector<bool> known(links.size(), false);
  known[rootLink_] = true;
  bool progress = true;
  while (progress) {
    progress = false;
    for (std::size_t i = 0; i < joints.size(); ++i) {
      if (known[static_cast<std::size_t>(parentLink_[i])] && !known[static_cast<std::size_t>(childLink_[i])]) {
        known[static_cast<std::size_t>(childLink_[i])] = true;
        treeOrder_.push_back(i);
        progress = true;
      }
    }
  }
  // Whole-body mass: the links below the torso and the torso (a URDF's base_link above it has none).
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (known[i]) totalMass_ += links[i].mass;
  }
  for (Chain c : kAllChains) build(c);
}

void Kinematics::build(Chain c) {
  ChainData& cd = chains_[static_cast<std::size_t>(c)];
  cd.dh.chain = c;
  const std::size_t n = chainDof(c);
  const char* endLink = chainEndLink(c);
  if (!model_.findLink(endLink))
    throw ModelError(model_.source() + ": chain " + toString(c) + " needs the link '" + endLink +
                     "', which the model does not have");
  cd.path.clear();
  for (const JointModel* j : model_.pathTo(endLink))
    cd.path.push_back(static_cast<std::size_t>(j - model_.joints().data()));
  // Frames of the chain joints (child-link frames at q = 0) in the torso frame.
  std::vector<Eigen::Isometry3d> jointFrame(n);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  std::size_t found = 0;
  for (std::size_t k = 0; k < cd.path.size(); ++k) {
    const JointModel* j = &model_.joints()[cd.path[k]];
    t = t * j->origin;
    if (found < n && j->name == name(chainJoints(c)[found])) {
      if (j->fixed) throw ModelError(model_.source() + ": joint '" + j->name + "' must be revolute");
      jointFrame[found] = t;
      cd.pathIndex[found] = static_cast<int>(k);
      cd.dh.lower[found] = j->lower;
      cd.dh.upper[found] = j->upper;
      ++found;
    }
  }
  if (found != n)
    throw ModelError(model_.source() + ": chain " + toString(c) + ": joint '" +
                     std::string(name(chainJoints(c)[found])) + "' is missing on the path from the torso to '" +
                     endLink + "'");
  const Eigen::Isometry3d end0 = t;

  // Joint axis lines at q = 0.
  std::vector<Eigen::Vector3d> p(n), z(n);
  for (std::size_t i = 0; i < n; ++i) {
    const JointModel* j = &model_.joints()[cd.path[static_cast<std::size_t>(cd.pathIndex[i])]];
    p[i] = jointFrame[i].translation();
    z[i] = (jointFrame[i].linear() * j->axis).normalized();
  }
  // D-H frames: z along the axis, x along the common normal to the next axis.
  std::vector<Eigen::Isometry3d> F(n, Eigen::Isometry3d::Identity());
  Eigen::Vector3d hit = p[0];  // where the previous common normal meets this axis
  Eigen::Vector3d prevX = anyPerpendicular(z[0]);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d o, x;
    if (i + 1 < n) {
      const Eigen::Vector3d cr = z[i].cross(z[i + 1]);
      if (cr.norm() > 1e-9) {
        // Closest points of two skew or intersecting lines.
        const Eigen::Vector3d w = p[i] - p[i + 1];
        const double b = z[i].dot(z[i + 1]), dd = z[i].dot(w), e = z[i + 1].dot(w);
        const double den = 1 - b * b;
        const double s = (b * e - dd) / den, u = (e - b * dd) / den;
        o = p[i] + s * z[i];
        const Eigen::Vector3d other = p[i + 1] + u * z[i + 1];
        const Eigen::Vector3d nrm = other - o;
        x = nrm.norm() > 1e-9 ? Eigen::Vector3d(nrm.normalized()) : Eigen::Vector3d(cr.normalized());
        hit = other;
      } else {
        o = p[i] + z[i] * (hit - p[i]).dot(z[i]);  // d_i = 0
        const Eigen::Vector3d v = p[i + 1] - o;
        const Eigen::Vector3d perp = v - z[i] * v.dot(z[i]);
        x = perp.norm() > 1e-9 ? Eigen::Vector3d(perp.normalized())
                               : Eigen::Vector3d((prevX - z[i] * prevX.dot(z[i])).normalized());
        hit = p[i + 1] + z[i + 1] * (o - p[i + 1]).dot(z[i + 1]);
      }
    } else {
      o = p[i] + z[i] * (hit - p[i]).dot(z[i]);
      const Eigen::Vector3d perp = prevX - z[i] * prevX.dot(z[i]);
      x = perp.norm() > 1e-9 ? Eigen::Vector3d(perp.normalized()) : anyPerpendicular(z[i]);
    }
    F[i].linear().col(0) = x;
    F[i].linear().col(1) = z[i].cross(x);
    F[i].linear().col(2) = z[i];
    F[i].translation() = o;
    prevX = x;
  }
  cd.dh.base = F[0];
  cd.dh.rows.clear();
  cd.dh.rows.push_back({std::string(name(chainJoints(c)[0])), 0, 0, 0, 0});
  cd.steps.clear();
  auto makeStep = [](const Eigen::Matrix3d& R, const Eigen::Vector3d& tr) {
    Step s;
    s.R = R;
    s.p = tr;
    s.isPerm = true;
    for (int col = 0; col < 3; ++col) {
      int nz = -1;
      for (int row = 0; row < 3; ++row) {
        const double v = R(row, col);
        if (std::fabs(std::fabs(v) - 1) < kEps) {
          nz = row;
        } else if (std::fabs(v) > kEps) {
          s.isPerm = false;
        }
      }
      if (nz < 0) s.isPerm = false;
      s.perm[col] = nz < 0 ? 0 : nz;
      s.sign[col] = nz < 0 ? 0 : (R(nz, col) > 0 ? 1.0 : -1.0);
    }
    if (s.isPerm) {  // snap to the exact permutation
      s.R.setZero();
      for (int col = 0; col < 3; ++col) s.R(s.perm[col], col) = s.sign[col];
    }
    return s;
  };
  cd.steps.push_back(makeStep(cd.dh.base.linear(), cd.dh.base.translation()));
  for (std::size_t i = 1; i < n; ++i) {
    const Eigen::Isometry3d C = F[i - 1].inverse() * F[i];
    const Eigen::Matrix3d& R = C.linear();
    DhRow row;
    row.joint = std::string(name(chainJoints(c)[i]));
    row.alpha = std::atan2(-R(1, 2), R(2, 2));
    row.theta = std::atan2(-R(0, 1), R(0, 0));
    row.a = C.translation().x();
    row.d = std::cos(row.alpha) * C.translation().z() - std::sin(row.alpha) * C.translation().y();
    for (double* v : {&row.alpha, &row.theta, &row.a, &row.d}) {
      if (std::fabs(*v) < 1e-15) *v = 0;
    }
    const Eigen::Isometry3d back = dhTransform(row.alpha, row.a, row.theta, row.d);
    if (!back.matrix().isApprox(C.matrix(), 1e-9) && (back.matrix() - C.matrix()).norm() > 1e-9)
      throw ModelError(model_.source() + ": chain " + toString(c) + ": could not express joint '" + row.joint +
                       "' in D-H form (internal error)");
    cd.dh.rows.push_back(row);
    cd.steps.push_back(makeStep(back.linear(), back.translation()));
  }
  cd.dh.end = F[n - 1].inverse() * end0;
  cd.endR = cd.dh.end.linear();
  cd.endP = cd.dh.end.translation();

  // The hot path's tables. Entries within 1e-12 of 0 or +-1 are snapped (right angles stay exact).
  auto snap = [](double v) {
    if (std::fabs(v) < kEps) return 0.0;
    if (std::fabs(std::fabs(v) - 1) < kEps) return v > 0 ? 1.0 : -1.0;
    return v;
  };
  for (int k = 0; k < 9; ++k) {
    cd.baseR[k] = cd.steps[0].R(k % 3, k / 3);
    cd.endRc[k] = snap(cd.endR(k % 3, k / 3));
  }
  for (int k = 0; k < 3; ++k) {
    cd.baseP[k] = cd.steps[0].p(k);
    cd.endPc[k] = cd.endP(k);
  }
  cd.endIsTranslation = cd.endR.isIdentity(kEps);
  for (std::size_t i = 1; i < n; ++i) {
    const DhRow& row = cd.dh.rows[i];
    cd.fast[i] = {snap(std::cos(row.alpha)), snap(std::sin(row.alpha)), row.a, row.d, row.theta};
  }
}

Eigen::Isometry3d Kinematics::fkUnchecked(Chain c, const double* q) const {
  const ChainData& cd = chains_[static_cast<std::size_t>(c)];
  const std::size_t n = chainDof(c);
  // R as three columns x, y, z (each 3 doubles), p the position.
  double x0 = cd.baseR[0], x1 = cd.baseR[1], x2 = cd.baseR[2];
  double y0 = cd.baseR[3], y1 = cd.baseR[4], y2 = cd.baseR[5];
  double z0 = cd.baseR[6], z1 = cd.baseR[7], z2 = cd.baseR[8];
  double p0 = cd.baseP[0], p1 = cd.baseP[1], p2 = cd.baseP[2];
  // Every joint's sin and cos first: they do not depend on each other, so the CPU overlaps them, while
  // interleaved with the rotation updates each one's latency (about 80 cycles) lay on the critical path
  // (measured: a third less time for the same instructions).
  double sv[6], cv[6];
  sinCos(q[0], &sv[0], &cv[0]);
  for (std::size_t i = 1; i < n; ++i) sinCos(q[i] + cd.fast[i].theta, &sv[i], &cv[i]);
  double s = sv[0], co = cv[0];
  for (std::size_t i = 0;;) {
    // R = R * RotZ(angle): x' = c x + s y, y' = c y - s x.
    const double nx0 = co * x0 + s * y0, nx1 = co * x1 + s * y1, nx2 = co * x2 + s * y2;
    y0 = co * y0 - s * x0;
    y1 = co * y1 - s * x1;
    y2 = co * y2 - s * x2;
    x0 = nx0;
    x1 = nx1;
    x2 = nx2;
    if (++i == n) break;
    const FastStep& st = cd.fast[i];
    // R = R * RotX(alpha): y' = ca y + sa z, z' = ca z - sa y.
    const double ny0 = st.ca * y0 + st.sa * z0, ny1 = st.ca * y1 + st.sa * z1, ny2 = st.ca * y2 + st.sa * z2;
    z0 = st.ca * z0 - st.sa * y0;
    z1 = st.ca * z1 - st.sa * y1;
    z2 = st.ca * z2 - st.sa * y2;
    y0 = ny0;
    y1 = ny1;
    y2 = ny2;
    // TransX(a), then TransZ(d) (z is not changed by the RotZ between them).
    p0 += st.a * x0 + st.d * z0;
    p1 += st.a * x1 + st.d * z1;
    p2 += st.a * x2 + st.d * z2;
    s = sv[i];
    co = cv[i];
  }
  const double* e = cd.endPc;
  Eigen::Isometry3d out;
  Eigen::Matrix4d& M = out.matrix();
  M(0, 3) = p0 + x0 * e[0] + y0 * e[1] + z0 * e[2];
  M(1, 3) = p1 + x1 * e[0] + y1 * e[1] + z1 * e[2];
  M(2, 3) = p2 + x2 * e[0] + y2 * e[1] + z2 * e[2];
  if (cd.endIsTranslation) {
    M(0, 0) = x0, M(1, 0) = x1, M(2, 0) = x2;
    M(0, 1) = y0, M(1, 1) = y1, M(2, 1) = y2;
    M(0, 2) = z0, M(1, 2) = z1, M(2, 2) = z2;
  } else {
    const double* m = cd.endRc;  // column-major
    for (int k = 0; k < 3; ++k) {
      M(0, k) = x0 * m[3 * k] + y0 * m[3 * k + 1] + z0 * m[3 * k + 2];
      M(1, k) = x1 * m[3 * k] + y1 * m[3 * k + 1] + z1 * m[3 * k + 2];
      M(2, k) = x2 * m[3 * k] + y2 * m[3 * k + 1] + z2 * m[3 * k + 2];
    }
  }
  M(3, 0) = 0, M(3, 1) = 0, M(3, 2) = 0, M(3, 3) = 1;
  return out;
}

void Kinematics::fkFrames(Chain c, const double* q, Eigen::Isometry3d* frames, Eigen::Isometry3d* end) const {
  const ChainData& cd = chains_[static_cast<std::size_t>(c)];
  Eigen::Isometry3d t = cd.dh.base;
  for (std::size_t i = 0; i < cd.steps.size(); ++i) {
    if (i > 0) {
      Eigen::Isometry3d s = Eigen::Isometry3d::Identity();
      s.linear() = cd.steps[i].R;
      s.translation() = cd.steps[i].p;
      t = t * s;
    }
    t = t * Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ());
    frames[i] = t;
  }
  *end = t * cd.dh.end;
}

Eigen::Isometry3d Kinematics::fk(Chain c, const std::vector<double>& q) const {
  if (q.size() != chainDof(c))
    throw std::invalid_argument(std::string("chain ") + toString(c) + " takes " + std::to_string(chainDof(c)) +
                                " joint angles, got " + std::to_string(q.size()));
  checkFinite(c, q.data(), q.size());
  return fkUnchecked(c, q.data());
}

Eigen::Isometry3d Kinematics::fk(Chain c, const JointVector& q) const {
  double v[6];
  for (std::size_t i = 0; i < chainDof(c); ++i) v[i] = q[index(chainJoints(c)[i])];
  checkFinite(c, v, chainDof(c));
  return fkUnchecked(c, v);
}

Eigen::Isometry3d Kinematics::fkReference(Chain c, const double* q) const {
  const ChainData& cd = chains_[static_cast<std::size_t>(c)];
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  std::size_t k = 0;
  for (std::size_t i = 0; i < cd.path.size(); ++i) {
    const JointModel* j = &model_.joints()[cd.path[i]];
    t = t * j->origin;
    if (k < chainDof(c) && cd.pathIndex[k] == static_cast<int>(i)) {
      t = t * Eigen::AngleAxisd(q[k], j->axis);
      ++k;
    }
  }
  return t;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> Kinematics::jacobian(Chain c, const double* q) const {
  const std::size_t n = chainDof(c);
  Eigen::Isometry3d frames[6], end;
  fkFrames(c, q, frames, &end);
  Eigen::Matrix<double, 6, Eigen::Dynamic> Jm(6, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d zi = frames[i].linear().col(2);
    Jm.block<3, 1>(0, static_cast<Eigen::Index>(i)) = zi.cross(end.translation() - frames[i].translation());
    Jm.block<3, 1>(3, static_cast<Eigen::Index>(i)) = zi;
  }
  return Jm;
}

std::vector<Eigen::Isometry3d> Kinematics::linkPoses(const JointVector& q) const {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (!std::isfinite(q[i]))
      throw std::invalid_argument("joint " + std::string(kJointNames[i]) + " is not a finite number");
  }
  const auto& joints = model_.joints();
  std::vector<Eigen::Isometry3d> pose(model_.links().size(), Eigen::Isometry3d::Identity());
  for (std::size_t ji : treeOrder_) {
    const JointModel& j = joints[ji];
    Eigen::Isometry3d t = pose[static_cast<std::size_t>(parentLink_[ji])] * j.origin;
    if (!j.fixed && jointVectorIndex_[ji] >= 0)
      t = t * Eigen::AngleAxisd(static_cast<double>(q[static_cast<std::size_t>(jointVectorIndex_[ji])]), j.axis);
    pose[static_cast<std::size_t>(childLink_[ji])] = t;
  }
  return pose;
}

Eigen::Vector3d Kinematics::com(const JointVector& q) const {
  const std::vector<Eigen::Isometry3d> pose = linkPoses(q);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const auto& links = model_.links();
  std::vector<bool> below(links.size(), false);
  below[rootLink_] = true;
  for (std::size_t ji : treeOrder_) below[static_cast<std::size_t>(childLink_[ji])] = true;
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (below[i]) sum += links[i].mass * (pose[i] * links[i].com);
  }
  return sum / totalMass_;
}

bool Kinematics::withinLimits(Chain c, const double* q, double tol) const {
  const DhChain& d = dh(c);
  for (std::size_t i = 0; i < chainDof(c); ++i) {
    if (!(q[i] >= d.lower[i] - tol && q[i] <= d.upper[i] + tol)) return false;
  }
  if (c == Chain::Head || c == Chain::CameraTop || c == Chain::CameraBottom) {
    const auto [lo, hi] = headPitchLimits(q[0]);
    if (!(q[1] >= lo - tol && q[1] <= hi + tol)) return false;
  }
  return true;
}

void Kinematics::clampToLimits(Chain c, double* q) const {
  const DhChain& d = dh(c);
  for (std::size_t i = 0; i < chainDof(c); ++i) q[i] = std::min(std::max(q[i], d.lower[i]), d.upper[i]);
  if (c == Chain::Head || c == Chain::CameraTop || c == Chain::CameraBottom) {
    const auto [lo, hi] = headPitchLimits(q[0]);
    q[1] = std::min(std::max(q[1], std::max(lo, d.lower[1])), std::min(hi, d.upper[1]));
  }
}

}  // namespace naomo
