// NaoMo's MotionController walking the MuJoCo Nao: short walks that must not fall, with the issue's
// minimum figures (10 cm/s straight, 0.5 rad/s turning) as the bounds, every streamed command inside
// the joint ranges, and the ZMP inside the support polygon in at least 99 % of the walking cycles
// (diagonal walks and fast straight walks at every motion cycle, stops after turning). The longer runs
// (3 m, 20 start-stop cycles) are `naomo walk-sim`'s job (docs/simulation.md); these keep each case to
// a few simulated seconds.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <string>
#include <vector>

#include "naomo/kinematics/balance.h"
#include "naomo/kinematics/kinematics.h"
#include "naomo/model/robot_model.h"
#include "naomo/motion/motion_controller.h"
#include "naomo/sim/mujoco_backend.h"

namespace {

using naomo::motion::MotionController;
using naomo::motion::MotionState;
using naomo::sim::MuJoCoBackend;

constexpr double kPi = 3.14159265358979323846;

struct Rig {
  naomo::Kinematics kin{naomo::RobotModel::load(naomo::NaoVersion::V40, NAOMO_MODEL_DIR)};
  std::unique_ptr<MuJoCoBackend> sim;
  std::unique_ptr<MotionController> mc;
  naomo::dcm::SensorFrame frame;
  bool fell = false;
  double yaw = 0, prevYaw = 0;
  // The ZMP measure of `naomo walk-sim` (tools/naomo/walk_sim_command.cpp): the cart-table ZMP of the
  // simulated whole-body CoM two cycles back (second differences over +-2 cycles) against the convex
  // hull of the corners of the soles that touch the floor, counted in the cycles the controller walks.
  std::deque<naomo::sim::SimTruth> history;
  int zmpCycles = 0, zmpInside = 0;
  double minZmpMargin = 1;

  explicit Rig(int cycleMs = 20) {
    naomo::sim::MuJoCoOptions o;
    o.modelFile = std::string(NAOMO_MJCF_DIR) + "/naoV40.xml";
    o.period_us = cycleMs * 1000;
    sim = std::make_unique<MuJoCoBackend>(o);
    naomo::motion::MotionConfig cfg;
    cfg.cycleMs = cycleMs;
    mc = std::make_unique<MotionController>(kin, cfg);
    sim->reset(naomo::sim::StartPose::Standing, mc->walk().standPose(), 1.0f);
    run(2.0);  // Init: stiffen and settle into the stand pose
  }
  void run(double seconds) {
    const int n = static_cast<int>(std::lround(seconds / mc->dt()));
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(sim->cycle(frame, 0), naomo::dcm::CycleStatus::Ok) << sim->lastError();
      mc->cycle(frame, *sim);
      const auto t = sim->truth();
      double d = t.yaw - prevYaw;
      while (d > kPi) d -= 2 * kPi;
      while (d < -kPi) d += 2 * kPi;
      yaw += d;
      prevYaw = t.yaw;
      if (std::fabs(t.roll) > 0.8 || std::fabs(t.pitch) > 0.8 || t.otherContact) fell = true;
      measureZmp(t);
    }
  }
  void measureZmp(const naomo::sim::SimTruth& t) {
    history.push_back(t);
    if (history.size() > 5) history.pop_front();
    if (history.size() < 5 || mc->state() != MotionState::Walk) return;
    const auto &a = history[0], &b = history[2], &c = history[4];
    const double h = 2 * mc->dt();
    const Eigen::Vector2d zmp = naomo::zmpCartTable(b.com, (c.com - 2 * b.com + a.com) / (h * h));
    std::vector<Eigen::Vector2d> pts;
    for (std::size_t k = 0; k < 4; ++k) {
      if (b.leftFootContact) pts.push_back(b.soleCorners[k]);
      if (b.rightFootContact) pts.push_back(b.soleCorners[4 + k]);
    }
    const auto poly = naomo::convexHull(pts);
    if (poly.size() < 3) return;
    const auto st = naomo::checkStability(poly, zmp);
    ++zmpCycles;
    zmpInside += st.stable ? 1 : 0;
    minZmpMargin = std::min(minZmpMargin, st.margin);
  }
  double zmpRatio() const { return zmpCycles ? static_cast<double>(zmpInside) / zmpCycles : 0.0; }
  // Stops the walk and waits (at most 3 s) until the controller stands in double support.
  void stop() {
    mc->setWalkVelocity(0, 0, 0);
    for (int k = 0; k < 150 && !(mc->walk().standing() && mc->state() == MotionState::Stand); ++k) run(0.02);
  }
  void standStill() {
    prevYaw = sim->truth().yaw;
    yaw = 0;
  }
};

