// naokit's D-H forward kinematics on each ros-naoqi URDF against KDL's ChainFkSolverPos_recursive
// built from the same URDF by kdl_parser: 10,000 random in-limit configurations per chain.
#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <random>

#include "kdl_common.h"
#include "naomo/kinematics/kinematics.h"

using namespace naomo;

TEST(Kdl, ForwardKinematicsAgreesOnEveryRosUrdf) {
  std::mt19937 rng(42);
  for (const auto& [folder, version] : naomo_kdl::urdfs()) {
    const std::string path = naomo_kdl::urdfPath(folder);
    const Kinematics kin(RobotModel::fromUrdfFile(path));
    KDL::Tree tree;
    ASSERT_TRUE(kdl_parser::treeFromFile(path, tree)) << path;
    for (Chain c : kAllChains) {
      KDL::Chain chain;
      ASSERT_TRUE(tree.getChain("torso", chainEndLink(c), chain)) << path << " " << toString(c);
      KDL::ChainFkSolverPos_recursive solver(chain);
      const std::size_t n = chainDof(c);
      const unsigned nk = chain.getNrOfJoints();  // arms: + LHand/RHand, held at 0
      ASSERT_TRUE(nk == n || ((c == Chain::LArm || c == Chain::RArm) && nk == n + 1)) << toString(c) << " " << nk;
      KDL::JntArray qk(nk);
      double worstP = 0, worstR = 0;
      for (int i = 0; i < 10000; ++i) {
        double q[6];
        for (std::size_t k = 0; k < n; ++k)
          q[k] = std::uniform_real_distribution<double>(kin.lower(c, k), kin.upper(c, k))(rng);
        for (unsigned k = 0; k < nk; ++k) qk(k) = k < n ? q[k] : 0.0;
        KDL::Frame f;
        ASSERT_GE(solver.JntToCart(qk, f), 0);
        const Eigen::Isometry3d t = kin.fkUnchecked(c, q);
        for (int r = 0; r < 3; ++r) {
          worstP = std::max(worstP, std::fabs(t.translation()(r) - f.p(r)));
          for (int cc = 0; cc < 3; ++cc) worstR = std::max(worstR, std::fabs(t.linear()(r, cc) - f.M(r, cc)));
        }
      }
      EXPECT_LE(worstP, 1e-9) << folder << " " << toString(c);
      EXPECT_LE(worstR, 1e-9) << folder << " " << toString(c);
      std::printf("%s %-12s KDL agreement over 10000 configurations: position %.2e m, rotation %.2e\n", folder.c_str(),
                  toString(c), worstP, worstR);
    }
  }
}
