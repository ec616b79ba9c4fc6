// Path modification (strategy B): solved problems re-checked independently at 1 ms with the
// collision world, locality of the repair, determinism, the OMPL planner wrapper, the factory.
#include <gtest/gtest.h>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include <cmath>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/planning/certification/certification.hpp"
#include "multiarm/planning/fixed_paths/profiled_paths.hpp"
#include "multiarm/planning/ompl/planner_factory.hpp"
#include "multiarm/planning/ompl/space_information.hpp"
#include "multiarm/planning/ompl_planners/path_modification_planner.hpp"
#include "multiarm/planning/path_modification/path_modification.hpp"
#include "multiarm/planning/repair/conflict_window.hpp"
#include "multiarm/planning/repair/path_repair.hpp"
#include "multiarm/planning/repair/synchronous_path.hpp"
#include "multiarm/planning/smoothing/composite_smoothing.hpp"
#include "multiarm/scene/scene.hpp"
#include "planning/dense_check.hpp"
#include "support/scenes.hpp"
#include "support/test_support.hpp"

namespace mp = multiarm::planning;
namespace ms = multiarm::scene;
namespace mc = multiarm::collision;
namespace mt = multiarm::trajectory;
using multiarm::test::DenseCheck;
using multiarm::test::denseCheck;

namespace {

/// OMPL's informational messages would drown the test output.
const bool kQuietOmpl = [] {
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_WARN);
  return true;
}();

using multiarm::test::sandPool;

mp::types::PlanOptions pathModifyOptions(std::uint32_t seed = 7) {
  mp::types::PlanOptions o;
  o.strategy = mp::types::Strategy::PathModification;
  o.seed = seed;
  o.time_limit_s = 10.0;
  return o;
}

using multiarm::test::portalCell;

void expectSolvedAndClean(const std::string& problem, const ms::Scene& scene = sandPool()) {
  const mp::types::PlanResult result =
      mp::path_modification::planPathModification(scene, scene.problem(problem), pathModifyOptions());
  ASSERT_TRUE(result.solved()) << problem << ": " << result.reason;
  EXPECT_TRUE(result.report.certified);
  ASSERT_EQ(result.trajectories.size(), 2u);
  const DenseCheck check = denseCheck(scene, result.trajectories);
  EXPECT_FALSE(check.collision) << check.what << " at " << check.first_violation;
  EXPECT_FALSE(check.safety) << check.what << " at " << check.first_violation;
  EXPECT_FALSE(check.limits) << check.what << " at " << check.first_violation;
  EXPECT_FALSE(check.continuity) << check.what << " at " << check.first_violation;
  // The motion goes from the problem's start to its goal.
  const ms::Problem& p = scene.problem(problem);
  EXPECT_TRUE(multiarm::test::matrixNear(result.positionsAt(0.0), p.start, 1e-9));
  EXPECT_TRUE(multiarm::test::matrixNear(result.positionsAt(1e9), p.goal, 1e-9));
}

}  // namespace

TEST(PathModification, SolvesHeadOn) { expectSolvedAndClean("head_on"); }
TEST(PathModification, SolvesSanDiego) { expectSolvedAndClean("san_diego"); }
TEST(PathModification, SolvesCrossing) { expectSolvedAndClean("crossing"); }
// The loader's profiled path runs into the press: path modification starts from its static
// detour (the same fixed paths as time adjustment).
TEST(PathModification, SolvesThePortalCellFromTheStaticDetour) {
  expectSolvedAndClean("transfer", portalCell());
  const mp::types::PlanResult result =
      mp::path_modification::planPathModification(portalCell(), portalCell().problem("transfer"), pathModifyOptions());
  EXPECT_NE(result.report.method.find("static detour for loader"), std::string::npos) << result.report.method;
}

