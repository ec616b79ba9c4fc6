// Both cores (PlanOptions::threads): plans made with 1 and 2 threads are identical bit for bit —
// every polynomial coefficient, the report's counts and choices — and so are collision maps built
// by 1 and 3 workers; parallelFor runs each task once and reports the first failing task.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/core/parallel.hpp"
#include "multiarm/planning/plan.hpp"
#include "multiarm/planning/time_adjustment/collision_map.hpp"
#include "multiarm/planning/time_adjustment/time_adjustment.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/test_support.hpp"

namespace multiarm::planning {
namespace {

scene::Scene load(const std::string& name) { return scene::Scene::fromFile(test::sourcePath("environments/" + name)); }

// Bit-for-bit equality of two plans' trajectories and of what the report says was done.
void expectIdentical(const types::PlanResult& a, const types::PlanResult& b) {
  ASSERT_EQ(a.status, b.status) << a.reason << " / " << b.reason;
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.report.method, b.report.method);
  EXPECT_EQ(a.report.collision_checks, b.report.collision_checks);
  EXPECT_EQ(a.report.makespan_s, b.report.makespan_s);  // exact: same arithmetic in the same order
  EXPECT_EQ(a.report.min_clearance_m, b.report.min_clearance_m);
  ASSERT_EQ(a.trajectories.size(), b.trajectories.size());
  for (std::size_t r = 0; r < a.trajectories.size(); ++r) {
    const auto& ta = a.trajectories[r];
    const auto& tb = b.trajectories[r];
    ASSERT_EQ(ta.dof(), tb.dof());
    for (int j = 0; j < ta.dof(); ++j) {
      const auto& pa = ta.joint(j);
      const auto& pb = tb.joint(j);
      ASSERT_EQ(pa.segmentCount(), pb.segmentCount()) << "robot " << r << " joint " << j;
      for (int s = 0; s < pa.segmentCount(); ++s) {
        ASSERT_EQ(pa.segmentStart(s), pb.segmentStart(s));
        ASSERT_TRUE(pa.coefficients(s) == pb.coefficients(s)) << "robot " << r << " joint " << j << " segment " << s;
      }
    }
  }
}

TEST(Threads, PlansWithOneTwoAndThreeThreadsAreIdentical) {
  struct Case {
    const char* scene;
    const char* problem;
    types::Strategy strategy;
  };
  for (const Case& c : {Case{"sand_pool.yaml", "crossing", types::Strategy::Auto},
                        Case{"three_gantries.yaml", "three_way", types::Strategy::TimeAdjustment},
                        Case{"gantry_row_4.yaml", "shift_east", types::Strategy::Auto},
                        Case{"gantry_row_8.yaml", "shift_west", types::Strategy::TimeAdjustment}}) {
    SCOPED_TRACE(std::string(c.scene) + " " + c.problem);
    const scene::Scene s = load(c.scene);
    types::PlanOptions options;
    options.strategy = c.strategy;
    options.time_limit_s = 120.0;  // a property, not a timing: no deadline may cut either run short
    options.threads = 1;
    const types::PlanResult one = plan(s, c.problem, options);
    EXPECT_TRUE(one.solved()) << one.reason;
    for (int threads : {2, 3}) {
      options.threads = threads;
      const types::PlanResult more = plan(s, c.problem, options);
      expectIdentical(one, more);
    }
  }
}

// Every phase of time adjustment gives the same output for 1, 2 and 3 threads: the order, each
// step's map (leaves, evaluations), both schedules (polylines, bit for bit), the queries per phase
// and the report's metrics (computed beside the certification on more than one thread).
TEST(Threads, EveryPhaseOfTimeAdjustmentIsTheSameForAnyThreadCount) {
  struct Case {
    const char* scene;
    const char* problem;
  };
  for (const Case& c : {Case{"sand_pool.yaml", "crossing"}, Case{"thesis_robots.yaml", "crossing"},
                        Case{"three_gantries.yaml", "three_way"}, Case{"gantry_row_4.yaml", "shift_east"},
                        Case{"gantry_row_8.yaml", "shift_east"}}) {
    SCOPED_TRACE(std::string(c.scene) + " " + c.problem);
    const scene::Scene s = load(c.scene);
    types::PlanOptions options;
    options.time_limit_s = 120.0;  // no deadline may cut a run short
    options.threads = 1;
    const time_adjustment::TimeAdjustmentResult one = time_adjustment::timeAdjust(s, s.problem(c.problem), options);
    ASSERT_TRUE(one.plan.solved()) << one.plan.reason;
    ASSERT_FALSE(one.steps.empty());
    for (int threads : {2, 3}) {
      SCOPED_TRACE(std::to_string(threads) + " threads");
      options.threads = threads;
      const time_adjustment::TimeAdjustmentResult more = time_adjustment::timeAdjust(s, s.problem(c.problem), options);
      expectIdentical(one.plan, more.plan);
      EXPECT_EQ(one.order, more.order);
      EXPECT_EQ(one.time_scale, more.time_scale);
      ASSERT_EQ(one.steps.size(), more.steps.size());
      for (std::size_t k = 0; k < one.steps.size(); ++k) {
        const time_adjustment::CoordinationStep& a = one.steps[k];
        const time_adjustment::CoordinationStep& b = more.steps[k];
        EXPECT_EQ(a.robot, b.robot);
        EXPECT_EQ(a.fixed, b.fixed);
        ASSERT_EQ(a.map.has_value(), b.map.has_value());
        if (a.map) {
          EXPECT_EQ(a.map->evaluations(), b.map->evaluations());
          ASSERT_EQ(a.map->leaves().size(), b.map->leaves().size());
          for (std::size_t l = 0; l < a.map->leaves().size(); ++l) {
            EXPECT_EQ(a.map->leaves()[l].i, b.map->leaves()[l].i);
            EXPECT_EQ(a.map->leaves()[l].j, b.map->leaves()[l].j);
            EXPECT_EQ(a.map->leaves()[l].size, b.map->leaves()[l].size);
            EXPECT_EQ(a.map->leaves()[l].free, b.map->leaves()[l].free);
          }
        }
        for (const auto& [x, y] : {std::pair{&a.delay, &b.delay}, std::pair{&a.space_time, &b.space_time},
                                   std::pair{&a.chosen, &b.chosen}}) {
          EXPECT_EQ(x->found, y->found);
          EXPECT_EQ(x->method, y->method);
          EXPECT_EQ(x->reason, y->reason);
          EXPECT_EQ(x->makespan_s, y->makespan_s);
          EXPECT_EQ(x->t, y->t);
          EXPECT_EQ(x->tau1, y->tau1);
          EXPECT_EQ(x->tau2, y->tau2);
        }
      }
      const types::PlanReport& ra = one.plan.report;
      const types::PlanReport& rb = more.plan.report;
      EXPECT_EQ(ra.joint_path_length, rb.joint_path_length);
      EXPECT_EQ(ra.tip_path_length_m, rb.tip_path_length_m);
      EXPECT_EQ(ra.interior_stops, rb.interior_stops);
      EXPECT_EQ(ra.worst_tilt_deg, rb.worst_tilt_deg);
      EXPECT_EQ(ra.worst_yaw_deg, rb.worst_yaw_deg);
      EXPECT_EQ(ra.peak_jerk_fraction, rb.peak_jerk_fraction);
      EXPECT_EQ(ra.start_delays_s, rb.start_delays_s);
      const auto& qa = one.plan.report.statistics.distance_queries;
      const auto& qb = more.plan.report.statistics.distance_queries;
      ASSERT_EQ(qa.size(), qb.size());
      for (std::size_t q = 0; q < qa.size(); ++q) {
        EXPECT_EQ(qa[q].phase, qb[q].phase);
        EXPECT_EQ(qa[q].queries, qb[q].queries);
      }
    }
  }
}

// Plans made at once in one process (bench --threads, Python threads) are the plans made one at a
// time: OMPL's random numbers come from one process-wide seed generator, and every draw of a plan
// happens inside its own OmplSeedScope. Four path-modification plans (RRTConnect repairs and
// simplification) at a time, repeated: before the composite space's projection stopped drawing from
// that generator during setup, 14 of 800 such plans differed.
TEST(Threads, PlansMadeAtOnceAreThePlansMadeOneAtATime) {
  const scene::Scene s = load("sand_pool.yaml");
  types::PlanOptions options;
  options.strategy = types::Strategy::PathModification;
  options.time_limit_s = 120.0;  // no deadline may cut a run short
  options.threads = 1;
  const std::vector<std::string> problems = {"crossing", "head_on", "san_diego", "obtuse"};
  std::vector<types::PlanResult> alone;
  for (const std::string& problem : problems) {
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
      options.seed = seed;
      alone.push_back(plan(s, problem, options));
    }
  }
  for (int round = 0; round < 12; ++round) {
    for (std::size_t p = 0; p < problems.size(); ++p) {
      std::vector<types::PlanResult> together(4);
      parallelFor(4, 4, [&](int i, int) {
        types::PlanOptions o = options;
        o.seed = static_cast<std::uint32_t>(i + 1);
        together[static_cast<std::size_t>(i)] = plan(s, problems[p], o);
      });
      for (std::size_t i = 0; i < 4; ++i) {
        SCOPED_TRACE(problems[p] + " seed " + std::to_string(i + 1) + " round " + std::to_string(round));
        expectIdentical(alone[p * 4 + i], together[i]);
      }
    }
  }
}

