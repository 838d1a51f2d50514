// The walk engine: the preview controller tracks a ZMP reference, the footsteps follow the command,
// the ZMP of the planned CoM stays inside the support polygon, the IK reaches the feet.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "motion_test_util.h"
#include "naomo/kinematics/balance.h"
#include "naomo/motion/walk_engine.h"

using namespace naomo;
using namespace naomo::motion;
using naomo_motion_test::kin;

TEST(Preview, TracksAStepOfTheZmpReference) {
  PreviewController pc;
  const double dt = 0.02, zc = 0.26;
  pc.design(dt, zc, 60, 1.0, 1e-6);
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  double e = 0;
  std::vector<double> ref(61);
  double maxZmp = -1;
  std::vector<ComSample> samples;
  for (int k = 0; k < 300; ++k) {
    for (std::size_t j = 0; j < ref.size(); ++j) ref[j] = (k + static_cast<int>(j)) >= 100 ? 0.05 : 0.0;
    const double z = pc.step(x, e, ref.data());
    maxZmp = std::max(maxZmp, z);
    samples.push_back({(k + 1) * dt, Eigen::Vector3d(x(0), 0, zc)});
  }
  // Settled on the new reference; the CoM started moving before the step (preview).
  EXPECT_NEAR(x(0), 0.05, 1e-3);
  EXPECT_NEAR(pc.zmpOf(x), 0.05, 1e-3);
  EXPECT_LT(maxZmp, 0.06);
  // The cart-table ZMP of the CoM trajectory (independent formula, balance.h) matches the controller's.
  const auto z = zmpFromComTrajectory(samples);
  EXPECT_NEAR(z[200].x(), 0.05, 2e-3);
  EXPECT_GT(samples[95].com.x(), 0.001);  // moved ahead of the step at k = 100
}

TEST(Preview, RejectsBadDesigns) {
  PreviewController pc;
  EXPECT_THROW(pc.design(0, 0.26, 50, 1, 1e-6), std::invalid_argument);
  EXPECT_THROW(pc.design(0.02, -1, 50, 1, 1e-6), std::invalid_argument);
  EXPECT_THROW(pc.design(0.02, 0.26, 1, 1, 1e-6), std::invalid_argument);
}

TEST(Pose2, ComposeAndRelativeAreInverse) {
  const Pose2 a{0.3, -0.2, 0.7}, b{0.1, 0.05, -0.3};
  const Pose2 c = compose(a, b);
  const Pose2 r = relative(a, c);
  EXPECT_NEAR(r.x, b.x, 1e-12);
  EXPECT_NEAR(r.y, b.y, 1e-12);
  EXPECT_NEAR(r.theta, b.theta, 1e-12);
}

namespace {
struct WalkRun {
  double x = 0, y = 0, theta = 0;
  std::size_t cycles = 0, inside = 0, unreachable = 0, steps = 0;
  double worstMargin = 1;
};

// Runs the engine alone (no backend) at a command for `seconds`, then stops; checks the ZMP of the
// LIPM against the polygon of the planned support feet (FSR points) every cycle.
WalkRun walkFor(const Velocity& v, double seconds, double dt = 0.02) {
  WalkEngine w(kin(), WalkParameters{}, dt);
  WalkRun r;
  JointVector q = w.standPose();
  const int n = static_cast<int>(seconds / dt);
  for (int k = 0; k < n + static_cast<int>(3.0 / dt); ++k) {
    w.setTarget(k < n ? v : Velocity{});
    w.step(q);
    const WalkState& s = w.state();
    // The support polygon from the model's FSR frames with the planned foot poses.
    std::vector<Eigen::Vector2d> pts;
    for (int f = 0; f < 2; ++f) {
      if (!(f == 0 ? s.leftSupport : s.rightSupport)) continue;
      const Pose2& p = f == 0 ? s.leftFoot : s.rightFoot;
      for (double fx : {0.07025, -0.03025})
        for (double fy : {0.0299, -0.0231}) {
          const Pose2 c = compose(p, {fx, f == 0 ? fy : -fy, 0});
          pts.emplace_back(c.x, c.y);
        }
    }
    const Stability st = checkStability(convexHull(pts), s.zmp);
    ++r.cycles;
    if (st.stable) ++r.inside;
    r.worstMargin = std::min(r.worstMargin, st.margin);
    if (!s.ikReachable) ++r.unreachable;
  }
  EXPECT_TRUE(w.standing()) << "did not come to rest";
  r.x = w.state().odometry.x;
  r.y = w.state().odometry.y;
  r.theta = w.state().odometry.theta;
  r.steps = w.state().steps;
  return r;
}
}  // namespace

