// Trajectory kernels: solving a 6-joint profile (one factorization, six right-hand sides),
// sampling it at 1 kHz for 10 s, exact peaks and uniform time scaling.
// Run: build/benchmarks/trajectory_benchmark --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <random>

#include "multiarm/trajectory/profiles.hpp"
#include "multiarm/trajectory/time_scaling.hpp"

namespace tr = multiarm::trajectory;

namespace {

tr::ProfileRequest sixJointRequest(tr::ProfileType type, double total_duration) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> pos(-1.0, 1.0);
  tr::ProfileRequest r;
  r.type = type;
  r.knots.resize(6, 4);
  for (int j = 0; j < 6; ++j) {
    const double a = pos(rng), b = pos(rng);
    r.knots.row(j) << a, a + 0.05, b - 0.05, b;  // short lift-off and set-down moves
  }
  const int S = tr::segmentCountFor(type, 4);
  r.durations = Eigen::VectorXd::Constant(S, total_duration / S);
  return r;
}

void BM_Solve434SixJoints(benchmark::State& state) {
  const tr::ProfileRequest r = sixJointRequest(tr::ProfileType::FourThreeFour, 10.0);
  for (auto _ : state) benchmark::DoNotOptimize(tr::solveProfile(r));
}
BENCHMARK(BM_Solve434SixJoints);

void BM_Solve353SixJoints(benchmark::State& state) {
  const tr::ProfileRequest r = sixJointRequest(tr::ProfileType::ThreeFiveThree, 10.0);
  for (auto _ : state) benchmark::DoNotOptimize(tr::solveProfile(r));
}
BENCHMARK(BM_Solve353SixJoints);

void BM_SolveFiveCubicSixJoints(benchmark::State& state) {
  const tr::ProfileRequest r = sixJointRequest(tr::ProfileType::FiveCubic, 10.0);
  for (auto _ : state) benchmark::DoNotOptimize(tr::solveProfile(r));
}
BENCHMARK(BM_SolveFiveCubicSixJoints);

void BM_Sample434SixJoints1kHz10s(benchmark::State& state) {
  const tr::JointTrajectory traj = tr::solveProfile(sixJointRequest(tr::ProfileType::FourThreeFour, 10.0));
  tr::JointState s;
  for (auto _ : state) {
    // 10 001 samples at 1 kHz into a reused state (the control-loop pattern of thesis sec. 3.1).
    for (int k = 0; k <= 10000; ++k) {
      traj.evaluate(k * 1e-3, s);
      benchmark::DoNotOptimize(s.positions.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * 10001);
}
BENCHMARK(BM_Sample434SixJoints1kHz10s)->Unit(benchmark::kMicrosecond);

void BM_SampleVector434SixJoints1kHz10s(benchmark::State& state) {
  const tr::JointTrajectory traj = tr::solveProfile(sixJointRequest(tr::ProfileType::FourThreeFour, 10.0));
  for (auto _ : state) benchmark::DoNotOptimize(traj.sample(1e-3));
  state.SetItemsProcessed(state.iterations() * 10001);
}
BENCHMARK(BM_SampleVector434SixJoints1kHz10s)->Unit(benchmark::kMicrosecond);

void BM_ScaleUniformly434SixJoints(benchmark::State& state) {
  const tr::JointTrajectory traj = tr::solveProfile(sixJointRequest(tr::ProfileType::FourThreeFour, 10.0));
  tr::TimeScalingRequest limits;
  limits.max_velocity = Eigen::VectorXd::Constant(6, 0.1);
  limits.max_acceleration = Eigen::VectorXd::Constant(6, 0.2);
  for (auto _ : state) benchmark::DoNotOptimize(tr::scaleUniformly(traj, limits));
}
BENCHMARK(BM_ScaleUniformly434SixJoints)->Unit(benchmark::kMicrosecond);

void BM_ScalePerSegment434SixJoints(benchmark::State& state) {
  const tr::ProfileRequest r = sixJointRequest(tr::ProfileType::FourThreeFour, 10.0);
  tr::TimeScalingRequest limits;
  limits.max_velocity = Eigen::VectorXd::Constant(6, 0.1);
  limits.max_acceleration = Eigen::VectorXd::Constant(6, 0.2);
  for (auto _ : state) benchmark::DoNotOptimize(tr::scalePerSegment(r, limits));
}
BENCHMARK(BM_ScalePerSegment434SixJoints)->Unit(benchmark::kMicrosecond);

void BM_SolveSpline(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> pos(-1.0, 1.0);
  tr::ProfileRequest r;
  r.type = tr::ProfileType::CubicSpline;
  r.knots.resize(6, n);
  for (int j = 0; j < 6; ++j)
    for (int k = 0; k < n; ++k) r.knots(j, k) = pos(rng);
  r.durations = Eigen::VectorXd::Constant(n - 1, 0.5);
  for (auto _ : state) benchmark::DoNotOptimize(tr::solveProfile(r));
}
BENCHMARK(BM_SolveSpline)->Arg(5)->Arg(50)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