// Several threads build the map from 256 smaller tasks than the 16 groups of one thread (each
// task seeded with its ancestors' evaluations): the leaves, the evaluation count and the work of
// the distinct evaluations (here 1 + the squared distance's first decimal, varying per point) are
// those of one thread, at several depths and with the interior test on and off.
TEST(Threads, CollisionMapIsTheSameForAnyWorkerCount) {
  const scene::Scene s = load("sand_pool.yaml");
  const scene::Problem& p = s.problem("crossing");
  auto build = [&](int threads, int max_depth, int interior_depth) {
    std::vector<std::unique_ptr<collision::CollisionWorld>> worlds;
    std::vector<long> work(static_cast<std::size_t>(threads), 0);
    for (int w = 0; w < threads; ++w) worlds.push_back(std::make_unique<collision::CollisionWorld>(s));
    time_adjustment::ClearanceFactory make = [&](int worker) -> time_adjustment::ClearanceFunction {
      collision::CollisionWorld* world = worlds[static_cast<std::size_t>(worker)].get();
      long* counter = &work[static_cast<std::size_t>(worker)];
      return [&, world, counter](double s1, double s2, double) {
        Eigen::VectorXd q = p.start;
        q.segment(0, 6) = p.start.segment(0, 6) + s1 * (p.goal.segment(0, 6) - p.start.segment(0, 6));
        q.segment(6, 6) = p.start.segment(6, 6) + s2 * (p.goal.segment(6, 6) - p.start.segment(6, 6));
        const double d = world->distance(q).robot_robot.distance;
        *counter += 1 + static_cast<long>(std::fmod(d * d * 10.0, 10.0));
        return d - s.safetyDistance();
      };
    };
    time_adjustment::CollisionMapRequest request;
    request.max_depth = max_depth;
    request.interior_depth = interior_depth;
    request.threads = threads;
    request.work = [&](int worker) { return work[static_cast<std::size_t>(worker)]; };
    return time_adjustment::CollisionMap::compute(make, time_adjustment::DisplacementBound::linear(6.0),
                                                  time_adjustment::DisplacementBound::linear(6.0), request);
  };
  for (const auto& [depth, interior] : {std::pair{6, 4}, std::pair{7, 3}, std::pair{5, 6}, std::pair{3, 2}}) {
    SCOPED_TRACE("max_depth " + std::to_string(depth) + " interior_depth " + std::to_string(interior));
    const time_adjustment::CollisionMap one = build(1, depth, interior);
    EXPECT_FALSE(one.empty());
    EXPECT_GT(one.work(), one.evaluations());
    for (int threads : {2, 3}) {
      const time_adjustment::CollisionMap more = build(threads, depth, interior);
      EXPECT_EQ(one.evaluations(), more.evaluations());
      EXPECT_EQ(one.work(), more.work());
      ASSERT_EQ(one.leaves().size(), more.leaves().size());
      for (std::size_t k = 0; k < one.leaves().size(); ++k) {
        EXPECT_EQ(one.leaves()[k].i, more.leaves()[k].i);
        EXPECT_EQ(one.leaves()[k].j, more.leaves()[k].j);
        EXPECT_EQ(one.leaves()[k].size, more.leaves()[k].size);
        EXPECT_EQ(one.leaves()[k].free, more.leaves()[k].free);
      }
    }
  }
}

