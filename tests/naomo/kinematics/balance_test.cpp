#include <gtest/gtest.h>

#include <cmath>

#include "naomo/kinematics/balance.h"
#include "test_util.h"

using namespace naomo;

TEST(Zmp, CartTableOfASinusoid) {
  // c_x = A sin(w t) at constant height: c_x'' = -w^2 c_x, so p_x = c_x (1 + z w^2 / g).
  const double A = 0.02, w = 3.0, z = 0.26;
  std::vector<ComSample> s;
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.01 * i;
    s.push_back({t, Eigen::Vector3d(A * std::sin(w * t), 0.01, z)});
  }
  const auto p = zmpFromComTrajectory(s);
  ASSERT_EQ(p.size(), s.size());
  for (std::size_t i = 1; i + 1 < s.size(); ++i) {
    EXPECT_NEAR(p[i].x(), s[i].com.x() * (1 + z * w * w / kGravity), 2e-6);
    EXPECT_NEAR(p[i].y(), 0.01, 1e-12);
  }
  EXPECT_THROW(zmpFromComTrajectory({s[0], s[1]}), std::invalid_argument);
  std::vector<ComSample> bad = {s[0], s[2], s[1]};
  EXPECT_THROW(zmpFromComTrajectory(bad), std::invalid_argument);
}

TEST(SupportPolygon, FeetInContactAndStability) {
  const Kinematics& kin = naomo_test::kinematics(NaoVersion::V40);
  JointVector q{};
  const Eigen::Isometry3d toRobot = torsoToRobot(kin, q, ImuAngles{}, Calibration{});
  const auto both = supportPolygon(kin, q, toRobot, true, true);
  // Hull of the 8 FSR points of two parallel feet: the outer sensors; the inner front points lie on
  // the front edge and are dropped, the rear ones differ by 0.6 mm in x so one inner rear point stays.
  ASSERT_EQ(both.size(), 5u);
  double ymin = 1, ymax = -1;
  for (const auto& p : both) {
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  EXPECT_NEAR(ymax, 0.05 + 0.0299, 1e-9);
  EXPECT_NEAR(ymin, -0.05 - 0.0299, 1e-9);
  const auto left = supportPolygon(kin, q, toRobot, true, false);
  ASSERT_EQ(left.size(), 4u);
  EXPECT_TRUE(supportPolygon(kin, q, toRobot, false, false).empty());
  // The CoM of the zero pose projects between the feet: stable on both, not on the left foot alone.
  const Eigen::Vector2d com = (toRobot * kin.com(q)).head<2>();
  EXPECT_TRUE(checkStability(both, com, 0.01).stable);
  EXPECT_FALSE(checkStability(left, com).stable);
  EXPECT_TRUE(checkStability(left, Eigen::Vector2d(0.01, 0.05)).stable);
  // Margin: a point at the centre of a 2x2 square is 1 from each edge.
  const std::vector<Eigen::Vector2d> sq = convexHull({{0, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1}});
  EXPECT_EQ(sq.size(), 4u);
  EXPECT_NEAR(checkStability(sq, Eigen::Vector2d(1, 1)).margin, 1.0, 1e-12);
  EXPECT_NEAR(checkStability(sq, Eigen::Vector2d(3, 1)).margin, -1.0, 1e-12);
}

TEST(SupportFoot, FromFsr) {
  FootPressure p;
  p.left = {0.5, 0.5, 0.5, 0.5};
  p.right = {1.0, 1.0, 0.5, 0.5};
  EXPECT_EQ(supportFootFromFsr(p), SupportFoot::Right);
  p.right = {0, 0, 0, std::nan("")};
  EXPECT_EQ(supportFootFromFsr(p), SupportFoot::Left);
  const auto c = feetInContact(p, 0.2);
  EXPECT_TRUE(c[0]);
  EXPECT_FALSE(c[1]);
}
