// Collision-checking throughput on the sand-pool scene (one core):
// - validity checks per second on uniformly random states (the CollisionWorld query, and the
//   same through the OMPL validity checker with its bounds check and lock),
// - full minimum-distance queries per second (robot–robot, self and obstacle, exact),
// - the same two queries for one robot against the static scene (CollisionRequest::robots),
// - motion validation of random segments: the certified validator vs OMPL's discrete one at 1 %,
// - the anchor: the same two queries written by hand as a user of OMPL + FCL would (BM_Fcl*):
//   one fcl::CollisionObjectd per collision shape, posed by kinematics::forwardKinematics,
//   checked through an fcl::DynamicAABBTreeCollisionManagerd with the scene's allowed pairs.
// Run: <builddir>/benchmarks/collision_benchmark --benchmark_repetitions=3 (a Release build);
// compare ours with the anchor within one run (the machine's speed drifts between minutes).
#include <benchmark/benchmark.h>
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <ompl/base/ScopedState.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "fcl_scene.hpp"
#include "multiarm/collision/collision_world.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/planning/certification/certified_segment.hpp"
#include "multiarm/planning/ompl/certified_motion_validator.hpp"
#include "multiarm/planning/ompl/space_information.hpp"
#include "multiarm/planning/ompl/state_validity.hpp"
#include "multiarm/scene/scene.hpp"

namespace {

using namespace multiarm;
using benchmarks::FclScene;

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
  long exact = 0;
  for (auto _ : state) {
    const collision::DistanceResult d = world.distance(qs[k], request);
    exact += d.narrow_phase_checks;
    benchmark::DoNotOptimize(d);
    k = (k + 1) % qs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["exact_pair_distances"] = static_cast<double>(exact) / static_cast<double>(state.iterations());
}

/// Anchor 1: the objects in one fcl::DynamicAABBTreeCollisionManagerd; collide for contact, then
/// distance over robot-robot pairs for the safety distance; distance for the minimum. The scene's
/// pair choice is made in the callbacks.
class FclAnchor {
 public:
  explicit FclAnchor(const scene::Scene& scene) : fcl_(scene) {
    std::vector<fcl::CollisionObjectd*> raw;
    for (int k = 0; k < fcl_.size(); ++k) raw.push_back(fcl_.object(k));
    manager_.registerObjects(raw);
    manager_.setup();
  }

  /// Not in collision, and no two robots closer than the scene's safety distance.
  bool valid(const Eigen::VectorXd& q) {
    pose(q);
    Query query{this, false, fcl_.safetyDistance(), false};
    manager_.collide(&query, &FclAnchor::collideCallback);
    if (query.hit) return false;
    if (query.margin <= 0.0) return true;
    query.robots_only = true;
    manager_.distance(&query, &FclAnchor::distanceCallback);
    return !query.hit;
  }

  /// Minimum distance over every checked pair (robot-robot, self, robot-obstacle) [m].
  double minimumDistance(const Eigen::VectorXd& q) {
    pose(q);
    Query query{this, false, 0.0, false};
    manager_.distance(&query, &FclAnchor::distanceCallback);
    return query.best;
  }

 private:
  struct Query {
    FclAnchor* self;
    bool hit;
    double margin;     // safety distance: a robot-robot distance below it is a hit
    bool robots_only;  // the distance pass of valid(): robot-robot pairs only
    double best = std::numeric_limits<double>::infinity();
  };

  void pose(const Eigen::VectorXd& q) {
    fcl_.pose(q);
    manager_.update();
  }

  static bool collideCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
    auto& query = *static_cast<Query*>(data);
    if (!query.self->fcl_.checked(FclScene::index(o1), FclScene::index(o2), false)) return false;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    query.hit = fcl::collide(o1, o2, request, result) > 0;
    return query.hit;  // stop at the first contact
  }

  static bool distanceCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data, double& dist) {
    auto& query = *static_cast<Query*>(data);
    if (!query.self->fcl_.checked(FclScene::index(o1), FclScene::index(o2), query.robots_only)) return false;
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    const double d = std::max(0.0, fcl::distance(o1, o2, request, result));
    query.best = std::min(query.best, d);
    dist = query.best;
    if (query.robots_only && d < query.margin) query.hit = true;
    return query.hit || query.best <= 0.0;
  }

  FclScene fcl_;
  fcl::DynamicAABBTreeCollisionManagerd manager_;
};

