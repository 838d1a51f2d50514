#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "naomo/kinematics/ik.h"
#include "test_util.h"

using namespace naomo;
using naomo_test::kinematics;

namespace {
// Random in-limit leg angles with the knee bent forward (the branch the analytic IK returns).
void randomLeg(const Kinematics& kin, Chain c, std::mt19937& rng, double* q) {
  naomo_test::randomAngles(kin, c, rng, q);
  q[3] = std::uniform_real_distribution<double>(0.0, kin.upper(c, 3))(rng);
}
}  // namespace

TEST(LegIk, RoundTripOverRandomReachablePoses) {
  std::mt19937 rng(10);
  for (NaoVersion v : naomo_test::allVersions()) {
    const Kinematics& kin = kinematics(v);
    for (LegSide side : {LegSide::Left, LegSide::Right}) {
      const Chain c = side == LegSide::Left ? Chain::LLeg : Chain::RLeg;
      double worstP = 0, worstR = 0;
      for (int i = 0; i < 2000 / naomo_test::kScale; ++i) {
        double q[6];
        randomLeg(kin, c, rng, q);
        const Eigen::Isometry3d target = kin.fkUnchecked(c, q);
        const IkResult r = solveLeg(kin, side, target);
        ASSERT_TRUE(r.reachable) << toString(v) << " " << r.note;
        const Eigen::Isometry3d back = kin.fkUnchecked(c, r.q.data());
        worstP = std::max(worstP, (back.translation() - target.translation()).norm());
        worstR = std::max(worstR, rotationAngle(back.linear(), target.linear()));
        ASSERT_TRUE(kin.withinLimits(c, r.q.data()));
      }
      EXPECT_LE(worstP, 1e-6) << toString(v);
      EXPECT_LE(worstR, 1e-6) << toString(v);
    }
  }
}

TEST(LegIk, CoupledHipYawPitch) {
  std::mt19937 rng(11);
  const Kinematics& kin = kinematics(NaoVersion::V40);
  for (int i = 0; i < 300; ++i) {
    double ql[6], qr[6];
    randomLeg(kin, Chain::LLeg, rng, ql);
    randomLeg(kin, Chain::RLeg, rng, qr);
    qr[0] = ql[0];  // one motor
    const LegsIkResult r = solveLegs(kin, kin.fkUnchecked(Chain::LLeg, ql), kin.fkUnchecked(Chain::RLeg, qr), 0.5);
    ASSERT_NEAR(r.hipYawPitch, ql[0], 1e-9);
    ASSERT_TRUE(r.left.reachable && r.right.reachable);
    ASSERT_EQ(r.left.q[0], r.right.q[0]);
  }
  // Inconsistent targets (different yaw per foot): one angle for both, errors reported, not hidden.
  double ql[6] = {-0.4, 0, -0.4, 0.8, -0.4, 0}, qr[6] = {0, 0, -0.4, 0.8, -0.4, 0};
  const LegsIkResult r = solveLegs(kin, kin.fkUnchecked(Chain::LLeg, ql), kin.fkUnchecked(Chain::RLeg, qr), 0.5);
  EXPECT_NEAR(r.hipYawPitch, -0.2, 1e-9);
  EXPECT_FALSE(r.left.reachable);
  EXPECT_FALSE(r.right.reachable);
  EXPECT_GT(r.left.rotationError, 0.01);
  EXPECT_EQ(r.left.q[0], r.right.q[0]);
}