TEST(MuJoCoWalk, TheControllerSeesLyingOnTheFrontAndBack) {
  // Fall detection from the simulated IMU and FSRs (the stand-up itself: docs/simulation.md).
  const naomo::Kinematics kin(naomo::RobotModel::load(naomo::NaoVersion::V40, NAOMO_MODEL_DIR));
  naomo::sim::MuJoCoOptions o;
  o.modelFile = std::string(NAOMO_MJCF_DIR) + "/naoV40.xml";
  MuJoCoBackend sim(o);
  for (auto pose : {naomo::sim::StartPose::LyingFront, naomo::sim::StartPose::LyingBack}) {
    sim.reset(pose, MuJoCoBackend::lyingPose(), 0.1f);
    MotionController mc(kin);
    naomo::dcm::SensorFrame f;
    bool lying = false;
    for (int c = 0; c < 50 && !lying; ++c) {
      sim.cycle(f, 0);
      mc.cycle(f, sim);
      lying = mc.state() == MotionState::Lying || mc.state() == MotionState::StandUp;
    }
    EXPECT_TRUE(lying) << naomo::sim::toString(pose) << ": " << naomo::motion::toString(mc.state());
    EXPECT_EQ(mc.status().fall, pose == naomo::sim::StartPose::LyingFront ? naomo::motion::FallDirection::Front
                                                                          : naomo::motion::FallDirection::Back)
        << naomo::sim::toString(pose) << ": " << naomo::motion::toString(mc.status().fall);
  }
}

TEST(MuJoCoWalk, StandsAfterInit) {
  Rig r;
  EXPECT_EQ(r.mc->state(), MotionState::Stand);
  EXPECT_FALSE(r.fell);
  const auto t = r.sim->truth();
  EXPECT_TRUE(t.leftFootContact && t.rightFootContact);
}

TEST(MuJoCoWalk, WalksStraightAtTenCentimetresPerSecondAtLeast) {
  Rig r;
  const Eigen::Vector3d start = r.sim->truth().com;
  r.mc->setWalkVelocity(0.15, 0, 0);
  r.run(4.0);
  const Eigen::Vector3d end = r.sim->truth().com;
  EXPECT_FALSE(r.fell);
  EXPECT_GE(end.x() - start.x(), 0.10 * 4.0) << "slower than 10 cm/s";
  EXPECT_LT(std::fabs(end.y() - start.y()), 0.1);
  EXPECT_LT(r.sim->maxCommandLimitViolation(), 1e-6);
}

TEST(MuJoCoWalk, TurnsAtHalfARadianPerSecondAtLeast) {
  Rig r;
  r.mc->setWalkVelocity(0, 0, 0.6);
  r.run(1.0);  // the first steps, accelerating
  r.standStill();
  r.run(3.0);
  EXPECT_FALSE(r.fell);
  EXPECT_GE(r.yaw, 0.5 * 3.0) << "turned " << r.yaw << " rad in 3 s";
  EXPECT_LT(r.sim->maxCommandLimitViolation(), 1e-6);
}

TEST(MuJoCoWalk, StartsAndStopsWithoutFalling) {
  Rig r;
  for (int c = 0; c < 3; ++c) {
    r.mc->setWalkVelocity(0.15, 0.0, 0.2);
    r.run(1.2);
    r.mc->setWalkVelocity(0, 0, 0);
    // The walk finishes its step and closes the feet: standing again within 3 s.
    for (int k = 0; k < 150 && !(r.mc->walk().standing() && r.mc->state() == MotionState::Stand); ++k) r.run(0.02);
    EXPECT_TRUE(r.mc->walk().standing()) << "cycle " << c;
    r.run(0.2);
  }
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.mc->state(), MotionState::Stand);
}

