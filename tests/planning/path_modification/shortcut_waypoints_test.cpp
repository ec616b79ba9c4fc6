// shortcutWaypoints (issue #15, fewer and longer segments for corner blending): the ends stay,
// the count only falls, and every segment of the result is free — checked independently of the
// motion validator by posing the collision world every 1 mm along it.
#include <gtest/gtest.h>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/planning/fixed_paths/profiled_paths.hpp"
#include "multiarm/planning/ompl/planner_factory.hpp"
#include "multiarm/planning/ompl/space_information.hpp"
#include "multiarm/planning/repair/path_repair.hpp"
#include "multiarm/planning/repair/synchronous_path.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/scenes.hpp"

namespace mp = multiarm::planning;
namespace ms = multiarm::scene;
namespace mc = multiarm::collision;
namespace mt = multiarm::trajectory;

namespace {

const bool kQuietOmpl = [] {
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_WARN);
  return true;
}();

using multiarm::test::sandPool;

/// First point [fraction of the segment] where the straight segment a → b collides or comes
/// closer than the safety distance, posed every `step` of composite joint distance; -1: none.
double firstBlockedFraction(mc::CollisionWorld& world, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                            double step = 1e-3) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  for (int i = 0; i <= n; ++i) {
    const double f = static_cast<double>(i) / n;
    const mc::CollisionResult c = world.collide(a + f * (b - a));
    if (c.in_collision || c.safety_violation) return f;
  }
  return -1.0;
}

/// The repaired composite path of a sand-pool problem (as planPathModification builds it).
std::vector<Eigen::VectorXd> repairedWaypoints(const std::string& problem, unsigned seed) {
  const ms::Scene& scene = sandPool();
  const auto fixed =
      mp::fixed_paths::profiledTrajectories(scene, scene.problem(problem), mt::ProfileType::FourThreeFour);
  const mp::repair::SynchronousPath original = mp::repair::sampleSynchronous(scene, fixed, 17);
  const auto si = mp::ompl::makeSpaceInformation(scene);
  const mp::ompl::OmplSeedScope scope(seed);
  const mp::repair::PathModificationResult r =
      mp::repair::modifyPath(si, original, "RRTConnect", ::ompl::base::timedPlannerTerminationCondition(10.0));
  EXPECT_TRUE(r.solved) << problem << ": " << r.reason;
  return r.waypoints;
}

}  // namespace

// On the repaired paths of crossing, acute and obtuse the count falls (to at most a third), the
// ends are the same, and every segment of the result is free at 1 mm.
TEST(ShortcutWaypoints, FewerSegmentsEveryOneFree) {
  const ms::Scene& scene = sandPool();
  const auto si = mp::ompl::makeSpaceInformation(scene);
  mc::CollisionWorld world(scene);
  for (const char* problem : {"crossing", "acute", "obtuse"}) {
    SCOPED_TRACE(problem);
    const std::vector<Eigen::VectorXd> before = repairedWaypoints(problem, 3);
    ASSERT_GE(before.size(), 3u);
    std::vector<Eigen::VectorXd> after = before;
    const int removed = mp::repair::shortcutWaypoints(*si, after);
    EXPECT_EQ(removed, static_cast<int>(before.size() - after.size()));
    EXPECT_LE(3 * after.size(), before.size());
    ASSERT_GE(after.size(), 2u);
    EXPECT_EQ(after.front(), before.front());
    EXPECT_EQ(after.back(), before.back());
    for (std::size_t k = 0; k + 1 < after.size(); ++k)
      EXPECT_LT(firstBlockedFraction(world, after[k], after[k + 1]), 0.0) << "segment " << k;
  }
}

// In free space every interior waypoint goes (one straight segment from start to goal); a path
// of two waypoints is left alone; and a stretch that is blocked keeps a corner.
TEST(ShortcutWaypoints, FreeZigZagBecomesOneSegmentABlockedOneKeepsACorner) {
  const ms::Scene& scene = sandPool();
  const auto si = mp::ompl::makeSpaceInformation(scene);
  mc::CollisionWorld world(scene);
  const Eigen::VectorXd q0 = scene.problem("crossing").start;
  std::vector<Eigen::VectorXd> zigzag(6, q0);
  for (int k = 1; k < 6; ++k) {
    zigzag[static_cast<std::size_t>(k)][1] += 0.05 * (k % 2);  // the transmitter weaves along y
    zigzag[static_cast<std::size_t>(k)][0] += 0.05 * k;        // while it moves along x
  }
  for (std::size_t k = 0; k + 1 < zigzag.size(); ++k)
    ASSERT_LT(firstBlockedFraction(world, zigzag[k], zigzag[k + 1]), 0.0);
  std::vector<Eigen::VectorXd> w = zigzag;
  EXPECT_EQ(mp::repair::shortcutWaypoints(*si, w), 4);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0], zigzag.front());
  EXPECT_EQ(w[1], zigzag.back());
  EXPECT_EQ(mp::repair::shortcutWaypoints(*si, w), 0);

  // The problem's straight start → goal collides (the premise); its repaired path does
  // not, so at least one corner stays.
  const ms::Problem& p = scene.problem("crossing");
  ASSERT_GE(firstBlockedFraction(world, p.start, p.goal, 1e-2), 0.0);
  std::vector<Eigen::VectorXd> repaired = repairedWaypoints("crossing", 3);
  mp::repair::shortcutWaypoints(*si, repaired);
  EXPECT_GE(repaired.size(), 3u);
}

// A passed deadline leaves the path as it is (the same zig-zag loses its four corners without).
TEST(ShortcutWaypoints, APassedDeadlineLeavesThePathAsItIs) {
  const ms::Scene& scene = sandPool();
  const auto si = mp::ompl::makeSpaceInformation(scene);
  const Eigen::VectorXd q0 = scene.problem("crossing").start;
  std::vector<Eigen::VectorXd> zigzag(6, q0);
  for (int k = 1; k < 6; ++k) {
    zigzag[static_cast<std::size_t>(k)][1] += 0.05 * (k % 2);
    zigzag[static_cast<std::size_t>(k)][0] += 0.05 * k;
  }
  std::vector<Eigen::VectorXd> w = zigzag;
  EXPECT_EQ(mp::repair::shortcutWaypoints(*si, w, mp::types::Deadline::after(0.0)), 0);
  EXPECT_EQ(w, zigzag);
  EXPECT_EQ(mp::repair::shortcutWaypoints(*si, w, mp::types::Deadline::after(3600.0)), 4);
  EXPECT_EQ(w.size(), 2u);
}