TEST(LegIk, UnreachableTargetsAreReported) {
  const Kinematics& kin = kinematics(NaoVersion::V40);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(0, 0.05, -0.40);  // below the straight leg (0.333 m)
  const IkResult r = solveLeg(kin, LegSide::Left, far);
  EXPECT_FALSE(r.reachable);
  EXPECT_FALSE(r.note.empty());
  EXPECT_TRUE(kin.withinLimits(Chain::LLeg, r.q.data()));
  // The nearest reachable pose: the straight leg, about 67 mm short.
  EXPECT_NEAR(r.positionError, 0.40 - 0.33309, 1e-4);
  EXPECT_NEAR(r.achieved.translation().z(), -0.33309, 1e-4);
  const Eigen::Isometry3d back = kin.fkUnchecked(Chain::LLeg, r.q.data());
  EXPECT_TRUE(back.isApprox(r.achieved, 1e-12));
  // Outside the joint limits (foot turned 80 deg): clamped, refined, reported.
  Eigen::Isometry3d turned = Eigen::Isometry3d::Identity();
  turned.translation() = Eigen::Vector3d(0, 0.05, -0.3);
  turned.linear() = Eigen::AngleAxisd(1.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const IkResult t = solveLeg(kin, LegSide::Left, turned);
  EXPECT_FALSE(t.reachable);
  EXPECT_TRUE(kin.withinLimits(Chain::LLeg, t.q.data()));
  EXPECT_GT(t.rotationError, 0.1);
  Eigen::Isometry3d nan = far;
  nan.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(solveLeg(kin, LegSide::Left, nan), std::invalid_argument);
}

TEST(DlsIk, ConvergesOnEveryChain) {
  std::mt19937 rng(12);
  const Kinematics& kin = kinematics(NaoVersion::V50);
  for (Chain c : {Chain::LLeg, Chain::RLeg}) {
    int ok = 0;
    const int n = 40;
    for (int i = 0; i < n; ++i) {
      double q[6], seed[6];
      randomLeg(kin, c, rng, q);
      for (int k = 0; k < 6; ++k) seed[k] = q[k] + 0.15;
      const IkResult r = solveDls(kin, c, kin.fkUnchecked(c, q), seed);
      ok += r.reachable;
      EXPECT_TRUE(r.achieved.isApprox(kin.fkUnchecked(c, r.q.data()), 1e-12));
    }
    EXPECT_GE(ok, n * 9 / 10) << toString(c);
  }
}

TEST(ArmIk, ReachesRandomHandPositions) {
  std::mt19937 rng(13);
  for (NaoVersion v : {NaoVersion::V32, NaoVersion::V40}) {
    const Kinematics& kin = kinematics(v);
    for (Chain c : {Chain::LArm, Chain::RArm}) {
      int ok = 0;
      const int n = 40;
      for (int i = 0; i < n; ++i) {
        double q[6];
        naomo_test::randomAngles(kin, c, rng, q);
        const Eigen::Vector3d target = kin.fkUnchecked(c, q).translation();
        const IkResult r = solveArm(kin, c, target);
        if (r.reachable) {
          ++ok;
          EXPECT_LE((kin.fkUnchecked(c, r.q.data()).translation() - target).norm(), 1e-6);
          EXPECT_TRUE(kin.withinLimits(c, r.q.data()));
        }
      }
      EXPECT_GE(ok, n * 9 / 10) << toString(v) << " " << toString(c);
    }
    const IkResult far = solveArm(kin, Chain::LArm, Eigen::Vector3d(1, 1, 1));
    EXPECT_FALSE(far.reachable);
    EXPECT_GT(far.positionError, 1.0);
  }
}

TEST(LookAt, CameraAxisPassesThroughTarget) {
  std::mt19937 rng(14);
  for (NaoVersion v : {NaoVersion::V33, NaoVersion::V60}) {
    const Kinematics& kin = kinematics(v);
    for (Chain cam : {Chain::CameraTop, Chain::CameraBottom}) {
      for (int i = 0; i < 200; ++i) {
        // Points on the ground in front of the robot (torso about 0.33 m above it).
        const double r = std::uniform_real_distribution<double>(0.3, 3.0)(rng);
        const double a = std::uniform_real_distribution<double>(-0.6, 0.6)(rng);
        const Eigen::Vector3d p(r * std::cos(a), r * std::sin(a), -0.33);
        const LookAtResult l = lookAt(kin, cam, p);
        const double q[2] = {l.yaw, l.pitch};
        ASSERT_TRUE(kin.withinLimits(cam, q));
        const Eigen::Isometry3d t = kin.fkUnchecked(cam, q);
        const Eigen::Vector3d dir = (p - t.translation()).normalized();
        const double err = std::acos(std::min(1.0, dir.dot(t.linear().col(0))));
        if (l.reachable) {
          ASSERT_LT(err, 1e-6);
        } else {
          ASSERT_GT(l.angleError, 1e-6);
          ASSERT_NEAR(err, l.angleError, 1e-6);
        }
      }
    }
    // Straight up is out of reach for the top camera: clamped to the limit and reported.
    const LookAtResult up = lookAt(kin, Chain::CameraTop, Eigen::Vector3d(0.1, 0, 2.0));
    EXPECT_FALSE(up.reachable);
    EXPECT_NEAR(up.pitch, kin.lower(Chain::CameraTop, 1), 1e-9);
  }
  EXPECT_THROW(lookAt(kinematics(NaoVersion::V40), Chain::LArm, Eigen::Vector3d(1, 0, 0)), std::invalid_argument);
}
