// Time adjustment on the sand pool's `crossing`: the whole strategy end to end (paths, map,
// schedule, smoothing, certification; each phase's mean wall time as a counter, `collision_map_us`
// the map alone), and the baseline it replaces: a brute-force 100 × 100 grid of robot–robot
// distance queries over the same (s1, s2) square, through CollisionWorld::distance (the world's
// own exact box routines since they replaced FCL's GJK; the same world the map queries), and the
// issue's anchor, the same grid written by hand with plain FCL (BM_BruteForceGrid100Fcl: FCL
// objects posed by forwardKinematics, fcl::distance on every robot-robot pair whose AABBs come
// nearer than the safety distance; the blocked-cell counts of the two grids must agree). Also the
// portal cell's `transfer`, where the loader's fixed path is a single-arm OMPL detour around
// the press (fixed_paths.hpp) before the coordination.
//
//   ./build/time_adjustment_benchmark --benchmark_min_time=2
#include <benchmark/benchmark.h>
#include <fcl/narrowphase/distance.h>

#include <ompl/util/Console.h>

#include <algorithm>
#include <map>
#include <string>

#include "fcl_scene.hpp"
#include "multiarm/collision/collision_world.hpp"
#include "multiarm/planning/fixed_paths/fixed_paths.hpp"
#include "multiarm/planning/repair/conflict_window.hpp"
#include "multiarm/planning/time_adjustment/time_adjustment.hpp"
#include "multiarm/scene/scene.hpp"

namespace mp = multiarm::planning;
namespace ms = multiarm::scene;

namespace {

const ms::Scene& sandPool() {
  static const ms::Scene scene = ms::Scene::fromFile(std::string(MULTIARM_SOURCE_DIR) + "/environments/sand_pool.yaml");
  return scene;
}

const ms::Scene& portalCell() {
  static const ms::Scene scene = [] {
    ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);  // the detour's RRTConnect would log every run
    return ms::Scene::fromFile(std::string(MULTIARM_SOURCE_DIR) + "/environments/portal_cell.yaml");
  }();
  return scene;
}

void runStrategy(benchmark::State& state, mp::types::ScheduleMethod method, int refinement,
                 const ms::Scene& scene = sandPool(), const char* problem_name = "crossing", int threads = 0) {
  const ms::Problem& problem = scene.problem(problem_name);
  mp::types::PlanOptions options;
  options.threads = threads;  // 0: every core (the default)
  options.strategy = mp::types::Strategy::TimeAdjustment;
  options.time_adjustment.schedule = method;
  options.time_adjustment.delay_refinement_steps = refinement;
  mp::time_adjustment::TimeAdjustmentResult r;
  // Phase times (wall clock) summed over the iterations: their means are the counters, so a
  // phase's share (the map's against the brute-force grid) is not one run's noise.
  std::map<std::string, double> phase_sum;
  for (auto _ : state) {
    r = mp::time_adjustment::timeAdjust(scene, problem, options);
    benchmark::DoNotOptimize(r.plan.trajectories.data());
    for (const mp::types::PhaseTime& p : r.plan.report.phases) phase_sum[p.phase] += p.seconds;
  }
  if (!r.plan.solved()) state.SkipWithError(("not solved: " + r.plan.reason).c_str());
  state.SetLabel("makespan " + std::to_string(r.plan.report.makespan_s) + " s, " + r.plan.report.method);
  state.counters["queries"] = static_cast<double>(r.plan.report.collision_checks);
  state.counters["map_evaluations"] = static_cast<double>(r.steps.at(0).map->evaluations());
  state.counters["map_cells_per_axis"] = r.steps.at(0).map->resolution();
  state.counters["min_clearance_mm"] = 1e3 * r.plan.report.min_clearance_m;
  const double runs = static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
  for (const auto& [phase, seconds] : phase_sum) state.counters[phase + "_us"] = 1e6 * seconds / runs;
}

// Default options: minimum delay (refined) and space-time, the shorter kept, certified; every core.
void BM_TimeAdjustment_Crossing(benchmark::State& state) { runStrategy(state, mp::types::ScheduleMethod::Best, 6); }
// The same on one thread (PlanOptions::threads = 1).
void BM_TimeAdjustment_Crossing_OneThread(benchmark::State& state) {
  runStrategy(state, mp::types::ScheduleMethod::Best, 6, sandPool(), "crossing", 1);
}
// Minimum delay only, at the map's resolution (no refinement).
void BM_TimeAdjustment_Crossing_DelayUnrefined(benchmark::State& state) {
  runStrategy(state, mp::types::ScheduleMethod::MinimumDelay, 0);
}
void BM_TimeAdjustment_Crossing_Delay(benchmark::State& state) {
  runStrategy(state, mp::types::ScheduleMethod::MinimumDelay, 6);
}
void BM_TimeAdjustment_Crossing_SpaceTime(benchmark::State& state) {
  runStrategy(state, mp::types::ScheduleMethod::SpaceTime, 0);
}
// The portal cell: a static detour for the loader (RRTConnect, certified), then the coordination.
void BM_TimeAdjustment_PortalCell(benchmark::State& state) {
  runStrategy(state, mp::types::ScheduleMethod::Best, 6, portalCell(), "transfer");
}

