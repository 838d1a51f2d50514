// naomo kinematics benchmarks. Compare within one run (the machines are shared):
//   BM_FkFiveChains (D-H, naokit) vs BM_FkFiveChainsUrdfProduct (plain reference) vs BM_FkFiveChainsKdl
//   (KDL ChainFkSolverPos_recursive on the same model, host only); BM_LegIk vs BM_LegDls (the damped
//   least-squares fallback on the same targets).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "naomo/kinematics/ik.h"

#if NAOMO_BENCH_KDL
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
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
void BM_FkFiveChainsKdl(benchmark::State& s) {
  KDL::Tree tree;
  if (!kdl_parser::treeFromFile(std::string(NAOMO_MODEL_DIR) + "/naoV50.urdf", tree)) {
    s.SkipWithError("kdl_parser failed");
    return;
  }
  std::vector<KDL::Chain> chains(5);
  std::vector<std::unique_ptr<KDL::ChainFkSolverPos_recursive>> solvers;
  std::vector<KDL::JntArray> q(5);
  for (int k = 0; k < 5; ++k) {
    tree.getChain("torso", chainEndLink(kFive[k]), chains[static_cast<std::size_t>(k)]);
    solvers.push_back(std::make_unique<KDL::ChainFkSolverPos_recursive>(chains[static_cast<std::size_t>(k)]));
    q[static_cast<std::size_t>(k)] = KDL::JntArray(chains[static_cast<std::size_t>(k)].getNrOfJoints());
  }
  const auto& cs = configs().q;
  std::size_t i = 0;
  KDL::Frame f;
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
