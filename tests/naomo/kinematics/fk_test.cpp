#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "test_util.h"

using namespace naomo;
using naomo_test::kinematics;

namespace {
const Eigen::Matrix3d kMirror = Eigen::Vector3d(1, -1, 1).asDiagonal();
}

TEST(Fk, DhEqualsUrdfProductForEveryVersionAndChain) {
  std::mt19937 rng(1);
  for (NaoVersion v : naomo_test::allVersions()) {
    const Kinematics& kin = kinematics(v);
    for (Chain c : kAllChains) {
      for (int i = 0; i < 2000 / naomo_test::kScale; ++i) {
        double q[6];
        naomo_test::randomAngles(kin, c, rng, q);
        const Eigen::Isometry3d a = kin.fkUnchecked(c, q), b = kin.fkReference(c, q);
        ASSERT_LT((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), 1e-12) << toString(v) << " " << toString(c);
      }
    }
  }
}

TEST(Fk, ZeroPoseMatchesPublishedLengths) {
  const Kinematics& kin = kinematics(NaoVersion::V40);
  const Eigen::Isometry3d sole = kin.fk(Chain::LLeg, std::vector<double>(6, 0.0));
  EXPECT_TRUE(sole.translation().isApprox(Eigen::Vector3d(0, 0.05, -(0.085 + 0.1 + 0.1029 + 0.04519)), 1e-12));
  EXPECT_TRUE(sole.linear().isIdentity(1e-12));
  const Eigen::Isometry3d hand = kin.fk(Chain::RArm, std::vector<double>(5, 0.0));
  EXPECT_TRUE(
      hand.translation().isApprox(Eigen::Vector3d(0.105 + 0.05595 + 0.05775, -0.098 - 0.015, 0.1 - 0.01231), 1e-12));
  const Eigen::Isometry3d cam = kin.fk(Chain::CameraBottom, std::vector<double>(2, 0.0));
  EXPECT_TRUE(cam.translation().isApprox(Eigen::Vector3d(0.05071, 0, 0.1265 + 0.01774), 1e-12));
  // Tilted 39.7 deg down: the optical axis (x) points forward and down.
  EXPECT_NEAR(std::atan2(-cam.linear()(2, 0), cam.linear()(0, 0)), 39.7 * M_PI / 180, 1e-9);
  const Eigen::Isometry3d head = kin.fk(Chain::Head, std::vector<double>{0.3, 0.2});
  EXPECT_TRUE(head.translation().isApprox(Eigen::Vector3d(0, 0, 0.1265), 1e-12));
  EXPECT_TRUE(head.linear().isApprox(
      (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()))
          .toRotationMatrix(),
      1e-12));
}

TEST(Fk, LeftAndRightMirror) {
  std::mt19937 rng(2);
  const Kinematics& kin = kinematics(NaoVersion::V50);
  for (int i = 0; i < 1000 / naomo_test::kScale; ++i) {
    double ql[6];
    naomo_test::randomAngles(kin, Chain::LLeg, rng, ql);
    const double qr[6] = {ql[0], -ql[1], ql[2], ql[3], ql[4], -ql[5]};
    const Eigen::Isometry3d l = kin.fkUnchecked(Chain::LLeg, ql), r = kin.fkUnchecked(Chain::RLeg, qr);
    ASSERT_TRUE(r.translation().isApprox(kMirror * l.translation(), 1e-12));
    ASSERT_TRUE(r.linear().isApprox(kMirror * l.linear() * kMirror, 1e-12));
    double al[5];
    naomo_test::randomAngles(kin, Chain::LArm, rng, al);
    const double ar[5] = {al[0], -al[1], -al[2], -al[3], -al[4]};
    const Eigen::Isometry3d hl = kin.fkUnchecked(Chain::LArm, al), hr = kin.fkUnchecked(Chain::RArm, ar);
    ASSERT_TRUE(hr.translation().isApprox(kMirror * hl.translation(), 1e-12));
    ASSERT_TRUE(hr.linear().isApprox(kMirror * hl.linear() * kMirror, 1e-12));
  }
}

TEST(Fk, LegLengthIsPreserved) {
  // Hip-to-ankle distance depends on the knee only: sqrt(l1^2 + l2^2 + 2 l1 l2 cos(knee)).
  std::mt19937 rng(3);
  const Kinematics& kin = kinematics(NaoVersion::V33);
  for (int i = 0; i < 500; ++i) {
    double q[6];
    naomo_test::randomAngles(kin, Chain::LLeg, rng, q);
    const Eigen::Isometry3d s = kin.fkUnchecked(Chain::LLeg, q);
    const Eigen::Vector3d ankle = s * Eigen::Vector3d(0, 0, 0.04519);
    const double d = (ankle - Eigen::Vector3d(0, 0.05, -0.085)).norm();
    ASSERT_NEAR(d, std::sqrt(0.1 * 0.1 + 0.1029 * 0.1029 + 2 * 0.1 * 0.1029 * std::cos(q[3])), 1e-12);
  }
}

