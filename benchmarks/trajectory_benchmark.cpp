// Trajectory kernels: solving a 6-joint profile (one factorization, six right-hand sides),
// sampling it at 1 kHz for 10 s, exact peaks and uniform time scaling; the time-optimal,
// jerk-limited profile of a 12-DOF blended path (two gantries, 6 waypoints).
// Run: build/benchmarks/trajectory_benchmark --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <random>

#include "multiarm/trajectory/blended_path.hpp"
#include "multiarm/trajectory/profiles.hpp"
#include "multiarm/trajectory/time_optimal.hpp"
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

/// Two sand-pool gantries (x, y, z axes in m, three wrist joints in rad) through 6 composite
/// waypoints: a crossing-like transition with lift-off and set-down and wrist turns on the way.
tr::BlendedPathRequest twelveJointPath() {
  tr::BlendedPathRequest r;
  r.waypoints.resize(12, 6);
  r.waypoints << 4.5, 4.5, 5.8, 7.2, 8.5, 8.5,  // transmitter
      2.5, 2.5, 3.1, 2.2, 2.5, 2.5,             //
      1.0, 0.4, 0.5, 0.5, 0.4, 1.0,             //
      0.0, 0.0, 0.3, 0.2, 0.0, 0.0,             //
      0.0, 0.0, -0.2, 0.1, 0.0, 0.0,            //
      0.0, 0.0, 0.5, 0.4, 0.0, 0.0,             //
      0.5, 0.5, 1.6, 3.1, 4.5, 4.5,             // receiver
      2.5, 2.5, 2.0, 2.9, 2.5, 2.5,             //
      0.5, 0.0, 0.1, 0.1, 0.0, 0.5,             //
      0.0, 0.0, -0.3, 0.0, 0.0, 0.0,            //
      0.0, 0.0, 0.2, 0.2, 0.0, 0.0,             //
      0.0, 0.0, -0.4, -0.6, 0.0, 0.0;
  r.tolerance = 0.05;
  return r;
}

tr::TimeOptimalRequest sandPoolLimits() {
  tr::TimeOptimalRequest r;
  Eigen::VectorXd v(6), a(6);
  v << 0.5, 0.5, 0.3, 1.0, 1.0, 1.0;  // gantry.urdf
  a << 0.5, 0.5, 0.5, 2.0, 2.0, 2.0;  // sand_pool.yaml
  r.max_velocity = v.replicate(2, 1);
  r.max_acceleration = a.replicate(2, 1);
  return r;
}

void BM_BlendedPath12Joints(benchmark::State& state) {
  const tr::BlendedPathRequest r = twelveJointPath();
  for (auto _ : state) benchmark::DoNotOptimize(tr::BlendedPath(r));
}
BENCHMARK(BM_BlendedPath12Joints)->Unit(benchmark::kMicrosecond);

void BM_ToppRa12Joints(benchmark::State& state) {
  const tr::BlendedPath path(twelveJointPath());
  tr::TimeOptimalRequest r = sandPoolLimits();
  r.grid_intervals = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(tr::timeOptimalPhaseProfile(path, r));
  state.counters["duration_s"] = tr::timeOptimalPhaseProfile(path, r).duration;
}
BENCHMARK(BM_ToppRa12Joints)->Arg(200)->Arg(400)->Arg(800)->Unit(benchmark::kMillisecond);

void BM_TimeOptimalJerkLimited12Joints(benchmark::State& state) {
  const tr::BlendedPath path(twelveJointPath());
  tr::TimeOptimalRequest r = sandPoolLimits();
  r.grid_intervals = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(tr::timeOptimalTrajectory(path, r));
  const tr::TimeOptimalResult res = tr::timeOptimalTrajectory(path, r);
  state.counters["duration_s"] = res.duration;
  state.counters["topp_s"] = res.topp_duration;
  state.counters["rounds"] = res.iterations;
  state.counters["segments"] = res.trajectory.segmentCount();
}
BENCHMARK(BM_TimeOptimalJerkLimited12Joints)->Arg(200)->Arg(400)->Arg(800)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
