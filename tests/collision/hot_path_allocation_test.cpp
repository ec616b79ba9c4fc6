// CollisionWorld::collide and ::distance must not allocate once the world is built (the
// validity checker and the certified validator call them millions of times). This binary
// interposes malloc (glibc's __libc_malloc does the work) and counts calls during the queries.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <random>

#include "multiarm/collision/collision_world.hpp"
#include "support/allocation_counter.hpp"
#include "support/test_support.hpp"

using multiarm::test::g_allocations;
using multiarm::test::g_counting;

namespace multiarm::collision {
namespace {

TEST(CollisionHotPath, CollideAndDistanceDoNotAllocate) {
  for (const char* file : {"environments/sand_pool.yaml", "environments/three_gantries.yaml"}) {
    SCOPED_TRACE(file);
    const scene::Scene s = scene::Scene::fromFile(test::sourcePath(file));
    CollisionWorld w(s);
    std::mt19937 rng(9);
    const Eigen::VectorXd lo = s.compositeLower(), hi = s.compositeUpper();
    std::vector<Eigen::VectorXd> qs;
    for (int k = 0; k < 500; ++k) {
      Eigen::VectorXd q(s.totalDof());
      for (int i = 0; i < q.size(); ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
      qs.push_back(q);
    }
    // Warm up: the contact buffer reaches its (small) working capacity.
    for (const auto& q : qs) w.distance(q);
    long valid = 0;
    double sum = 0.0;
    g_allocations = 0;
    g_counting = true;
    CollisionRequest masked_collide;
    masked_collide.robots = 0b101;
    DistanceRequest masked_distance;
    masked_distance.robots = 0b011;
    for (const auto& q : qs) {
      valid += w.collide(q).valid();
      sum += w.distance(q).minimum();
      valid += w.collide(q, masked_collide).valid();
      sum += std::min(1.0, w.distance(q, masked_distance).minimum());
    }
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0);
    EXPECT_GT(valid, 0);
    EXPECT_GT(sum, 0.0);
    // The counter works: copying a world allocates its workspaces.
    g_allocations = 0;
    g_counting = true;
    const CollisionWorld copy(w);
    g_counting = false;
    EXPECT_GT(g_allocations.load(), 0);
  }
}

}  // namespace
}  // namespace multiarm::collision
