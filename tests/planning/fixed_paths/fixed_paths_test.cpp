// Fixed paths: the profiled path when it is free of the static scene, a single-arm OMPL detour
// (certified against the static scene only) when it hits an obstacle, and a clear refusal when
// a knot itself is in collision.
#include "multiarm/planning/fixed_paths/fixed_paths.hpp"

#include <gtest/gtest.h>

#include <ompl/util/Console.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/planning/certification/certification.hpp"
#include "multiarm/planning/fixed_paths/profiled_paths.hpp"
#include "multiarm/planning/repair/conflict_window.hpp"
#include "multiarm/scene/scene.hpp"
#include "planning/dense_check.hpp"
#include "support/test_support.hpp"

namespace {

namespace mp = multiarm::planning;
namespace ms = multiarm::scene;
namespace mc = multiarm::collision;
namespace mt = multiarm::trajectory;

const ms::Scene& portalCell() {
  static const ms::Scene scene = [] {
    ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
    return ms::Scene::fromFile(multiarm::test::sourcePath("environments/portal_cell.yaml"));
  }();
  return scene;
}

/// First time (1 ms steps) robot r alone touches the static scene; -1 when never.
double firstStaticHit(const ms::Scene& scene, int r, const mt::JointTrajectory& t) {
  const ms::Scene alone = scene.withRobots({r});
  mc::CollisionWorld world(alone);
  for (double s = 0.0; s <= t.endTime() + 1e-12; s += 1e-3) {
    if (world.collide(t.evaluate(s).positions).in_collision) return s;
  }
  return -1.0;
}

TEST(FixedPaths, ProfiledPathThroughThePressIsReplacedByACertifiedDetour) {
  const ms::Scene& scene = portalCell();
  const ms::Problem& problem = scene.problem("transfer");
  // The premise: the loader's own profiled path runs into the press, the unloader's does not.
  const auto profiled = mp::fixed_paths::profiledTrajectories(scene, problem, mt::ProfileType::FourThreeFour);
  ASSERT_GE(firstStaticHit(scene, 0, profiled[0]), 0.0);
  ASSERT_LT(firstStaticHit(scene, 1, profiled[1]), 0.0);

  mp::fixed_paths::FixedPathsRequest request;
  const mp::fixed_paths::FixedPathsResult fixed = mp::fixed_paths::fixedPaths(scene, problem, request);
  ASSERT_TRUE(fixed.ok()) << fixed.reason;
  ASSERT_EQ(fixed.paths.size(), 2u);
  EXPECT_EQ(fixed.paths[0].kind, mp::fixed_paths::FixedPathKind::StaticDetour);
  EXPECT_NE(fixed.paths[0].static_hit.find("press"), std::string::npos) << fixed.paths[0].static_hit;
  EXPECT_GE(fixed.paths[0].planner_calls, 1);
  EXPECT_NE(fixed.paths[1].kind, mp::fixed_paths::FixedPathKind::StaticDetour);
  EXPECT_NE(fixed.note(request.profile).find("static detour for loader"), std::string::npos)
      << fixed.note(request.profile);

  // Independent dense check of the detour against the static scene: no contact, and it keeps
  // clear of the press it goes round instead of grazing it (planned with 2 cm padding).
  EXPECT_LT(firstStaticHit(scene, 0, fixed.paths[0].trajectory), 0.0);
  {
    const ms::Scene alone = scene.withRobots({0});
    mc::CollisionWorld world(alone);
    double closest = 1e9;
    for (double t = 0.0; t <= fixed.paths[0].trajectory.endTime(); t += 1e-3)
      closest = std::min(closest, world.distance(fixed.paths[0].trajectory.evaluate(t).positions).obstacle.distance);
    EXPECT_GT(closest, 0.015);
  }
  // Same start and goal, at rest at both ends, within the loader's limits (certifier's limit checks).
  const mt::JointTrajectory& detour = fixed.paths[0].trajectory;
  const auto& arm = problem.arms[0];
  EXPECT_TRUE(multiarm::test::matrixNear(detour.evaluate(0.0).positions, arm.start, 1e-9));
  EXPECT_TRUE(multiarm::test::matrixNear(detour.evaluate(detour.endTime()).positions, arm.goal, 1e-9));
  EXPECT_LT(detour.evaluate(0.0).velocities.norm(), 1e-9);
  EXPECT_LT(detour.evaluate(detour.endTime()).velocities.norm(), 1e-9);
  const ms::Scene alone = scene.withRobots({0});
  const multiarm::test::DenseCheck dense = multiarm::test::denseCheck(alone, {detour});
  EXPECT_TRUE(dense.clean()) << dense.what << " at t = " << dense.first_violation;
}

// The static check certifies each robot alone in the plan's own world (the other robots outside
// the robot mask): the verdict, where it fails, and the very steps are those of the one-robot
// world it used to build — on a path that hits the press and on free paths of two and three robots.
TEST(FixedPaths, OneRobotInThePlanWorldCertifiesAsInItsOwnWorld) {
  for (const auto& [file, name] : std::vector<std::pair<std::string, std::string>>{
           {"environments/portal_cell.yaml", "transfer"}, {"environments/three_gantries.yaml", "three_way"}}) {
    const ms::Scene scene = ms::Scene::fromFile(multiarm::test::sourcePath(file));
    const auto profiled =
        mp::fixed_paths::profiledTrajectories(scene, scene.problem(name), mt::ProfileType::FourThreeFour);
    mc::CollisionWorld world(scene);
    bool hit = false;
    for (int r = 0; r < scene.robotCount(); ++r) {
      const ms::Scene alone = scene.withRobots({r});
      mc::CollisionWorld own(alone);
      const mp::certification::CertificationResult a = mp::certification::certifyRobotTrajectory(world, r, profiled[r]);
      const mp::certification::CertificationResult b = mp::certification::certifyTrajectories(own, {profiled[r]});
      SCOPED_TRACE(file + " robot " + std::to_string(r));
      EXPECT_EQ(a.collision_free, b.collision_free);
      EXPECT_EQ(a.certified, b.certified);
      EXPECT_EQ(a.distance_queries, b.distance_queries);
      EXPECT_EQ(a.time_steps, b.time_steps);
      EXPECT_DOUBLE_EQ(a.min_clearance_m, b.min_clearance_m);
      EXPECT_EQ(std::isnan(a.first_violation_time_s), std::isnan(b.first_violation_time_s));
      if (!b.collision_free) {
        EXPECT_DOUBLE_EQ(a.first_violation_time_s, b.first_violation_time_s);
      }
      EXPECT_EQ(a.violation, b.violation);
      hit = hit || !b.collision_free;
    }
    // The premise of the portal cell: its loader hits the press (a failing verdict is compared too).
    if (name == "transfer") {
      EXPECT_TRUE(hit);
    }
  }
  mc::CollisionWorld world(portalCell());
  EXPECT_THROW(mp::certification::certifyRobotTrajectory(
                   world, 2,
                   mp::fixed_paths::profiledTrajectories(portalCell(), portalCell().problem("transfer"),
                                                         mt::ProfileType::FourThreeFour)[0]),
               multiarm::Error);
}

// Given the plan's world, fixed paths build no collision model of their own unless a detour must
// be planned (its OMPL space is a one-robot scene): one for the portal cell's loader, none on
// sand_pool's crossing.
TEST(FixedPaths, BuildOnlyTheDetoursOneRobotModels) {
  const ms::Scene sand = ms::Scene::fromFile(multiarm::test::sourcePath("environments/sand_pool.yaml"));
  mc::CollisionWorld sand_world(sand);
  long before = mc::collisionModelsBuilt();
  const mp::fixed_paths::FixedPathsResult free = mp::fixed_paths::fixedPaths(sand_world, sand.problem("crossing"), {});
  ASSERT_TRUE(free.ok()) << free.reason;
  EXPECT_EQ(mc::collisionModelsBuilt() - before, 0);
  mc::CollisionWorld cell_world(portalCell());
  before = mc::collisionModelsBuilt();
  const mp::fixed_paths::FixedPathsResult detour =
      mp::fixed_paths::fixedPaths(cell_world, portalCell().problem("transfer"), {});
  ASSERT_TRUE(detour.ok()) << detour.reason;
  ASSERT_EQ(detour.paths[0].kind, mp::fixed_paths::FixedPathKind::StaticDetour);
  EXPECT_EQ(mc::collisionModelsBuilt() - before, 1);
  // The same paths as with a world built for the call.
  const mp::fixed_paths::FixedPathsResult own =
      mp::fixed_paths::fixedPaths(portalCell(), portalCell().problem("transfer"), {});
  ASSERT_TRUE(own.ok()) << own.reason;
  for (std::size_t r = 0; r < own.paths.size(); ++r) {
    const auto& a = detour.paths[r].trajectory;
    const auto& b = own.paths[r].trajectory;
    ASSERT_DOUBLE_EQ(a.endTime(), b.endTime());
    for (double t = 0.0; t <= a.endTime(); t += 0.01)
      EXPECT_TRUE(multiarm::test::matrixNear(a.evaluate(t).positions, b.evaluate(t).positions, 0.0));
  }
}

TEST(FixedPaths, FreeProfiledPathsAreKeptAsTheyAre) {
  const ms::Scene scene = ms::Scene::fromFile(multiarm::test::sourcePath("environments/sand_pool.yaml"));
  const ms::Problem& problem = scene.problem("crossing");
  const mp::fixed_paths::FixedPathsRequest request;
  const mp::fixed_paths::FixedPathsResult fixed = mp::fixed_paths::fixedPaths(scene, problem, request);
  ASSERT_TRUE(fixed.ok()) << fixed.reason;
  // The same profile as the request's (the receiver's spline passes through its knots, so it
  // differs from the 434; they used to coincide only because both fell back to resting).
  const auto profiled = mp::fixed_paths::profiledTrajectories(scene, problem, request.profile);
  for (int r = 0; r < 2; ++r) {
    EXPECT_NE(fixed.paths[r].kind, mp::fixed_paths::FixedPathKind::StaticDetour);
    const auto& a = fixed.paths[r].trajectory;
    ASSERT_DOUBLE_EQ(a.endTime(), profiled[r].endTime());
    for (double t = 0.0; t <= a.endTime(); t += 0.5)
      EXPECT_TRUE(multiarm::test::matrixNear(a.evaluate(t).positions, profiled[r].evaluate(t).positions, 0.0));
  }
}

TEST(FixedPaths, SameSeedSameDetour) {
  const ms::Scene& scene = portalCell();
  mp::fixed_paths::FixedPathsRequest request;
  request.seed = 7;
  const auto a = mp::fixed_paths::fixedPaths(scene, scene.problem("transfer"), request);
  const auto b = mp::fixed_paths::fixedPaths(scene, scene.problem("transfer"), request);
  ASSERT_TRUE(a.ok() && b.ok());
  const auto& ta = a.paths[0].trajectory;
  const auto& tb = b.paths[0].trajectory;
  ASSERT_DOUBLE_EQ(ta.endTime(), tb.endTime());
  for (double t = 0.0; t <= ta.endTime(); t += 0.01)
    EXPECT_TRUE(multiarm::test::matrixNear(ta.evaluate(t).positions, tb.evaluate(t).positions, 0.0));
}

/// The portal cell with the loader's lift-off moved into the press.
ms::Scene cellWithKnotInPress() {
  std::string yaml = multiarm::test::readFile(multiarm::test::sourcePath("environments/portal_cell.yaml"));
  const std::string from = "loader:   [3.5, 1.25, 0.45, 0.0, 0.0, 0.0]\n    goal:";
  const std::string to = "loader:   [2.0, 1.25, 0.45, 0.0, 0.0, 0.0]\n    goal:";
  const auto at = yaml.find(from);
  EXPECT_NE(at, std::string::npos);
  yaml.replace(at, from.size(), to);
  return ms::Scene::fromString(yaml, "knot_in_press.yaml", multiarm::test::sourcePath("environments"));
}

TEST(FixedPaths, KnotInCollisionIsReportedNotPlannedAround) {
  const ms::Scene scene = cellWithKnotInPress();
  const mp::fixed_paths::FixedPathsResult fixed = mp::fixed_paths::fixedPaths(scene, scene.problem("transfer"), {});
  EXPECT_FALSE(fixed.ok());
  EXPECT_EQ(fixed.outcome, mp::types::Outcome::Impossible);
  EXPECT_NE(fixed.reason.find("loader"), std::string::npos) << fixed.reason;
  EXPECT_NE(fixed.reason.find("set_down"), std::string::npos) << fixed.reason;
  EXPECT_NE(fixed.reason.find("press"), std::string::npos) << fixed.reason;
}

TEST(FixedPaths, BadRequestIsAnError) {
  const ms::Scene& scene = portalCell();
  mp::fixed_paths::FixedPathsRequest request;
  request.planner = "NoSuchPlanner";
  EXPECT_THROW(mp::fixed_paths::fixedPaths(scene, scene.problem("transfer"), request), multiarm::Error);
  request = {};
  request.detour_time_limit_s = 0.0;
  EXPECT_THROW(mp::fixed_paths::fixedPaths(scene, scene.problem("transfer"), request), multiarm::Error);
  ms::Problem wrong = scene.problem("transfer");
  wrong.arms.pop_back();
  EXPECT_THROW(mp::fixed_paths::fixedPaths(scene, wrong, {}), multiarm::Error);
}

}  // namespace