/// Anchor 2: the checked pairs listed once, each tested with fcl::collide / fcl::distance after a
/// world-AABB check (contact: the AABBs overlap; safety distance and minimum: the AABBs' gap is
/// below the margin or the best distance so far).
class FclPairsAnchor {
 public:
  explicit FclPairsAnchor(const scene::Scene& scene) : fcl_(scene) {
    for (int i = 0; i < fcl_.size(); ++i) {
      for (int j = i + 1; j < fcl_.size(); ++j) {
        if (fcl_.checked(i, j, false)) pairs_.push_back({fcl_.object(i), fcl_.object(j), fcl_.checked(i, j, true)});
      }
    }
  }

  bool valid(const Eigen::VectorXd& q) {
    fcl_.pose(q);
    for (const Pair& p : pairs_) {
      if (!p.a->getAABB().overlap(p.b->getAABB())) continue;
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      if (fcl::collide(p.a, p.b, request, result) > 0) return false;
    }
    const double margin = fcl_.safetyDistance();
    if (margin <= 0.0) return true;
    for (const Pair& p : pairs_) {
      if (!p.robots || p.a->getAABB().distance(p.b->getAABB()) >= margin) continue;
      fcl::DistanceRequestd request;
      fcl::DistanceResultd result;
      if (fcl::distance(p.a, p.b, request, result) < margin) return false;
    }
    return true;
  }

  double minimumDistance(const Eigen::VectorXd& q) {
    fcl_.pose(q);
    double best = std::numeric_limits<double>::infinity();
    for (const Pair& p : pairs_) {
      if (p.a->getAABB().distance(p.b->getAABB()) >= best) continue;
      fcl::DistanceRequestd request;
      fcl::DistanceResultd result;
      best = std::min(best, std::max(0.0, fcl::distance(p.a, p.b, request, result)));
    }
    return best;
  }

 private:
  struct Pair {
    fcl::CollisionObjectd* a;
    fcl::CollisionObjectd* b;
    bool robots;  // links of two different robots (the safety distance applies)
  };
  FclScene fcl_;
  std::vector<Pair> pairs_;
};