// Regression: a goal exactly at a joint limit (the transmitter's mast at its lower end stop,
// z = 1.0 m, after lift-off and set-down knots with 6/16/6 s segments) was refused as "the goal
// state is in collision or closer than the safety distance": the profile evaluated at its end
// lands a rounding error past the limit, and OMPL's bounds check rejected the sampled goal.
TEST(PathModification, GoalExactlyAtAJointLimit) {
  const ms::Scene& scene = sandPool();
  const ms::Problem& problem = scene.problem("crossing");
  const ms::Robot& transmitter = scene.robots()[0];
  ASSERT_EQ(problem.goal[transmitter.offset + 2], transmitter.upper[2]);  // the goal is on the limit
  const auto fixed = mp::fixed_paths::profiledTrajectories(scene, problem, pathModifyOptions().profile);
  const mp::repair::SynchronousPath path = mp::repair::sampleSynchronous(scene, fixed, 200);
  for (const Eigen::VectorXd& q : {path.states.front(), path.states.back()}) {
    for (const ms::Robot& r : scene.robots())
      for (int j = 0; j < r.dof(); ++j) {
        EXPECT_LE(q[r.offset + j], r.upper[j]) << r.name << " joint " << j;
        EXPECT_GE(q[r.offset + j], r.lower[j]) << r.name << " joint " << j;
      }
  }
  EXPECT_TRUE(multiarm::test::matrixNear(path.states.back(), problem.goal, 1e-9));
  expectSolvedAndClean("crossing");
}

TEST(PathModification, FixedPathsOfHeadOnConflict) {
  // The unmodified synchronous execution really breaks the safety distance (else the test
  // above proves nothing about modification).
  const ms::Scene& scene = sandPool();
  const auto fixed =
      mp::fixed_paths::profiledTrajectories(scene, scene.problem("head_on"), mt::ProfileType::FourThreeFour);
  const DenseCheck check = denseCheck(scene, fixed, 5e-3);
  EXPECT_TRUE(check.collision || check.safety);
}

TEST(PathModification, LocalRepairTouchesOnlyTheConflictWindow) {
  const ms::Scene& scene = sandPool();
  for (const std::string name : {"head_on", "crossing", "san_diego"}) {
    const auto fixed =
        mp::fixed_paths::profiledTrajectories(scene, scene.problem(name), mt::ProfileType::FourThreeFour);
    const mp::repair::SynchronousPath original = mp::repair::sampleSynchronous(scene, fixed, 17);
    const auto si = mp::ompl::makeSpaceInformation(scene);
    const mp::ompl::OmplSeedScope seed(3);
    const mp::repair::PathModificationResult r =
        mp::repair::modifyPath(si, original, "RRTConnect", ::ompl::base::timedPlannerTerminationCondition(10.0));
    ASSERT_TRUE(r.solved) << name << ": " << r.reason;
    ASSERT_FALSE(r.windows.empty()) << name;
    ASSERT_FALSE(r.fallback) << name;
    ASSERT_FALSE(r.repairs.empty()) << name;
    // Walk the result: outside the repairs it is the original sample sequence, exactly.
    int w = 0;  // waypoint index
    int k = 0;  // original sample index
    for (const mp::repair::PathRepair& repair : r.repairs) {
      for (; k <= repair.entry; ++k, ++w) {
        ASSERT_LT(w, static_cast<int>(r.waypoints.size()));
        EXPECT_EQ(r.waypoints[static_cast<size_t>(w)], original.states[static_cast<size_t>(k)])
            << name << " sample " << k;
      }
      EXPECT_EQ(w - 1, repair.first_waypoint);
      w = repair.last_waypoint;
      k = repair.exit;
      // Each repair covers at least one conflict window.
      bool covers = false;
      for (const auto& win : r.windows) covers |= (repair.entry <= win.entry && win.exit <= repair.exit);
      EXPECT_TRUE(covers) << name;
    }
    for (; k < static_cast<int>(original.states.size()); ++k, ++w) {
      ASSERT_LT(w, static_cast<int>(r.waypoints.size()));
      EXPECT_EQ(r.waypoints[static_cast<size_t>(w)], original.states[static_cast<size_t>(k)])
          << name << " sample " << k;
    }
    EXPECT_EQ(w, static_cast<int>(r.waypoints.size())) << name;
    // Every segment of the result is accepted by the certified validator.
    ::ompl::base::ScopedState<> a(si), b(si);
    for (size_t i = 0; i + 1 < r.waypoints.size(); ++i) {
      const Eigen::VectorXd& qa = r.waypoints[i];
      const Eigen::VectorXd& qb = r.waypoints[i + 1];
      for (int j = 0; j < qa.size(); ++j) {
        a[static_cast<unsigned>(j)] = qa[j];
        b[static_cast<unsigned>(j)] = qb[j];
      }
      EXPECT_TRUE(si->checkMotion(a.get(), b.get())) << name << " segment " << i;
    }
  }
}