void runFixedPaths(benchmark::State& state, const ms::Scene& scene, const char* problem_name) {
  const ms::Problem& problem = scene.problem(problem_name);
  mp::fixed_paths::FixedPathsResult r;
  for (auto _ : state) {
    r = mp::fixed_paths::fixedPaths(scene, problem, {});
    benchmark::DoNotOptimize(r.paths.data());
  }
  if (!r.ok()) state.SkipWithError(("no fixed paths: " + r.reason).c_str());
  state.counters["queries"] = static_cast<double>(r.distance_queries);
  int planner_calls = 0;
  for (const mp::fixed_paths::FixedPath& p : r.paths) planner_calls += p.planner_calls;
  state.counters["planner_calls"] = planner_calls;
}
// The fixed paths alone: certification of both profiled paths against the static scene, the
// loader's detour (repair, smoothing, certification).
void BM_FixedPaths_PortalCell(benchmark::State& state) { runFixedPaths(state, portalCell(), "transfer"); }
// The same on the sand pool's crossing, where both profiled paths are free (only their check).
void BM_FixedPaths_Crossing(benchmark::State& state) { runFixedPaths(state, sandPool(), "crossing"); }

// The certified adaptive map alone vs a brute-force grid of distance queries.
struct Fixture {
  const ms::Scene& scene = sandPool();
  std::vector<multiarm::trajectory::JointTrajectory> nominal;
  multiarm::collision::CollisionWorld world{scene};
  Eigen::VectorXd q;
  Fixture() {
    mp::types::PlanOptions o;
    nominal = mp::time_adjustment::timeAdjust(scene, scene.problem("crossing"), o).nominal;
    q = Eigen::VectorXd::Zero(scene.totalDof());
  }
  /// q at path parameters (s1, s2) of the two nominal trajectories.
  void setCell(double s1, double s2) {
    for (int r = 0; r < 2; ++r) {
      const double t = (r == 0 ? s1 : s2) * nominal[r].endTime();
      for (int j = 0; j < scene.robots()[r].dof(); ++j)
        q[scene.robots()[r].offset + j] = nominal[r].joint(j).position(t);
    }
  }
  double clearance(double s1, double s2, double needed) {
    setCell(s1, s2);
    multiarm::collision::DistanceRequest req;
    req.self = false;
    req.obstacles = false;
    req.cap = scene.safetyDistance() + needed;
    return world.distance(q, req).robot_robot.distance - scene.safetyDistance();
  }
};

void BM_BruteForceGrid100(benchmark::State& state) {
  Fixture f;
  long blocked = 0;
  for (auto _ : state) {
    blocked = 0;
    for (int j = 0; j < 100; ++j)
      for (int i = 0; i < 100; ++i) blocked += f.clearance((i + 0.5) / 100, (j + 0.5) / 100, 0.0) <= 0.0;
    benchmark::DoNotOptimize(blocked);
  }
  state.counters["queries"] = 10000;
  state.counters["blocked_cells"] = static_cast<double>(blocked);
}

// The same grid as a user of plain FCL writes it: each cell posed through FclScene, then the
// robot-robot pairs (AABB gap at most the safety distance) through fcl::distance until one is
// nearer than the safety distance.
void BM_BruteForceGrid100Fcl(benchmark::State& state) {
  Fixture f;
  multiarm::benchmarks::FclScene fcl_scene(f.scene);
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < fcl_scene.size(); ++i)
    for (int j = i + 1; j < fcl_scene.size(); ++j)
      if (fcl_scene.checked(i, j, true)) pairs.emplace_back(i, j);
  const double safety = f.scene.safetyDistance();
  long blocked = 0;
  for (auto _ : state) {
    blocked = 0;
    for (int j = 0; j < 100; ++j) {
      for (int i = 0; i < 100; ++i) {
        f.setCell((i + 0.5) / 100, (j + 0.5) / 100);
        fcl_scene.pose(f.q);
        bool near = false;
        for (const auto& [a, b] : pairs) {
          const fcl::CollisionObjectd* oa = fcl_scene.object(a);
          const fcl::CollisionObjectd* ob = fcl_scene.object(b);
          if (oa->getAABB().distance(ob->getAABB()) > safety) continue;  // farther than the safety distance
          fcl::DistanceRequestd request;
          fcl::DistanceResultd result;
          if (fcl::distance(oa, ob, request, result) <= safety) {
            near = true;
            break;
          }
        }
        blocked += near;
      }
    }
    benchmark::DoNotOptimize(blocked);
  }
  state.counters["queries"] = 10000;
  state.counters["blocked_cells"] = static_cast<double>(blocked);
}

}  // namespace

// Every core: wall time (the CPU column would count the calling thread only).
BENCHMARK(BM_TimeAdjustment_Crossing)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_TimeAdjustment_Crossing_OneThread)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TimeAdjustment_Crossing_Delay)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TimeAdjustment_Crossing_DelayUnrefined)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TimeAdjustment_Crossing_SpaceTime)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BruteForceGrid100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BruteForceGrid100Fcl)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TimeAdjustment_PortalCell)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FixedPaths_PortalCell)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FixedPaths_Crossing)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
