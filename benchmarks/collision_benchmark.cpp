// Collision-checking throughput on the sand-pool scene (one core):
// - validity checks per second on uniformly random states (the CollisionWorld query, and the
//   same through the OMPL validity checker with its bounds check and lock),
// - full minimum-distance queries per second (robot–robot, self and obstacle, exact),
// - the same two queries for one robot against the static scene (CollisionRequest::robots),
// - motion validation of random segments: the certified validator vs OMPL's discrete one at 1 %.
// Run: <builddir>/benchmarks/collision_benchmark --benchmark_min_time=1 (a Release build).
#include <benchmark/benchmark.h>

#include <ompl/base/ScopedState.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/planning/certification/certified_segment.hpp"
#include "multiarm/planning/ompl/certified_motion_validator.hpp"
#include "multiarm/planning/ompl/space_information.hpp"
#include "multiarm/planning/ompl/state_validity.hpp"
#include "multiarm/scene/scene.hpp"

namespace {

using namespace multiarm;

constexpr int kStates = 4096;
constexpr int kSegments = 256;
constexpr unsigned kSeed = 12345;

const scene::Scene& sandPool() {
  static const scene::Scene s =
      scene::Scene::fromFile(std::string(MULTIARM_SOURCE_DIR) + "/environments/sand_pool.yaml");
  return s;
}

std::vector<Eigen::VectorXd> uniformStates(int n, unsigned seed) {
  const scene::Scene& scene = sandPool();
  const Eigen::VectorXd lo = scene.compositeLower(), hi = scene.compositeUpper();
  std::mt19937 rng(seed);
  std::vector<Eigen::VectorXd> out;
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd q(lo.size());
    for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    out.push_back(q);
  }
  return out;
}

