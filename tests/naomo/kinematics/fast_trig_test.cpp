// naomo::sinCos (the FK hot path's sin and cos) against std::sin and std::cos, and the FK with angles far
// outside the joint limits (where it takes the reduction's large-k branch or the std fallback) against
// the plain URDF product.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "naomo/kinematics/fast_trig.h"
#include "test_util.h"

using namespace naomo;

namespace {
double sinErr(double x) {
  double s, c;
  sinCos(x, &s, &c);
  return std::fabs(s - std::sin(x));
}
double cosErr(double x) {
  double s, c;
  sinCos(x, &s, &c);
  return std::fabs(c - std::cos(x));
}
}  // namespace

TEST(FastTrig, AgreesWithStdOverTheJointRange) {
  // Every joint of every Nao lies within [-2.1, 2.1] rad; this covers [-4, 4] (all four quadrants and
  // the pi/4 boundaries between them) densely. 4.5e-16 is 2 ulp of 1 (|sin|, |cos| <= 1).
  double worstS = 0, worstC = 0;
  const int n = 200000 / naomo_test::kScale;
  for (int i = 0; i <= n; ++i) {
    const double x = -4.0 + 8.0 * i / n;
    worstS = std::max(worstS, sinErr(x));
    worstC = std::max(worstC, cosErr(x));
  }
  for (int k = -8; k <= 8; ++k) {  // exactly at and next to the quadrant boundaries
    for (double x : {k * M_PI / 4, std::nextafter(k * M_PI / 4, 10.0), std::nextafter(k * M_PI / 4, -10.0)}) {
      worstS = std::max(worstS, sinErr(x));
      worstC = std::max(worstC, cosErr(x));
    }
  }
  EXPECT_LE(worstS, 4.5e-16);
  EXPECT_LE(worstC, 4.5e-16);
  std::printf("sinCos vs std over [-4, 4]: sin %.2e, cos %.2e\n", worstS, worstC);
}

TEST(FastTrig, LargeAnglesAndSpecialValues) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-1e5, 1e5);
  double worst = 0;
  for (int i = 0; i < 20000 / naomo_test::kScale; ++i) {
    const double x = d(rng);
    worst = std::max({worst, sinErr(x), cosErr(x)});
  }
  // The reduction's error grows with k (k * 2^-53 * the third part of pi/2), still far below 1e-12.
  EXPECT_LE(worst, 1e-14);
  for (double x : {1e5, -1e5, 1.5e5, -3e7, 1e300}) {  // the edge and the std fallback
    EXPECT_LE(sinErr(x), 1e-14) << x;
    EXPECT_LE(cosErr(x), 1e-14) << x;
  }
  double s = 0, c = 0;
  sinCos(0.0, &s, &c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
  for (double x : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()}) {
    sinCos(x, &s, &c);
    EXPECT_TRUE(std::isnan(s) && std::isnan(c)) << x;
  }
}

TEST(FastTrig, FkOutsideTheLimitsEqualsUrdfProduct) {
  // fkUnchecked is defined for every finite angle (the API uses out-of-limit angles as given).
  std::mt19937 rng(5);
  const Kinematics& kin = naomo_test::kinematics(NaoVersion::V50);
  for (double range : {10.0, 1e4, 1e6}) {
    std::uniform_real_distribution<double> d(-range, range);
    for (Chain c : kAllChains) {
      for (int i = 0; i < 200 / naomo_test::kScale; ++i) {
        double q[6];
        for (double& v : q) v = d(rng);
        const Eigen::Isometry3d a = kin.fkUnchecked(c, q), b = kin.fkReference(c, q);
        ASSERT_LT((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), 1e-9) << toString(c) << " range " << range;
      }
    }
  }
}