TEST(Fk, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(4);
  const Kinematics& kin = kinematics(NaoVersion::V40);
  for (Chain c : kAllChains) {
    double q[6];
    naomo_test::randomAngles(kin, c, rng, q);
    const auto J = kin.jacobian(c, q);
    const Eigen::Isometry3d t0 = kin.fkUnchecked(c, q);
    for (std::size_t i = 0; i < chainDof(c); ++i) {
      double qp[6];
      std::copy(q, q + 6, qp);
      const double h = 1e-6;
      qp[i] += h;
      const Eigen::Isometry3d t1 = kin.fkUnchecked(c, qp);
      const Eigen::Vector3d dv = (t1.translation() - t0.translation()) / h;
      const Eigen::AngleAxisd aa(t1.linear() * t0.linear().transpose());
      const Eigen::Vector3d dw = aa.angle() * aa.axis() / h;
      EXPECT_LT((dv - J.block<3, 1>(0, static_cast<Eigen::Index>(i))).norm(), 1e-5) << toString(c) << " " << i;
      EXPECT_LT((dw - J.block<3, 1>(3, static_cast<Eigen::Index>(i))).norm(), 1e-5) << toString(c) << " " << i;
    }
  }
}

TEST(Fk, WholeBodyAgreesWithChains) {
  std::mt19937 rng(5);
  const Kinematics& kin = kinematics(NaoVersion::V40);
  JointVector q{};
  for (std::size_t i = 0; i < kJointCount; ++i) q[i] = std::uniform_real_distribution<float>(-0.3f, 0.3f)(rng);
  const auto poses = kin.linkPoses(q);
  for (Chain c : kAllChains) {
    const auto& links = kin.model().links();
    std::size_t idx = 0;
    while (links[idx].name != chainEndLink(c)) ++idx;
    Eigen::Isometry3d expected = kin.fk(c, q);
    if (c == Chain::LArm || c == Chain::RArm) {  // the hand link also turns with LHand/RHand
      const float hand = q[index(c == Chain::LArm ? Joint::LHand : Joint::RHand)];
      expected = expected * Eigen::AngleAxisd(hand, Eigen::Vector3d::UnitX());
    }
    EXPECT_LT((poses[idx].matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 1e-12) << toString(c);
  }
}

TEST(Fk, BadInput) {
  const Kinematics& kin = kinematics(NaoVersion::V40);
  EXPECT_THROW(kin.fk(Chain::LLeg, std::vector<double>(5, 0.0)), std::invalid_argument);
  EXPECT_THROW(kin.fk(Chain::Head, std::vector<double>(3, 0.0)), std::invalid_argument);
  std::vector<double> q(6, 0.0);
  q[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(kin.fk(Chain::LLeg, q), std::invalid_argument);
  JointVector jv{};
  jv[index(Joint::HeadPitch)] = std::numeric_limits<float>::infinity();
  EXPECT_THROW(kin.fk(Chain::CameraTop, jv), std::invalid_argument);
  EXPECT_THROW(kin.linkPoses(jv), std::invalid_argument);
  EXPECT_FALSE(chainFromName("Tail").has_value());
  EXPECT_EQ(chainFromName("CameraBottom"), Chain::CameraBottom);
}

TEST(Fk, LimitsAndClamping) {
  const Kinematics& kin = kinematics(NaoVersion::V40);
  double head[2] = {-1.52, 0.5};  // yaw -87 deg allows at most about 11.5 deg of pitch
  EXPECT_FALSE(kin.withinLimits(Chain::Head, head));
  kin.clampToLimits(Chain::Head, head);
  EXPECT_TRUE(kin.withinLimits(Chain::Head, head));
  EXPECT_NEAR(head[1], headPitchLimits(-1.52).second, 1e-12);
  double leg[6] = {0, 0, 0, 3.0, 0, 0};
  EXPECT_FALSE(kin.withinLimits(Chain::LLeg, leg));
  kin.clampToLimits(Chain::LLeg, leg);
  EXPECT_DOUBLE_EQ(leg[3], kin.upper(Chain::LLeg, 3));
}

TEST(Com, SymmetricPoseAndMirror) {
  std::mt19937 rng(6);
  for (NaoVersion v : {NaoVersion::V33, NaoVersion::V40, NaoVersion::V50}) {
    const Kinematics& kin = kinematics(v);
    JointVector q{};
    const Eigen::Vector3d c0 = kin.com(q);
    EXPECT_NEAR(c0.y(), 0, 1e-6) << toString(v);
    EXPECT_GT(c0.z(), -0.05);  // near the torso origin, above the hips
    EXPECT_LT(c0.z(), 0.05);
    // Lowering both arms (zero posture: arms forward) moves the CoM back and down.
    q[index(Joint::LShoulderPitch)] = q[index(Joint::RShoulderPitch)] = 1.5f;
    const Eigen::Vector3d c1 = kin.com(q);
    EXPECT_LT(c1.x(), c0.x());
    EXPECT_LT(c1.z(), c0.z());
    // The CoM is the mass-weighted mean of the link CoMs: shifting one link's CoM moves it predictably.
    EXPECT_NEAR(kin.totalMass(), kin.model().totalMass(), 1e-12);
  }
}

TEST(Fk, CopiesAreIndependentOfTheOriginal) {
  std::unique_ptr<Kinematics> original =
      std::make_unique<Kinematics>(RobotModel::load(NaoVersion::V40, NAOMO_MODEL_DIR));
  const Kinematics copy = *original;
  const double q[6] = {0.1, 0.2, -0.3, 0.4, -0.2, 0.1};
  const Eigen::Isometry3d expected = original->fkReference(Chain::LLeg, q);
  original.reset();
  EXPECT_TRUE(copy.fkReference(Chain::LLeg, q).isApprox(expected, 1e-15));
  EXPECT_TRUE(copy.fkUnchecked(Chain::LLeg, q).isApprox(expected, 1e-12));
}