/// Validity checks (collide with the default request: contact and safety distance) on the
/// uniformly random states, for the robots in the mask.
void collideRandomStates(benchmark::State& state, std::uint64_t robots) {
  collision::CollisionWorld world(sandPool());
  const auto qs = uniformStates(kStates, kSeed);
  collision::CollisionRequest request;
  request.robots = robots;
  for (const auto& q : qs) benchmark::DoNotOptimize(world.collide(q, request));  // warm-up, untimed
  std::size_t k = 0;
  long valid = 0;
  for (auto _ : state) {
    const collision::CollisionResult r = world.collide(qs[k], request);
    valid += r.valid();
    benchmark::DoNotOptimize(r);
    k = (k + 1) % qs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["valid_fraction"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
}

/// Full minimum-distance queries (robot-robot, self, obstacle, exact) for the robots in the mask.
void minimumDistance(benchmark::State& state, std::uint64_t robots) {
  collision::CollisionWorld world(sandPool());
  const auto qs = uniformStates(kStates, kSeed);
  collision::DistanceRequest request;
  request.robots = robots;
  for (const auto& q : qs) benchmark::DoNotOptimize(world.distance(q, request));  // warm-up, untimed
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(world.distance(qs[k], request));
    k = (k + 1) % qs.size();
  }
  state.SetItemsProcessed(state.iterations());
}

constexpr std::uint64_t kAllRobots = ~std::uint64_t{0};
constexpr std::uint64_t kTransmitterOnly = 0b01;  // one arm against the static scene

void BM_CollideRandomStates(benchmark::State& state) { collideRandomStates(state, kAllRobots); }
BENCHMARK(BM_CollideRandomStates);

void BM_OmplValidityChecker(benchmark::State& state) {
  auto si = planning::makeSpaceInformation(sandPool());
  const auto& space = planning::compositeSpace(*si);
  const auto qs = uniformStates(kStates, kSeed);
  std::vector<ompl::base::ScopedState<>> states;
  for (const auto& q : qs) {
    states.emplace_back(si);
    space.fromVector(q, states.back().get());
  }
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(si->isValid(states[k].get()));
    k = (k + 1) % states.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OmplValidityChecker);

void BM_MinimumDistance(benchmark::State& state) { minimumDistance(state, kAllRobots); }
BENCHMARK(BM_MinimumDistance);

/// One robot (the transmitter) against the static scene only: the robot mask skips the
/// receiver's posing and every pair with it.
void BM_CollideOneRobotMasked(benchmark::State& state) { collideRandomStates(state, kTransmitterOnly); }
BENCHMARK(BM_CollideOneRobotMasked);

void BM_MinimumDistanceOneRobotMasked(benchmark::State& state) { minimumDistance(state, kTransmitterOnly); }
BENCHMARK(BM_MinimumDistanceOneRobotMasked);

/// Segments as an RRT makes them: from a valid random state towards a random state, at most
/// OMPL's default range (0.2 × the space's maximum extent) long.
struct Segments {
  ompl::base::SpaceInformationPtr si;
  std::vector<ompl::base::ScopedState<>> from, to;
};

Segments makeSegments(const ompl::base::SpaceInformationPtr& si) {
  const auto& space = planning::compositeSpace(*si);
  Segments s{si, {}, {}};
  const auto qs = uniformStates(8 * kSegments, kSeed + 1);
  const double range = 0.2 * si->getMaximumExtent();
  for (std::size_t k = 0; k + 1 < qs.size() && static_cast<int>(s.from.size()) < kSegments; k += 2) {
    ompl::base::ScopedState<> a(si), b(si);
    space.fromVector(qs[k], a.get());
    if (!si->isValid(a.get())) continue;
    Eigen::VectorXd d = qs[k + 1] - qs[k];
    if (d.norm() > range) d *= range / d.norm();
    space.fromVector(qs[k] + d, b.get());
    s.from.push_back(a);
    s.to.push_back(b);
  }
  return s;
}

void runSegments(benchmark::State& state, const Segments& s) {
  const auto& si = s.si;
  std::size_t k = 0;
  long valid = 0;
  for (auto _ : state) {
    const bool ok = si->checkMotion(s.from[k].get(), s.to[k].get());
    valid += ok;
    k = (k + 1) % s.from.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["accepted_fraction"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
}

void BM_CertifiedSegment(benchmark::State& state) {
  auto si = planning::makeSpaceInformation(sandPool());
  auto mv = std::dynamic_pointer_cast<planning::CertifiedMotionValidator>(si->getMotionValidator());
  const Segments s = makeSegments(si);
  mv->resetDistanceQueries();
  runSegments(state, s);
  state.counters["distance_queries_per_segment"] =
      static_cast<double>(mv->distanceQueries()) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_CertifiedSegment)->Unit(benchmark::kMicrosecond);

/// The same segments through certifySegment(), split by outcome: queries per accepted and per
/// rejected segment (where the certified validator's time goes).
void BM_CertifiedSegmentByOutcome(benchmark::State& state) {
  collision::CollisionWorld world(sandPool());
  auto si = planning::makeSpaceInformation(world);
  const auto& space = planning::compositeSpace(*si);
  const Segments s = makeSegments(si);
  std::size_t k = 0;
  double free_queries = 0, blocked_queries = 0, free_count = 0, blocked_count = 0;
  for (auto _ : state) {
    const auto r = planning::certifySegment(world, space.view(s.from[k].get()), space.view(s.to[k].get()));
    (r.free() ? free_queries : blocked_queries) += r.distance_queries;
    (r.free() ? free_count : blocked_count) += 1;
    k = (k + 1) % s.from.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["queries_per_accepted"] = free_queries / std::max(1.0, free_count);
  state.counters["queries_per_rejected"] = blocked_queries / std::max(1.0, blocked_count);
}
BENCHMARK(BM_CertifiedSegmentByOutcome)->Unit(benchmark::kMicrosecond);

void BM_DiscreteSegment1Percent(benchmark::State& state) {
  planning::SpaceInformationOptions o;
  o.motion_validation = planning::MotionValidation::Discrete;
  o.discrete_resolution = 0.01;
  auto si = planning::makeSpaceInformation(sandPool(), o);
  const auto checker = std::dynamic_pointer_cast<planning::CompositeValidityChecker>(si->getStateValidityChecker());
  const Segments s = makeSegments(si);
  const std::uint64_t before = checker->checkCount();
  runSegments(state, s);
  state.counters["validity_checks_per_segment"] =
      static_cast<double>(checker->checkCount() - before) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_DiscreteSegment1Percent)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