TEST(PathModification, HeldJointsStayPutWhereTheValidatorAllows) {
  // The wrists (revolute joints) do not turn in the fixed paths: held, a detour that the
  // validator accepts without them turning leaves them at their entry values. Every segment of
  // the result is certified either way, and bad indices are refused.
  const ms::Scene& scene = sandPool();
  const std::vector<int> wrists = mp::repair::revoluteJointIndices(scene);
  EXPECT_EQ(wrists, (std::vector<int>{3, 4, 5, 9, 10, 11}));  // roll, pitch, yaw of each gantry
  // Detours whose waypoints all keep the wrists at the entry values, with and without holding.
  auto stillDetours = [&](const mp::repair::PathModificationOptions& options, int& repairs) {
    int still_count = 0;
    repairs = 0;
    for (const std::string name : {"head_on", "crossing", "san_diego"}) {
      const auto fixed =
          mp::fixed_paths::profiledTrajectories(scene, scene.problem(name), mt::ProfileType::FourThreeFour);
      const mp::repair::SynchronousPath original = mp::repair::sampleSynchronous(scene, fixed, 17);
      const auto si = mp::ompl::makeSpaceInformation(scene);
      for (std::uint32_t seed = 1; seed <= 4; ++seed) {
        const mp::ompl::OmplSeedScope scope(seed);
        const mp::repair::PathModificationResult r = mp::repair::modifyPath(
            si, original, "RRTConnect", ::ompl::base::timedPlannerTerminationCondition(10.0), options);
        EXPECT_TRUE(r.solved) << name << ": " << r.reason;
        ::ompl::base::ScopedState<> a(si), b(si);
        for (size_t i = 0; i + 1 < r.waypoints.size(); ++i) {
          for (int j = 0; j < scene.totalDof(); ++j) {
            a[static_cast<unsigned>(j)] = r.waypoints[i][j];
            b[static_cast<unsigned>(j)] = r.waypoints[i + 1][j];
          }
          EXPECT_TRUE(si->checkMotion(a.get(), b.get())) << name << " seed " << seed << " segment " << i;
        }
        for (const mp::repair::PathRepair& repair : r.repairs) {
          ++repairs;
          bool still = true;
          const Eigen::VectorXd& entry = r.waypoints[static_cast<size_t>(repair.first_waypoint)];
          for (int w = repair.first_waypoint; w <= repair.last_waypoint; ++w) {
            for (int j : wrists) still &= r.waypoints[static_cast<size_t>(w)][j] == entry[j];
          }
          still_count += still ? 1 : 0;
        }
      }
    }
    return still_count;
  };
  mp::repair::PathModificationOptions options;
  int repairs_free = 0, repairs_held = 0;
  const int free_still = stillDetours(options, repairs_free);
  options.hold_joints = wrists;
  const int held_still = stillDetours(options, repairs_held);
  // Not every detour can keep the wrists still, but these do (seeded: 12 of 12); unheld, a
  // planner's random samples turn them (0 of 12).
  EXPECT_GT(held_still, repairs_held / 2) << held_still << " of " << repairs_held;
  EXPECT_GT(held_still, free_still) << free_still << " of " << repairs_free << " without holding";
  options.hold_joints = {12};
  const auto si = mp::ompl::makeSpaceInformation(scene);
  const auto fixed =
      mp::fixed_paths::profiledTrajectories(scene, scene.problem("head_on"), mt::ProfileType::FourThreeFour);
  EXPECT_THROW(mp::repair::modifyPath(si, mp::repair::sampleSynchronous(scene, fixed, 17), "RRTConnect",
                                      ::ompl::base::timedPlannerTerminationCondition(10.0), options),
               multiarm::Error);
  // An unknown planner name is refused before any work, naming it and the known ones.
  try {
    mp::repair::modifyPath(si, mp::repair::sampleSynchronous(scene, fixed, 17), "NoSuchPlanner",
                           ::ompl::base::timedPlannerTerminationCondition(10.0));
    ADD_FAILURE() << "accepted";
  } catch (const multiarm::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'NoSuchPlanner'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("RRTConnect"), std::string::npos) << e.what();
  }
}