// The diagonal walk (0.1 m/s at 45 degrees, the walk-sim default) at each motion cycle: the leading
// foot steps out sideways and lands while the ZMP moves onto it.
class MuJoCoWalkCycle : public ::testing::TestWithParam<int> {};

TEST_P(MuJoCoWalkCycle, DiagonalWalkKeepsTheZmpInsideTheSupportPolygon) {
  Rig r(GetParam());
  const Eigen::Vector3d start = r.sim->truth().com;
  r.mc->setWalkVelocity(0.1 * std::sqrt(0.5), 0.1 * std::sqrt(0.5), 0);
  r.run(3.0);
  r.stop();
  const Eigen::Vector3d end = r.sim->truth().com;
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.mc->state(), MotionState::Stand);
  // 3 s at 7 cm/s each way less the acceleration ramp: well over 10 cm forward and to the left.
  EXPECT_GT(end.x() - start.x(), 0.10);
  EXPECT_GT(end.y() - start.y(), 0.10);
  EXPECT_GT(r.zmpCycles, static_cast<int>(2.5 / r.mc->dt()));
  EXPECT_GE(r.zmpRatio(), 0.99) << r.zmpInside << " of " << r.zmpCycles << " cycles, worst margin " << r.minZmpMargin
                                << " m";
  // Not just inside: at least 5 mm inside in every walking cycle (the whole-body CoM tracking).
  EXPECT_GT(r.minZmpMargin, 0.005);
  EXPECT_LT(r.sim->maxCommandLimitViolation(), 1e-6);
}

// Straight at 0.237 m/s commanded (the issue asks for 0.20 m/s at least) at each motion cycle.
TEST_P(MuJoCoWalkCycle, FastStraightWalkKeepsTheZmpInsideTheSupportPolygon) {
  Rig r(GetParam());
  r.mc->setWalkVelocity(0.237, 0, 0);
  r.run(1.0);  // accelerating (0.4 m/s^2)
  const Eigen::Vector3d start = r.sim->truth().com;
  r.run(2.0);
  const Eigen::Vector3d end = r.sim->truth().com;
  r.stop();
  EXPECT_FALSE(r.fell);
  EXPECT_GE((end.x() - start.x()) / 2.0, 0.20) << "slower than 20 cm/s";
  EXPECT_GE(r.zmpRatio(), 0.99) << r.zmpInside << " of " << r.zmpCycles << " cycles, worst margin " << r.minZmpMargin
                                << " m";
  // Not just inside: at least 5 mm inside in every walking cycle (the whole-body CoM tracking).
  EXPECT_GT(r.minZmpMargin, 0.005);
  EXPECT_LT(r.sim->maxCommandLimitViolation(), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Cycles, MuJoCoWalkCycle, ::testing::Values(20, 12, 10),
                         [](const ::testing::TestParamInfo<int>& i) { return std::to_string(i.param) + "ms"; });

// Stops from a 0.6 rad/s turn requested at three different points of the step: the walk plans the
// stop as soon as it is asked for (the velocity ramp-down in the preview), so none rocks the robot over.
TEST(MuJoCoWalk, StopsAfterTurningAtAnyPointOfTheStep) {
  Rig r;
  for (double turnS : {2.0, 2.1, 2.2}) {
    r.mc->setWalkVelocity(0, 0, 0.6);
    r.run(turnS);
    r.stop();
    EXPECT_TRUE(r.mc->walk().standing()) << "after " << turnS << " s of turning";
    r.run(0.5);
    EXPECT_FALSE(r.fell) << "after " << turnS << " s of turning";
  }
  EXPECT_EQ(r.mc->state(), MotionState::Stand);
  EXPECT_GE(r.zmpRatio(), 0.99) << r.zmpInside << " of " << r.zmpCycles << " cycles, worst margin " << r.minZmpMargin
                                << " m";
}

}  // namespace
