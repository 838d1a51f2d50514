// naomo kinematics benchmarks. Compare within one run (the machines are shared):
//   BM_FkFiveChains (D-H, naokit) vs BM_FkFiveChainsUrdfProduct (plain reference) vs BM_FkFiveChainsKdl
//   (KDL ChainFkSolverPos_recursive on the same model and end points; built natively and, where Debian's
//   liborocos-kdl-dev:i386 is installed, for the Geode too); BM_LegIk vs BM_LegDls (the damped
//   least-squares fallback on the same targets).
// The KDL chains are built from the same model as naokit's, segment by segment in the way kdl_parser
// builds them from a URDF (kdl_parser is not available for i386): one segment per URDF joint, fixed
// ones included, the revolute axis turned into the parent frame. The setup checks them against
// fkUnchecked (1e-9) before timing.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "naomo/kinematics/ik.h"

#if NAOMO_BENCH_KDL
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <memory>
#endif

using namespace naomo;

namespace {

const Chain kFive[5] = {Chain::Head, Chain::LArm, Chain::RArm, Chain::LLeg, Chain::RLeg};

const Kinematics& kin() {
  static const Kinematics k(RobotModel::load(NaoVersion::V50, NAOMO_MODEL_DIR));
  return k;
}

// 64 random in-limit configurations of the five chains.
struct Configs {
  std::vector<std::array<std::array<double, 6>, 5>> q;
  Configs() {
    std::mt19937 rng(7);
    q.resize(64);
    for (auto& c : q) {
      for (int i = 0; i < 5; ++i) {
        for (std::size_t k = 0; k < chainDof(kFive[i]); ++k)
          c[static_cast<std::size_t>(i)][k] =
              std::uniform_real_distribution<double>(kin().lower(kFive[i], k), kin().upper(kFive[i], k))(rng);
      }
    }
  }
};
const Configs& configs() {
  static const Configs c;
  return c;
}

void BM_FkFiveChains(benchmark::State& s) {
  const auto& cs = configs().q;
  std::size_t i = 0;
  for (auto _ : s) {
    const auto& c = cs[i++ & 63];
    for (int k = 0; k < 5; ++k)
      benchmark::DoNotOptimize(kin().fkUnchecked(kFive[k], c[static_cast<std::size_t>(k)].data()));
  }
}
BENCHMARK(BM_FkFiveChains);

void BM_FkFiveChainsUrdfProduct(benchmark::State& s) {
  const auto& cs = configs().q;
  std::size_t i = 0;
  for (auto _ : s) {
    const auto& c = cs[i++ & 63];
    for (int k = 0; k < 5; ++k)
      benchmark::DoNotOptimize(kin().fkReference(kFive[k], c[static_cast<std::size_t>(k)].data()));
  }
}
BENCHMARK(BM_FkFiveChainsUrdfProduct);

#if NAOMO_BENCH_KDL
KDL::Frame toKdl(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  return KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
                    KDL::Vector(t.translation().x(), t.translation().y(), t.translation().z()));
}

KDL::Chain kdlChain(const RobotModel& m, Chain c) {
  KDL::Chain chain;
  for (const JointModel* j : m.pathTo(chainEndLink(c))) {
    const KDL::Frame origin = toKdl(j->origin);
    if (j->fixed) {
      chain.addSegment(KDL::Segment(j->child, KDL::Joint(j->name, KDL::Joint::None), origin));
    } else {
      const KDL::Vector axis = origin.M * KDL::Vector(j->axis.x(), j->axis.y(), j->axis.z());
      chain.addSegment(KDL::Segment(j->child, KDL::Joint(j->name, origin.p, axis, KDL::Joint::RotAxis), origin));
    }
  }
  return chain;
}

void BM_FkFiveChainsKdl(benchmark::State& s) {
  std::vector<KDL::Chain> chains(5);
  std::vector<std::unique_ptr<KDL::ChainFkSolverPos_recursive>> solvers;
  std::vector<KDL::JntArray> q(5);
  for (std::size_t k = 0; k < 5; ++k) {
    chains[k] = kdlChain(kin().model(), kFive[k]);
    solvers.push_back(std::make_unique<KDL::ChainFkSolverPos_recursive>(chains[k]));
    q[k] = KDL::JntArray(chains[k].getNrOfJoints());  // arms: + LHand/RHand, held at 0
  }
  const auto& cs = configs().q;
  KDL::Frame f;
  for (std::size_t k = 0; k < 5; ++k) {  // the same work: check the end points first
    for (std::size_t j = 0; j < chainDof(kFive[k]); ++j) q[k](static_cast<unsigned>(j)) = cs[1][k][j];
    solvers[k]->JntToCart(q[k], f);
    const Eigen::Isometry3d t = kin().fkUnchecked(kFive[k], cs[1][k].data());
    for (int r = 0; r < 3; ++r) {
      double worst = std::fabs(t.translation()(r) - f.p(r));
      for (int cc = 0; cc < 3; ++cc) worst = std::max(worst, std::fabs(t.linear()(r, cc) - f.M(r, cc)));
      if (!(worst < 1e-9)) {
        s.SkipWithError("the KDL chain does not reproduce naokit's FK");
        return;
      }
    }
  }
  std::size_t i = 0;
  for (auto _ : s) {
    const auto& c = cs[i++ & 63];
    for (std::size_t k = 0; k < 5; ++k) {
      for (std::size_t j = 0; j < chainDof(kFive[k]); ++j) q[k](static_cast<unsigned>(j)) = c[k][j];
      solvers[k]->JntToCart(q[k], f);
      benchmark::DoNotOptimize(f);
    }
  }
}
BENCHMARK(BM_FkFiveChainsKdl);
#endif

std::vector<Eigen::Isometry3d> legTargets() {
  std::vector<Eigen::Isometry3d> t;
  for (const auto& c : configs().q) {
    std::array<double, 6> q = c[3];
    q[3] = std::abs(q[3]);
    t.push_back(kin().fkUnchecked(Chain::LLeg, q.data()));
  }
  return t;
}

void BM_LegIk(benchmark::State& s) {
  const auto t = legTargets();
  std::size_t i = 0;
  for (auto _ : s) benchmark::DoNotOptimize(solveLeg(kin(), LegSide::Left, t[i++ & 63]));
}
BENCHMARK(BM_LegIk);

void BM_LegDls(benchmark::State& s) {
  const auto t = legTargets();
  std::size_t i = 0;
  DlsOptions o;
  o.maxIterations = 50;
  for (auto _ : s) benchmark::DoNotOptimize(solveDls(kin(), Chain::LLeg, t[i++ & 63], nullptr, o));
}
BENCHMARK(BM_LegDls);

}  // namespace

BENCHMARK_MAIN();