TEST(PathModification, CertificationLimitsAreExactAtTheEdge) {
  // The plan retimed exactly onto its tightest velocity or acceleration limit (the jerk-limited
  // timing stays a little below it). The certifier encloses each segment without root finding and
  // computes exact peaks only near a limit: at the edge it passes, 0.1 % faster it fails, naming
  // the exact peak, and 0.1 % slower it passes.
  const ms::Scene& scene = sandPool();
  const mp::types::PlanResult plan =
      mp::path_modification::planPathModification(scene, scene.problem("crossing"), pathModifyOptions());
  ASSERT_TRUE(plan.solved()) << plan.reason;
  mc::CollisionWorld world(scene);
  EXPECT_TRUE(mp::certification::certifyTrajectories(world, plan.trajectories).certified);
  double edge = 0.0;  // timeScaled(edge) puts the tightest peak exactly on its limit
  for (size_t r = 0; r < plan.trajectories.size(); ++r) {
    const ms::Robot& robot = scene.robots()[r];
    const Eigen::VectorXd v = plan.trajectories[r].peakVelocities(), a = plan.trajectories[r].peakAccelerations();
    for (int j = 0; j < robot.dof(); ++j)
      edge = std::max({edge, v[j] / robot.velocity[j], std::sqrt(a[j] / robot.acceleration[j])});
  }
  ASSERT_GT(edge, 0.5);
  auto scaled = [&](double factor) {
    std::vector<mt::JointTrajectory> out;
    for (const auto& t : plan.trajectories) out.push_back(t.timeScaled(factor * edge));
    return out;
  };
  EXPECT_TRUE(mp::certification::certifyTrajectories(world, scaled(1.0)).certified);
  const auto slower = scaled(1.001);
  const mp::certification::CertificationResult ok = mp::certification::certifyTrajectories(world, slower);
  EXPECT_TRUE(ok.certified) << ok.violation;
  const auto faster = scaled(1.0 / 1.001);
  const mp::certification::CertificationResult bad = mp::certification::certifyTrajectories(world, faster);
  EXPECT_FALSE(bad.certified);
  EXPECT_FALSE(bad.within_limits);
  EXPECT_TRUE(bad.collision_free);  // the same path, so still free (the timing only)
  // The reported peak is the exact one of the first joint over its limit.
  double worst = 0.0;
  std::string exact;
  for (size_t r = 0; r < faster.size() && exact.empty(); ++r) {
    const ms::Robot& robot = scene.robots()[r];
    const Eigen::VectorXd v = faster[r].peakVelocities(), a = faster[r].peakAccelerations();
    for (int j = 0; j < robot.dof() && exact.empty(); ++j) {
      if (v[j] > robot.velocity[j] * (1 + 1e-6)) exact = multiarm::formatValue(v[j]);
      if (exact.empty() && a[j] > robot.acceleration[j] * (1 + 1e-6)) exact = multiarm::formatValue(a[j]);
      worst = std::max({worst, v[j] / robot.velocity[j], a[j] / robot.acceleration[j]});
    }
  }
  EXPECT_GT(worst, 1.0 + 1e-6);
  ASSERT_FALSE(exact.empty());
  EXPECT_NE(bad.violation.find(exact), std::string::npos) << bad.violation << " (exact " << exact << ")";
}