template <typename Anchor>
void fclValidity(benchmark::State& state) {
  Anchor anchor(sandPool());
  const auto qs = uniformStates(kStates, kSeed);
  std::size_t k = 0;
  long valid = 0;
  for (auto _ : state) {
    const bool ok = anchor.valid(qs[k]);
    valid += ok;
    benchmark::DoNotOptimize(ok);
    k = (k + 1) % qs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["valid_fraction"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
}

template <typename Anchor>
void fclMinimumDistance(benchmark::State& state) {
  Anchor anchor(sandPool());
  const auto qs = uniformStates(kStates, kSeed);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(anchor.minimumDistance(qs[k]));
    k = (k + 1) % qs.size();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_FclValidity(benchmark::State& state) { fclValidity<FclAnchor>(state); }
BENCHMARK(BM_FclValidity);
void BM_FclMinimumDistance(benchmark::State& state) { fclMinimumDistance<FclAnchor>(state); }
BENCHMARK(BM_FclMinimumDistance);
void BM_FclPairsValidity(benchmark::State& state) { fclValidity<FclPairsAnchor>(state); }
BENCHMARK(BM_FclPairsValidity);
void BM_FclPairsMinimumDistance(benchmark::State& state) { fclMinimumDistance<FclPairsAnchor>(state); }
BENCHMARK(BM_FclPairsMinimumDistance);

constexpr std::uint64_t kAllRobots = ~std::uint64_t{0};
constexpr std::uint64_t kTransmitterOnly = 0b01;  // one arm against the static scene

void BM_CollideRandomStates(benchmark::State& state) { collideRandomStates(state, kAllRobots); }
BENCHMARK(BM_CollideRandomStates);

void BM_OmplValidityChecker(benchmark::State& state) {
  auto si = planning::ompl::makeSpaceInformation(sandPool());
  const auto& space = planning::ompl::compositeSpace(*si);
  const auto qs = uniformStates(kStates, kSeed);
  std::vector<::ompl::base::ScopedState<>> states;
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
  ::ompl::base::SpaceInformationPtr si;
  std::vector<::ompl::base::ScopedState<>> from, to;
};

Segments makeSegments(const ::ompl::base::SpaceInformationPtr& si) {
  const auto& space = planning::ompl::compositeSpace(*si);
  Segments s{si, {}, {}};
  const auto qs = uniformStates(8 * kSegments, kSeed + 1);
  const double range = 0.2 * si->getMaximumExtent();
  for (std::size_t k = 0; k + 1 < qs.size() && static_cast<int>(s.from.size()) < kSegments; k += 2) {
    ::ompl::base::ScopedState<> a(si), b(si);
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
  auto si = planning::ompl::makeSpaceInformation(sandPool());
  auto mv = std::dynamic_pointer_cast<planning::ompl::CertifiedMotionValidator>(si->getMotionValidator());
  const Segments s = makeSegments(si);
  // Untimed: how many of the segments are accepted (one pass; compare it between versions).
  double accepted = 0;
  for (std::size_t k = 0; k < s.from.size(); ++k) accepted += si->checkMotion(s.from[k].get(), s.to[k].get());
  state.counters["accepted_segments"] = accepted;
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
  auto si = planning::ompl::makeSpaceInformation(world);
  const auto& space = planning::ompl::compositeSpace(*si);
  const Segments s = makeSegments(si);
  std::size_t k = 0;
  double free_queries = 0, blocked_queries = 0, free_count = 0, blocked_count = 0;
  for (auto _ : state) {
    const auto r =
        planning::certification::certifySegment(world, space.view(s.from[k].get()), space.view(s.to[k].get()));
    (r.free() ? free_queries : blocked_queries) += r.distance_queries;
    (r.free() ? free_count : blocked_count) += 1;
    k = (k + 1) % s.from.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["queries_per_accepted"] = free_queries / std::max(1.0, free_count);
  state.counters["queries_per_rejected"] = blocked_queries / std::max(1.0, blocked_count);
}
BENCHMARK(BM_CertifiedSegmentByOutcome)->Unit(benchmark::kMicrosecond);

/// Segments of a row of gantries over one bed (environments/gantry_row_N.yaml), both ends
/// valid (random states there mostly overlap a neighbour): the certificate has a part per
/// robot pair (28 with 8 gantries, most of them far apart) and per robot.
void certifiedSegmentInScene(benchmark::State& state, const scene::Scene& scene) {
  auto si = planning::ompl::makeSpaceInformation(scene);
  auto mv = std::dynamic_pointer_cast<planning::ompl::CertifiedMotionValidator>(si->getMotionValidator());
  const auto& space = planning::ompl::compositeSpace(*si);
  const Eigen::VectorXd lo = scene.compositeLower(), hi = scene.compositeUpper();
  std::mt19937 rng(kSeed + 2);
  auto uniform = [&] {
    Eigen::VectorXd q(lo.size());
    for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    return q;
  };
  Segments s{si, {}, {}};
  const double range = 0.2 * si->getMaximumExtent();
  ::ompl::base::ScopedState<> a(si), b(si);
  for (int k = 0; k < 100000 && static_cast<int>(s.from.size()) < kSegments; ++k) {
    const Eigen::VectorXd qa = uniform();
    space.fromVector(qa, a.get());
    if (!si->isValid(a.get())) continue;
    for (int tries = 0; tries < 20; ++tries) {
      Eigen::VectorXd d = uniform() - qa;
      if (d.norm() > range) d *= range / d.norm();
      space.fromVector(qa + d, b.get());
      if (!si->isValid(b.get())) continue;
      s.from.push_back(a);
      s.to.push_back(b);
      break;
    }
  }
  mv->resetDistanceQueries();
  runSegments(state, s);
  state.counters["segments"] = static_cast<double>(s.from.size());
  state.counters["distance_queries_per_segment"] =
      static_cast<double>(mv->distanceQueries()) / static_cast<double>(state.iterations());
}

void BM_CertifiedSegmentGantryRow4(benchmark::State& state) {
  static const scene::Scene s =
      scene::Scene::fromFile(std::string(MULTIARM_SOURCE_DIR) + "/environments/gantry_row_4.yaml");
  certifiedSegmentInScene(state, s);
}
BENCHMARK(BM_CertifiedSegmentGantryRow4)->Unit(benchmark::kMicrosecond);

void BM_CertifiedSegmentGantryRow8(benchmark::State& state) {
  static const scene::Scene s =
      scene::Scene::fromFile(std::string(MULTIARM_SOURCE_DIR) + "/environments/gantry_row_8.yaml");
  certifiedSegmentInScene(state, s);
}
BENCHMARK(BM_CertifiedSegmentGantryRow8)->Unit(benchmark::kMicrosecond);

void BM_DiscreteSegment1Percent(benchmark::State& state) {
  planning::ompl::SpaceInformationOptions o;
  o.motion_validation = planning::ompl::MotionValidation::Discrete;
  o.discrete_resolution = 0.01;
  auto si = planning::ompl::makeSpaceInformation(sandPool(), o);
  const auto checker =
      std::dynamic_pointer_cast<planning::ompl::CompositeValidityChecker>(si->getStateValidityChecker());
  const Segments s = makeSegments(si);
  const std::uint64_t before = checker->checkCount();
  runSegments(state, s);
  state.counters["validity_checks_per_segment"] =
      static_cast<double>(checker->checkCount() - before) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_DiscreteSegment1Percent)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
