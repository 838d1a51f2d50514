// naokit's own model files (data/robots) against the ros-naoqi URDFs: joint by joint (origin, axis,
// limits), link by link (mass, centre of mass, inertia). Differences where the URDFs disagree with
// Aldebaran's published figures are listed here and in docs/kinematics.md, and nowhere else.
#include <gtest/gtest.h>

#include <map>

#include "kdl_common.h"

using namespace naomo;

namespace {

// Documented differences: joint (by child link) -> our translation differs from theirs.
bool documented(NaoVersion v, const std::string& childLink) {
  if (v != NaoVersion::V32 && (childLink == "l_sole" || childLink == "r_sole")) return true;  // 45.19 vs 45.11 mm
  if (v != NaoVersion::V32 && childLink == "r_gripper") return true;                          // 12.31 vs 12.13 mm
  return false;
}

const std::map<std::string, std::string> kFsrNames = {
    {"LFsrFrontLeft_frame", "LFsrFL_frame"}, {"LFsrFrontRight_frame", "LFsrFR_frame"},
    {"LFsrRearLeft_frame", "LFsrRL_frame"},  {"LFsrRearRight_frame", "LFsrRR_frame"},
    {"RFsrFrontLeft_frame", "RFsrFL_frame"}, {"RFsrFrontRight_frame", "RFsrFR_frame"},
    {"RFsrRearLeft_frame", "RFsrRL_frame"},  {"RFsrRearRight_frame", "RFsrRR_frame"}};

}  // namespace

TEST(ModelFiles, AgreeWithRosUrdfs) {
  for (const auto& [folder, version] : naomo_kdl::urdfs()) {
    const RobotModel ours = RobotModel::load(version, NAOMO_MODEL_DIR);
    const RobotModel theirs = RobotModel::fromUrdfFile(naomo_kdl::urdfPath(folder));
    int joints = 0, links = 0;
    for (const JointModel& j : ours.joints()) {
      std::string child = j.child;
      const bool fsr = kFsrNames.count(child) != 0;
      if (fsr) child = kFsrNames.at(child);
      const LinkModel* tl = theirs.findLink(child);
      ASSERT_NE(tl, nullptr) << toString(version) << ": the URDF has no link " << child;
      const JointModel& tj = theirs.joint(tl->parentJoint);
      EXPECT_EQ(j.parent, tj.parent) << j.name;
      EXPECT_EQ(j.fixed, tj.fixed) << j.name;
      const Eigen::Vector3d d = j.origin.translation() - tj.origin.translation();
      if (documented(version, j.child)) {
        EXPECT_GT(d.norm(), 1e-5) << j.name << ": listed as a difference but agrees";
        EXPECT_LT(d.norm(), 2e-4) << j.name;
      } else if (fsr) {
        EXPECT_LT(d.head<2>().norm(), 1e-9) << j.name;  // on the sole plane: z follows FootHeight
      } else {
        EXPECT_LT(d.norm(), 1e-9) << toString(version) << " " << j.name << ": " << d.transpose();
      }
      EXPECT_LT(Eigen::AngleAxisd(j.origin.linear().transpose() * tj.origin.linear()).angle(), 1e-6) << j.name;
      if (!j.fixed) {
        EXPECT_LT((j.axis - tj.axis).norm(), 1e-6) << j.name;
        // Published limits are degrees with two decimals: 1e-4 rad.
        EXPECT_NEAR(j.lower, tj.lower, 1e-4) << toString(version) << " " << j.name;
        EXPECT_NEAR(j.upper, tj.upper, 1e-4) << toString(version) << " " << j.name;
        EXPECT_EQ(j.mimic, tj.mimic) << j.name;
      }
      ++joints;
    }
    for (const LinkModel& l : ours.links()) {
      if (l.mass == 0) continue;
      const LinkModel& tl = theirs.link(l.name);
      EXPECT_NEAR(l.mass, tl.mass, 1e-12) << toString(version) << " " << l.name;
      EXPECT_LT((l.com - tl.com).norm(), 1e-12) << l.name;
      EXPECT_LT((l.inertia - tl.inertia).cwiseAbs().maxCoeff(), 1e-15) << l.name;
      ++links;
    }
    EXPECT_GE(joints, 38);
    EXPECT_GE(links, 27);
  }
}