TEST(WalkEngine, StraightCoversTheCommandedDistance) {
  const WalkRun r = walkFor({0.2, 0, 0}, 4.0);
  // 4 s at 0.2 m/s minus the acceleration ramps (0.5 s at 0.4 m/s^2 each way) and the first half
  // step: between 0.6 and 0.85 m.
  EXPECT_GT(r.x, 0.6);
  EXPECT_LT(r.x, 0.85);
  EXPECT_NEAR(r.y, 0, 0.01);
  EXPECT_NEAR(r.theta, 0, 0.01);
  EXPECT_GE(static_cast<double>(r.inside) / r.cycles, 0.99) << "worst margin " << r.worstMargin;
  EXPECT_EQ(r.unreachable, 0u);
  EXPECT_GT(r.steps, 10u);
}

TEST(WalkEngine, TurnsSidestepsDiagonalAndArc) {
  const WalkRun turn = walkFor({0, 0, 0.5}, 4.0);
  EXPECT_GT(turn.theta, 1.2);  // 4 s at 0.5 rad/s minus ramps: about 1.9 rad
  EXPECT_LT(turn.theta, 2.2);
  EXPECT_NEAR(turn.x, 0, 0.03);
  EXPECT_GE(static_cast<double>(turn.inside) / turn.cycles, 0.99);
  const WalkRun side = walkFor({0, 0.08, 0}, 3.0);
  EXPECT_GT(side.y, 0.15);
  EXPECT_NEAR(side.x, 0, 0.02);
  EXPECT_GE(static_cast<double>(side.inside) / side.cycles, 0.99);
  const WalkRun diag = walkFor({0.1, 0.05, 0}, 3.0);
  EXPECT_GT(diag.x, 0.2);
  EXPECT_GT(diag.y, 0.08);
  EXPECT_GE(static_cast<double>(diag.inside) / diag.cycles, 0.99);
  const WalkRun arc = walkFor({0.12, 0, 0.3}, 4.0);
  EXPECT_GT(arc.theta, 0.7);
  EXPECT_GT(arc.x, 0.2);
  EXPECT_GT(arc.y, 0.03);  // curving left
  EXPECT_GE(static_cast<double>(arc.inside) / arc.cycles, 0.99);
  EXPECT_EQ(turn.unreachable + side.unreachable + diag.unreachable + arc.unreachable, 0u);
}

TEST(WalkEngine, WorksAtTenAndTwelveMilliseconds) {
  for (double dt : {0.01, 0.012}) {
    const WalkRun r = walkFor({0.15, 0, 0}, 3.0, dt);
    EXPECT_GT(r.x, 0.3) << dt;
    EXPECT_GE(static_cast<double>(r.inside) / r.cycles, 0.99) << dt;
  }
}

TEST(WalkEngine, AtRestTheLegsHoldTheStandPose) {
  WalkEngine w(kin(), WalkParameters{}, 0.02);
  JointVector q = w.standPose(), s = q;
  for (int i = 0; i < 20; ++i) w.step(q);
  for (std::size_t i = 0; i < kJointCount; ++i) EXPECT_NEAR(q[i], s[i], 1e-4) << kJointNames[i];
  EXPECT_TRUE(w.standing());
  // The stand pose is bent-kneed and puts the soles flat: both feet at the requested separation.
  const Eigen::Isometry3d l = kin().fk(Chain::LLeg, s), r = kin().fk(Chain::RLeg, s);
  EXPECT_NEAR(l.translation().y() - r.translation().y(), WalkParameters{}.footSeparation, 1e-4);
  EXPECT_GT(s[index(Joint::LKneePitch)], 0.3f);
}

TEST(WalkEngine, ComOfIsTheModelsWholeBodyCom) {
  // The walk's allocation-free CoM against Kinematics::com (the reference) at random joint angles.
  WalkEngine w(kin(), WalkParameters{}, 0.02);
  std::mt19937 rng(8);
  for (int k = 0; k < 50; ++k) {
    JointVector q{};
    for (std::size_t i = 0; i < kJointCount; ++i) {
      const auto& j = kin().model().joint(kJointNames[i]);
      q[i] = static_cast<float>(std::uniform_real_distribution<double>(j.lower, j.upper)(rng));
    }
    q[index(Joint::RHipYawPitch)] = q[index(Joint::LHipYawPitch)];
    const Eigen::Vector3d a = w.comOf(q), b = kin().com(q);
    EXPECT_NEAR((a - b).norm(), 0.0, 1e-9) << "sample " << k;
  }
}

