// The Nao's rigid-body model: joints (axes, limits), links (masses, centres of mass, inertias) and the
// fixed frames the kinematics needs (cameras, soles, FSRs), loaded from URDF with urdfdom.
//
// naokit ships one model file per Nao version in data/robots/ (written by data/robots/make_models.py
// from Aldebaran's published figures, see docs/kinematics.md). Any URDF with Aldebaran's joint names and
// the frames listed in docs/kinematics.md (torso, Head, CameraTop_frame, CameraBottom_frame, l_gripper,
// r_gripper, l_sole, r_sole) loads too, e.g. the ros-naoqi nao_robot URDFs.
// Units: metres, radians, kilograms. Frames: x forward, y left, z up (REP-103).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace naomo {

enum class NaoVersion { V32, V33, V40, V50, V60 };

// Accepts "V40", "V4", "V4.0", "4.0", "v5", "V6" ...; nullopt when unknown.
std::optional<NaoVersion> versionFromName(std::string_view name);
const char* toString(NaoVersion v);  // "V32", "V33", "V40", "V50", "V60"

// Thrown for every problem with a model file or a model query (names the file and the element).
struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct JointModel {
  std::string name;
  std::string parent;                                        // parent link
  std::string child;                                         // child link
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // parent link frame -> child frame at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           // unit vector in the child frame
  bool fixed = false;
  double lower = 0, upper = 0, velocity = 0, effort = 0;  // rad, rad, rad/s, N m
  std::string mimic;                                      // joint this one copies (RHipYawPitch)
};

struct LinkModel {
  std::string name;
  std::string parentJoint;                            // empty for the root
  double mass = 0;                                    // kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // in the link frame (m)
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the CoM, link axes (kg m^2)
};

class RobotModel {
 public:
  // Parses a URDF; throws ModelError naming the file and what is wrong or missing.
  static RobotModel fromUrdfFile(const std::string& path);
  static RobotModel fromUrdfString(const std::string& xml, const std::string& sourceName = "<string>");
  // data/robots/nao<V>.urdf under `dir`; with an empty dir, modelDir() is used.
  static RobotModel load(NaoVersion v, const std::string& dir = "");
  // Where the shipped model files are: $NAOMO_MODEL_DIR, else <executable>/../share/naokit/robots;
  // empty when neither exists.
  static std::string modelDir();
  static std::string modelFileName(NaoVersion v);  // "naoV40.urdf"

  const std::string& source() const { return source_; }
  const std::string& name() const { return name_; }
  const std::string& root() const { return root_; }
  std::optional<NaoVersion> version() const { return version_; }
  void setVersion(NaoVersion v) { version_ = v; }

  const std::vector<JointModel>& joints() const { return joints_; }
  const std::vector<LinkModel>& links() const { return links_; }
  const JointModel* findJoint(std::string_view name) const;
  const LinkModel* findLink(std::string_view name) const;
  const JointModel& joint(std::string_view name) const;  // throws ModelError when missing
  const LinkModel& link(std::string_view name) const;    // throws ModelError when missing
  double totalMass() const;

  // For per-robot models (B-Human's dimensions, calibration): replace a joint's fixed origin or limits.
  void setJointOrigin(std::string_view joint, const Eigen::Isometry3d& origin);
  void setJointLimits(std::string_view joint, double lower, double upper);

  // Joints from the root to `link`, root first (fixed joints included).
  std::vector<const JointModel*> pathTo(std::string_view link) const;

 private:
  std::string source_, name_, root_;
  std::optional<NaoVersion> version_;
  std::vector<JointModel> joints_;
  std::vector<LinkModel> links_;
};

// The HeadPitch range allowed at a HeadYaw (Aldebaran's head anti-collision table for the H25 V4/V5,
// applied to every version): linear between the published breakpoints, symmetric in yaw. Returns
// {min, max} in rad.
std::pair<double, double> headPitchLimits(double headYaw);

}  // namespace naomo