TEST(Threads, ParallelForRunsEachTaskOnceAndRethrowsTheFirstFailure) {
  for (int threads : {1, 2, 7}) {
    std::vector<std::atomic<int>> hits(100);
    parallelFor(100, threads, [&](int i, int worker) {
      EXPECT_GE(worker, 0);
      EXPECT_LT(worker, threads);
      ++hits[static_cast<std::size_t>(i)];
    });
    for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  }
  // The lowest failing task's error, for any thread count and timing (tasks above a failure
  // may be skipped, tasks below it never are).
  for (int threads : {1, 2, 7}) {
    for (int round = 0; round < 50; ++round) {
      try {
        parallelFor(40, threads, [](int i, int) {
          if (i >= 3) throw Error("task " + std::to_string(i));
        });
        ADD_FAILURE() << "no exception";
      } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "task 3") << threads << " threads";
      }
    }
  }
  EXPECT_EQ(resolveThreads(3), 3);
  EXPECT_GE(resolveThreads(0), 1);
  EXPECT_THROW(resolveThreads(-1), Error);
  types::PlanOptions bad;
  bad.threads = -2;
  EXPECT_THROW(plan(load("sand_pool.yaml"), "crossing", bad), Error);
}

}  // namespace
}  // namespace multiarm::planning