namespace {
// The largest distance (m) on the ground between the whole-body CoM of the commanded legs (placed by
// the torso pose the engine used) and the LIPM's CoM, over a walk at v.
double worstComError(const Velocity& v, bool tracking, double dt = 0.02) {
  WalkParameters p;
  p.comTracking = tracking;
  WalkEngine w(kin(), p, dt);
  JointVector q = w.standPose();
  double worst = 0;
  const int n = static_cast<int>(2.0 / dt);
  for (int k = 0; k < n + static_cast<int>(1.5 / dt); ++k) {
    w.setTarget(k < n ? v : Velocity{});
    w.step(q);
    const Eigen::Vector3d c = w.torsoPose() * kin().com(q);
    worst = std::max(worst, (c.head<2>() - w.state().com).norm());
  }
  return worst;
}
}  // namespace

TEST(WalkEngine, TheWholeBodyComFollowsThePendulum) {
  // The swing leg's mass moves the robot's CoM away from a fixed point of the torso; the engine moves
  // the torso so that the whole body's CoM is where the preview controller put the LIPM's (within 1 mm,
  // against several mm with the stand pose's fixed offset).
  for (const Velocity& v : {Velocity{0.237, 0, 0}, Velocity{0.07, 0.07, 0}, Velocity{0, 0, 0.6}}) {
    EXPECT_LT(worstComError(v, true), 0.001) << v.vx << " " << v.vy << " " << v.omega;
    EXPECT_LT(worstComError(v, true, 0.01), 0.001) << v.vx << " " << v.vy << " " << v.omega << " at 10 ms";
  }
  EXPECT_GT(worstComError({0.237, 0, 0}, false), 0.003);
}

TEST(WalkEngine, AStopAtAnyPointOfTheStepKeepsThePlannedZmpInside) {
  // The stop request at every cycle of two steps of a 0.6 rad/s turn: the plan ramps the velocity down
  // in the preview at once, so the LIPM's ZMP stays in the planned support polygon in 99 % of the cycles
  // after the request. Every third phase under qemu and in the Debug build (slower).
  const double dt = 0.02;
  const int stepCycles = 15, stride = naomo_motion_test::kScale == 4 ? 1 : 3;
  std::size_t cycles = 0, inside = 0;
  for (int off = 0; off < 2 * stepCycles; off += stride) {
    WalkEngine w(kin(), WalkParameters{}, dt);
    JointVector q = w.standPose();
    const int n = static_cast<int>(1.0 / dt) + off;
    for (int k = 0; k < n + static_cast<int>(2.5 / dt); ++k) {
      w.setTarget(k < n ? Velocity{0, 0, 0.6} : Velocity{});
      w.step(q);
      if (k < n) continue;
      const WalkState& s = w.state();
      std::vector<Eigen::Vector2d> pts;
      for (int f = 0; f < 2; ++f) {
        if (!(f == 0 ? s.leftSupport : s.rightSupport)) continue;
        const Pose2& p = f == 0 ? s.leftFoot : s.rightFoot;
        for (double fx : {0.07025, -0.03025})
          for (double fy : {0.0299, -0.0231}) {
            const Pose2 c = compose(p, {fx, f == 0 ? fy : -fy, 0});
            pts.emplace_back(c.x, c.y);
          }
      }
      ++cycles;
      inside += checkStability(convexHull(pts), s.zmp).stable ? 1 : 0;
    }
    EXPECT_TRUE(w.standing()) << "stop after " << off << " cycles";
  }
  EXPECT_GE(static_cast<double>(inside) / static_cast<double>(cycles), 0.99) << inside << " of " << cycles;
}

TEST(WalkEngine, RejectsBadComIterations) {
  WalkParameters p;
  p.comIterations = -1;
  EXPECT_THROW(WalkEngine(kin(), p, 0.02), std::invalid_argument);
  p.comIterations = 5;
  EXPECT_THROW(WalkEngine(kin(), p, 0.02), std::invalid_argument);
}
