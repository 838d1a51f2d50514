#include "naomo/model/robot_model.h"

#include <unistd.h>

#include <sys/stat.h>
#include <urdf_parser/urdf_parser.h>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace naomo {

namespace {

struct VersionName {
  NaoVersion v;
  std::array<const char*, 4> names;
};
const std::array<VersionName, 5> kVersionNames = {{
    {NaoVersion::V32, {"V32", "V3.2", "3.2", "32"}},
    {NaoVersion::V33, {"V33", "V3.3", "3.3", "33"}},
    {NaoVersion::V40, {"V40", "V4.0", "V4", "4"}},
    {NaoVersion::V50, {"V50", "V5.0", "V5", "5"}},
    {NaoVersion::V60, {"V60", "V6.0", "V6", "6"}},
}};

std::string upper(std::string_view s) {
  std::string r(s);
  for (char& c : r) {
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  }
  return r;
}

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

bool isDir(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace

std::optional<NaoVersion> versionFromName(std::string_view name) {
  const std::string u = upper(name);
  for (const auto& vn : kVersionNames) {
    for (const char* n : vn.names) {
      if (u == n || (u.size() > 1 && u[0] == 'V' && u.substr(1) == n)) return vn.v;
    }
  }
  return std::nullopt;
}

const char* toString(NaoVersion v) {
  for (const auto& vn : kVersionNames) {
    if (vn.v == v) return vn.names[0];
  }
  return "?";
}

RobotModel RobotModel::fromUrdfFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError("cannot open robot model file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return fromUrdfString(ss.str(), path);
}

RobotModel RobotModel::fromUrdfString(const std::string& xml, const std::string& sourceName) {
  urdf::ModelInterfaceSharedPtr m = urdf::parseURDF(xml);
  if (!m) throw ModelError(sourceName + ": not a valid URDF (urdfdom could not parse it; see its message above)");
  RobotModel r;
  r.source_ = sourceName;
  r.name_ = m->getName();
  r.root_ = m->links_.count("torso") ? "torso" : (m->getRoot() ? m->getRoot()->name : "");
  if (r.root_.empty()) throw ModelError(sourceName + ": URDF has no root link");
  for (const auto& [name, j] : m->joints_) {
    JointModel jm;
    jm.name = name;
    jm.parent = j->parent_link_name;
    jm.child = j->child_link_name;
    jm.origin = toIsometry(j->parent_to_joint_origin_transform);
    switch (j->type) {
      case urdf::Joint::FIXED:
        jm.fixed = true;
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: {
        Eigen::Vector3d a(j->axis.x, j->axis.y, j->axis.z);
        if (!(a.norm() > 1e-9)) throw ModelError(sourceName + ": joint '" + name + "' has a zero axis");
        jm.axis = a.normalized();
        if (j->limits) {
          jm.lower = j->limits->lower;
          jm.upper = j->limits->upper;
          jm.velocity = j->limits->velocity;
          jm.effort = j->limits->effort;
        }
        if (j->type == urdf::Joint::CONTINUOUS) {
          jm.lower = -M_PI;
          jm.upper = M_PI;
        }
        if (j->mimic) jm.mimic = j->mimic->joint_name;
        break;
      }
      default:
        throw ModelError(sourceName + ": joint '" + name +
                         "' has a type naokit does not model (only revolute, "
                         "continuous and fixed)");
    }
    r.joints_.push_back(std::move(jm));
  }
  for (const auto& [name, l] : m->links_) {
    LinkModel lm;
    lm.name = name;
    if (l->parent_joint) lm.parentJoint = l->parent_joint->name;
    if (l->inertial) {
      lm.mass = l->inertial->mass;
      const Eigen::Isometry3d o = toIsometry(l->inertial->origin);
      lm.com = o.translation();
      Eigen::Matrix3d I;
      I << l->inertial->ixx, l->inertial->ixy, l->inertial->ixz, l->inertial->ixy, l->inertial->iyy, l->inertial->iyz,
          l->inertial->ixz, l->inertial->iyz, l->inertial->izz;
      lm.inertia = o.linear() * I * o.linear().transpose();
    }
    r.links_.push_back(std::move(lm));
  }
  return r;
}

std::string RobotModel::modelFileName(NaoVersion v) { return std::string("nao") + toString(v) + ".urdf"; }

std::string RobotModel::modelDir() {
  if (const char* e = std::getenv("NAOMO_MODEL_DIR"); e && *e) return e;
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n > 0) {
    std::string exe(buf, static_cast<std::size_t>(n));
    const auto slash = exe.rfind('/');
    if (slash != std::string::npos) {
      const std::string dir = exe.substr(0, slash) + "/../share/naokit/robots";
      if (isDir(dir)) return dir;
    }
  }
  return {};
}

RobotModel RobotModel::load(NaoVersion v, const std::string& dir) {
  std::string d = dir.empty() ? modelDir() : dir;
  if (d.empty())
    throw ModelError(std::string("no robot model directory for ") + toString(v) +
                     ": set NAOMO_MODEL_DIR to naokit's data/robots folder");
  RobotModel m = fromUrdfFile(d + "/" + modelFileName(v));
  m.version_ = v;
  return m;
}

const JointModel* RobotModel::findJoint(std::string_view name) const {
  for (const auto& j : joints_) {
    if (j.name == name) return &j;
  }
  return nullptr;
}

const LinkModel* RobotModel::findLink(std::string_view name) const {
  for (const auto& l : links_) {
    if (l.name == name) return &l;
  }
  return nullptr;
}

const JointModel& RobotModel::joint(std::string_view name) const {
  if (const JointModel* j = findJoint(name)) return *j;
  throw ModelError(source_ + ": the model has no joint '" + std::string(name) + "'");
}

const LinkModel& RobotModel::link(std::string_view name) const {
  if (const LinkModel* l = findLink(name)) return *l;
  throw ModelError(source_ + ": the model has no link '" + std::string(name) + "'");
}

double RobotModel::totalMass() const {
  double m = 0;
  for (const auto& l : links_) m += l.mass;
  return m;
}

void RobotModel::setJointOrigin(std::string_view name, const Eigen::Isometry3d& origin) {
  for (auto& j : joints_) {
    if (j.name == name) {
      j.origin = origin;
      return;
    }
  }
  throw ModelError(source_ + ": the model has no joint '" + std::string(name) + "'");
}

void RobotModel::setJointLimits(std::string_view name, double lower, double upper) {
  for (auto& j : joints_) {
    if (j.name == name) {
      j.lower = lower;
      j.upper = upper;
      return;
    }
  }
  throw ModelError(source_ + ": the model has no joint '" + std::string(name) + "'");
}

std::vector<const JointModel*> RobotModel::pathTo(std::string_view linkName) const {
  std::vector<const JointModel*> path;
  std::string cur(linkName);
  link(cur);  // throws when missing
  while (cur != root_) {
    const LinkModel& l = link(cur);
    if (l.parentJoint.empty())
      throw ModelError(source_ + ": link '" + std::string(linkName) + "' is not below the root link '" + root_ + "'");
    const JointModel& j = joint(l.parentJoint);
    path.push_back(&j);
    cur = j.parent;
    if (path.size() > joints_.size()) throw ModelError(source_ + ": the joint tree has a cycle");
  }
  return {path.rbegin(), path.rend()};
}

std::pair<double, double> headPitchLimits(double headYaw) {
  // Aldebaran, "H25 - Joints" (NAOqi 2.5), head anti-collision: HeadYaw (deg) -> HeadPitch min/max (deg).
  static const double kTable[][3] = {
      {0.00, -38.50, 29.51},  {27.85, -38.50, 24.18}, {43.32, -31.40, 21.20},  {51.74, -27.50, 18.91},
      {62.45, -24.64, 17.19}, {87.49, -18.91, 11.46}, {119.52, -25.73, 18.91},
  };
  constexpr double kDeg = M_PI / 180.0;
  const double y = std::fabs(headYaw) / kDeg;
  constexpr int n = sizeof(kTable) / sizeof(kTable[0]);
  if (y >= kTable[n - 1][0]) return {kTable[n - 1][1] * kDeg, kTable[n - 1][2] * kDeg};
  for (int i = 1; i < n; ++i) {
    if (y <= kTable[i][0]) {
      const double t = (y - kTable[i - 1][0]) / (kTable[i][0] - kTable[i - 1][0]);
      return {(kTable[i - 1][1] + t * (kTable[i][1] - kTable[i - 1][1])) * kDeg,
              (kTable[i - 1][2] + t * (kTable[i][2] - kTable[i - 1][2])) * kDeg};
    }
  }
  return {kTable[0][1] * kDeg, kTable[0][2] * kDeg};
}

}  // namespace naomo