TEST(PathModification, SameSeedSameTrajectory) {
  const ms::Scene& scene = sandPool();
  const mp::types::PlanResult a =
      mp::path_modification::planPathModification(scene, scene.problem("head_on"), pathModifyOptions(11));
  // Something else consuming OMPL random numbers in between must not matter.
  {
    const mp::ompl::OmplSeedScope other(99);
    ::ompl::RNG rng;
    (void)rng.uniform01();
  }
  const mp::types::PlanResult b =
      mp::path_modification::planPathModification(scene, scene.problem("head_on"), pathModifyOptions(11));
  ASSERT_TRUE(a.solved() && b.solved());
  ASSERT_EQ(a.trajectories.size(), b.trajectories.size());
  for (size_t r = 0; r < a.trajectories.size(); ++r) {
    ASSERT_EQ(a.trajectories[r].knots(), b.trajectories[r].knots());
    for (int j = 0; j < a.trajectories[r].dof(); ++j) {
      for (int s = 0; s < a.trajectories[r].segmentCount(); ++s) {
        EXPECT_EQ(a.trajectories[r].joint(j).coefficients(s), b.trajectories[r].joint(j).coefficients(s));
      }
    }
  }
}

TEST(PathModification, OmplPlannerWrapper) {
  const ms::Scene& scene = sandPool();
  const ms::Problem& problem = scene.problem("head_on");
  const auto si = mp::ompl::makeSpaceInformation(scene);
  const auto fixed = mp::fixed_paths::profiledTrajectories(scene, problem, mt::ProfileType::FourThreeFour);
  auto planner =
      std::make_shared<mp::ompl_planners::PathModificationPlanner>(si, mp::repair::sampleSynchronous(scene, fixed, 17));
  EXPECT_EQ(planner->getName(), "PathModification");
  planner->setSeed(5);
  EXPECT_TRUE(planner->params().setParam("planner", "RRTConnect"));
  auto pdef = std::make_shared<::ompl::base::ProblemDefinition>(si);
  ::ompl::base::ScopedState<> start(si), goal(si);
  for (int j = 0; j < scene.totalDof(); ++j) {
    start[static_cast<unsigned>(j)] = problem.start[j];
    goal[static_cast<unsigned>(j)] = problem.goal[j];
  }
  pdef->setStartAndGoalStates(start, goal);
  planner->setProblemDefinition(pdef);
  planner->setup();
  ASSERT_EQ(planner->solve(::ompl::base::timedPlannerTerminationCondition(10.0)),
            ::ompl::base::PlannerStatus::EXACT_SOLUTION);
  auto path = std::dynamic_pointer_cast<::ompl::geometric::PathGeometric>(pdef->getSolutionPath());
  ASSERT_TRUE(path);
  EXPECT_TRUE(path->check());  // every state valid and every segment certified
  EXPECT_FALSE(planner->lastResult().windows.empty());
  ::ompl::base::PlannerData data(si);
  planner->getPlannerData(data);
  EXPECT_EQ(data.numVertices(), path->getStateCount());
}

