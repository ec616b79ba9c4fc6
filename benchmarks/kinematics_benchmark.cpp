// Forward kinematics + tip Jacobian of one 6-DOF chain (the sand-pool gantry: three prismatic
// axes and a spherical wrist): the allocation-free fast path against the explicit-operator
// path J = σ_t φ H. Configurations cycle through a fixed seeded set so the work is not hoisted.
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "multiarm/kinematics/chain.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/kinematics/jacobian.hpp"
#include "multiarm/kinematics/soa_operators.hpp"

namespace {

using namespace multiarm::kinematics;

const Chain& gantry() {
  static const Chain chain = Chain::fromUrdfFile(std::string(MULTIARM_SOURCE_DIR) + "/environments/robots/gantry.urdf");
  return chain;
}

std::vector<Eigen::VectorXd> configurations(const Chain& chain) {
  std::mt19937 rng(42);
  std::vector<Eigen::VectorXd> qs;
  for (int k = 0; k < 64; ++k) {
    Eigen::VectorXd q(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) {
      q[i] = std::uniform_real_distribution<double>(chain.lowerLimits()[i], chain.upperLimits()[i])(rng);
    }
    qs.push_back(q);
  }
  return qs;
}

void BM_FastPathFkJacobian(benchmark::State& state) {
  const Chain& chain = gantry();
  const auto qs = configurations(chain);
  ForwardKinematicsResult fk = makeForwardKinematicsResult(chain);
  Jacobian j(6, chain.dof());
  size_t k = 0;
  for (auto _ : state) {
    forwardKinematics(chain, qs[k++ & 63], fk);
    jacobian(chain, fk, j);
    benchmark::DoNotOptimize(j.data());
    benchmark::DoNotOptimize(fk.tip_pose);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_FastPathFkJacobian);

void BM_FastPathForwardKinematics(benchmark::State& state) {
  const Chain& chain = gantry();
  const auto qs = configurations(chain);
  ForwardKinematicsResult fk = makeForwardKinematicsResult(chain);
  size_t k = 0;
  for (auto _ : state) {
    forwardKinematics(chain, qs[k++ & 63], fk);
    benchmark::DoNotOptimize(fk.tip_pose);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_FastPathForwardKinematics);

void BM_AllocatingJacobian(benchmark::State& state) {
  const Chain& chain = gantry();
  const auto qs = configurations(chain);
  size_t k = 0;
  for (auto _ : state) {
    Jacobian j = jacobian(chain, qs[k++ & 63]);
    benchmark::DoNotOptimize(j.data());
  }
}
BENCHMARK(BM_AllocatingJacobian);

void BM_OperatorPathFkJacobian(benchmark::State& state) {
  const Chain& chain = gantry();
  const auto qs = configurations(chain);
  ForwardKinematicsResult fk = makeForwardKinematicsResult(chain);
  size_t k = 0;
  for (auto _ : state) {
    forwardKinematics(chain, qs[k++ & 63], fk);
    const SoaOperators ops = soaOperators(chain, fk);
    Jacobian j = jacobianFromOperators(ops);
    benchmark::DoNotOptimize(j.data());
  }
}
BENCHMARK(BM_OperatorPathFkJacobian);

}  // namespace

BENCHMARK_MAIN();