TEST(PlannerFactory, EveryNameAndAClearErrorOtherwise) {
  const ms::Scene& scene = sandPool();
  const auto si = mp::ompl::makeSpaceInformation(scene);
  const ms::Problem& problem = scene.problem("head_on");
  ::ompl::base::ScopedState<> start(si), goal(si);
  for (int j = 0; j < scene.totalDof(); ++j) {
    start[static_cast<unsigned>(j)] = problem.start[j];
    goal[static_cast<unsigned>(j)] = problem.goal[j];
  }
  for (const std::string& name : mp::ompl::plannerNames()) {
    const auto planner = mp::ompl::makePlanner(si, name);
    ASSERT_TRUE(planner) << name;
    EXPECT_EQ(planner->getName().empty(), false);
    auto pdef = std::make_shared<::ompl::base::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(start, goal);
    planner->setProblemDefinition(pdef);
    EXPECT_NO_THROW(planner->setup()) << name;
  }
  try {
    (void)mp::ompl::makePlanner(si, "RRTConect");
    FAIL() << "no error";
  } catch (const multiarm::Error& e) {
    EXPECT_NE(std::string(e.what()).find("RRTConect"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("planner"), std::string::npos) << e.what();
  }
}

TEST(CompositeSmoothing, SharedTimesThroughTheWaypointsWithinLimits) {
  const ms::Scene& scene = sandPool();
  const ms::Problem& p = scene.problem("head_on");
  mp::smoothing::CompositeSmoothingRequest request;
  Eigen::VectorXd mid = 0.5 * (p.start + p.goal);
  mid[2] = 0.1;  // lift the transmitter's mast on the way
  request.waypoints = {p.start, mid, p.goal};
  const mp::smoothing::CompositeSmoothingResult r = mp::smoothing::smoothCompositePath(scene, request);
  ASSERT_TRUE(r.ok) << r.reason;
  ASSERT_EQ(r.waypoint_times.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    Eigen::VectorXd q(scene.totalDof());
    for (int rb = 0; rb < scene.robotCount(); ++rb) {
      const auto& robot = scene.robots()[static_cast<size_t>(rb)];
      EXPECT_EQ(r.robots[static_cast<size_t>(rb)].knots(), r.robots[0].knots());  // shared times
      q.segment(robot.offset, robot.dof()) = r.robots[static_cast<size_t>(rb)].evaluate(r.waypoint_times[k]).positions;
    }
    EXPECT_TRUE(multiarm::test::matrixNear(q, request.waypoints[k], 1e-9));
  }
  for (int rb = 0; rb < scene.robotCount(); ++rb) {
    const auto& robot = scene.robots()[static_cast<size_t>(rb)];
    const auto& t = r.robots[static_cast<size_t>(rb)];
    EXPECT_TRUE(((t.peakVelocities().array() <= robot.velocity.array() * (1 + 1e-6))).all());
    EXPECT_TRUE(((t.peakAccelerations().array() <= robot.acceleration.array() * (1 + 1e-6))).all());
  }
  // Four waypoints take the requested four-knot profile.
  request.waypoints = {p.start, 0.75 * p.start + 0.25 * p.goal, 0.25 * p.start + 0.75 * p.goal, p.goal};
  request.profile = mt::ProfileType::ThreeFiveThree;
  EXPECT_EQ(mp::smoothing::smoothCompositePath(scene, request).profile, mt::ProfileType::ThreeFiveThree);
}

// A robot that arrives, waits while the other moves, and moves on keeps moving after
// flowThroughRests: its positions over the wait are spread between before and after (strictly
// monotone here), the other robot's and the end waypoints are untouched, and every segment stays
// valid under the certified motion validator.
TEST(PathModification, FlowThroughRestsSpreadsAWaitingRobot) {
  const ms::Scene& scene = sandPool();
  const Eigen::VectorXd q0 = scene.problem("crossing").start;
  std::vector<Eigen::VectorXd> w(5, q0);
  w[1][0] += 0.2;               // the transmitter moves along x ...
  w[2] = w[1], w[2][7] -= 0.1;  // ... waits while the receiver moves ...
  w[3] = w[2], w[3][7] -= 0.1;
  w[4] = w[3], w[4][0] += 0.2;  // ... and moves on
  const std::vector<Eigen::VectorXd> before = w;
  const auto si = mp::ompl::makeSpaceInformation(scene);
  EXPECT_EQ(mp::repair::flowThroughRests(*si, w), 1);
  ASSERT_EQ(w.size(), before.size());
  EXPECT_EQ(w.front(), before.front());
  EXPECT_EQ(w.back(), before.back());
  for (std::size_t k = 1; k < w.size(); ++k) {
    EXPECT_GT(w[k][0], w[k - 1][0]) << k;  // never at rest
    EXPECT_EQ(w[k].tail(6), before[k].tail(6)) << k;
    ::ompl::base::ScopedState<> a(si), b(si);
    for (int j = 0; j < 12; ++j) a[j] = w[k - 1][j], b[j] = w[k][j];
    EXPECT_TRUE(si->checkMotion(a.get(), b.get())) << k;
  }
  // Waiting before the first motion or after the last is not an interior rest.
  std::vector<Eigen::VectorXd> ends{q0, q0, q0, q0};
  ends[1][7] -= 0.1, ends[2] = ends[1], ends[2][0] += 0.2, ends[3] = ends[2];
  EXPECT_EQ(mp::repair::flowThroughRests(*si, ends), 0);
}
