#include "multiarm/planning/time_adjustment/time_adjustment.hpp"

#include "coordination_pass.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/collision/synchronous_motion.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/core/parallel.hpp"
#include "multiarm/planning/certification/certification.hpp"
#include "multiarm/planning/certification/motion_bound.hpp"
#include "multiarm/planning/certification/swept_bounds.hpp"
#include "multiarm/planning/fixed_paths/fixed_paths.hpp"
#include "multiarm/planning/fixed_paths/plan_context.hpp"
#include "multiarm/planning/repair/conflict_window.hpp"
#include "multiarm/planning/types/outcome.hpp"
#include "multiarm/trajectory/time_scaling.hpp"

namespace multiarm::planning::time_adjustment {

namespace tr = multiarm::trajectory;

namespace {

constexpr int kAllOrdersUpTo = 4;  // default priority: every order up to this many robots

// First time any joint leaves its start value [s].
double firstMotionTime(const tr::JointTrajectory& traj) {
  for (int s = 0; s < traj.segmentCount(); ++s)
    for (int j = 0; j < traj.dof(); ++j) {
      const Eigen::VectorXd& c = traj.joint(j).coefficients(s);
      if (c.size() > 1 && c.tail(c.size() - 1).cwiseAbs().maxCoeff() > 1e-12) return traj.joint(j).segmentStart(s);
    }
  return traj.endTime();
}

std::vector<std::vector<int>> ordersToTry(const scene::Scene& scene, const types::PlanOptions& options) {
  const int n = scene.robotCount();
  if (!options.priority.empty()) {
    return {options.priority};
  }
  std::vector<int> id(n);
  std::iota(id.begin(), id.end(), 0);
  std::vector<std::vector<int>> orders;
  if (n <= kAllOrdersUpTo) {
    // Every order (the first two form the pair, so orders differing only there are the same).
    do {
      if (n < 2 || id[0] < id[1]) orders.push_back(id);
    } while (std::next_permutation(id.begin(), id.end()));
  } else {
    orders.push_back(id);
    orders.emplace_back(id.rbegin(), id.rend());
  }
  return orders;
}

// The passes of @p orders side by side when there are several worlds: one pass per thread, on that
// thread's world (its maps then on one thread; a pass's result does not depend on the threads its
// maps are built on, and passes share nothing but read-only inputs). Each runs on its own clock;
// their phase times, scaled to the wall time the loop took, go to @p report. With one world, one
// after the other on @p clock. A pass whose turn comes after the deadline is not run (ran[k] 0).
std::vector<Pass> runOrders(const scene::Scene& scene, const PassResources& resources,
                            const std::vector<std::vector<int>>& orders, const tr::RobotTrajectories& nominal,
                            const std::vector<DisplacementBound>& bounds, const types::PlanOptions& options,
                            const types::Deadline& deadline, types::PhaseClock& clock, types::PlanReport& report,
                            std::vector<char>& ran) {
  const std::size_t count = orders.size();
  std::vector<Pass> passes(count);
  ran.assign(count, 0);
  if (resources.worlds.size() <= 1 || count <= 1) {
    for (std::size_t k = 0; k < count; ++k) {
      if (deadline.passed()) break;
      passes[k] = runOrder(scene, resources, orders[k], nominal, bounds, options, deadline, clock, report);
      ran[k] = 1;
    }
    return passes;
  }
  std::vector<types::PlanReport> parts(count);
  parallelFor(static_cast<int>(count), static_cast<int>(resources.worlds.size()), [&](int k, int worker) {
    if (deadline.passed()) return;
    PassResources own{{resources.worlds[static_cast<std::size_t>(worker)]}, resources.interacts};
    types::PhaseClock pass_clock;
    const std::size_t i = static_cast<std::size_t>(k);
    passes[i] = runOrder(scene, own, orders[i], nominal, bounds, options, deadline, pass_clock, parts[i]);
    ran[i] = 1;
  });
  std::vector<types::PhaseTime> phases;
  for (const types::PlanReport& part : parts) types::addPhases(part.phases, phases);
  clock.lapShared(report, phases);
  return passes;
}

// Leaders first, for more robots than every order is tried for: for each pair that can interact,
// its map on the nominal paths (minimum delay at the map's resolution) says which of the two must
// wait for the other; the order is a topological order of "waits for" (the lowest index first
// among the robots nobody left must precede; a cycle is broken at its lowest index). It puts the
// slow gantry ahead before the fast one behind it in each direction of travel, which neither the
// scene order nor its reverse does when a row splits both ways.
std::vector<int> leadersFirst(const scene::Scene& scene, const PassResources& resources,
                              const tr::RobotTrajectories& nominal, const std::vector<DisplacementBound>& bounds,
                              const types::PlanOptions& options, const types::Deadline& deadline,
                              types::PhaseClock& clock, types::PlanReport& report, long& queries) {
  const int n = scene.robotCount();
  types::PlanOptions quick = options;
  quick.time_adjustment.schedule = types::ScheduleMethod::MinimumDelay;
  quick.time_adjustment.delay_refinement_steps = 0;
  std::vector<std::vector<int>> after(n);  // after[a]: robots that must come after a
  std::vector<int> before(n, 0);           // robots that must come first
  std::vector<std::vector<int>> pairs;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (resources.mayInteract(a, b)) pairs.push_back({a, b});
  std::vector<char> ran;
  const std::vector<Pass> maps =
      runOrders(scene, resources, pairs, nominal, bounds, quick, deadline, clock, report, ran);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!ran[k]) continue;
    const int a = pairs[k][0], b = pairs[k][1];
    const Pass& pair = maps[k];
    queries += pair.queries;
    if (pair.steps.empty() || !pair.steps.front().delay.found) continue;
    const int delayed = pair.steps.front().delay.delayed_axis;  // 0: a waits, 1: b waits
    if (delayed < 0 || !(pair.steps.front().delay.delay_s > 0.0)) continue;
    const int first = delayed == 0 ? b : a, second = delayed == 0 ? a : b;
    after[first].push_back(second);
    ++before[second];
  }
  std::vector<int> order;
  std::vector<bool> placed(n, false);
  while (static_cast<int>(order.size()) < n) {
    int next = -1;
    for (int r = 0; r < n && next < 0; ++r)
      if (!placed[r] && before[r] == 0) next = r;
    for (int r = 0; r < n && next < 0; ++r)
      if (!placed[r]) next = r;  // a cycle: break it at its lowest index
    placed[next] = true;
    order.push_back(next);
    for (int r : after[next]) --before[r];
  }
  return order;
}

}  // namespace

namespace {
thread_local long runs_on_this_thread = 0;
}  // namespace

long timeAdjustmentRuns() { return runs_on_this_thread; }

TimeAdjustmentResult timeAdjust(fixed_paths::PlanContext& context) {
  ++runs_on_this_thread;
  const scene::Scene& scene = context.scene();
  const scene::Problem& problem = context.problem();
  const types::PlanOptions& options = context.options();
  types::PhaseClock& clock = context.clock();
  types::PlanStatistics& stats = context.statistics();
  ++stats.time_adjustment_runs;
  TimeAdjustmentResult out;
  types::PlanResult& plan = out.plan;
  std::vector<std::vector<int>> orders = ordersToTry(scene, options);

  // ---- fixed paths: the nominal trajectories (profiled; a single-arm detour where a profiled
  // path hits the static scene, fixed_paths.hpp), built once per plan() call
  const fixed_paths::FixedPathsResult& fixed = context.fixedPaths();
  if (!fixed.ok()) {
    plan = context.newResult(types::Strategy::TimeAdjustment);
    plan.status = types::planStatus(fixed.outcome);
    plan.reason = "fixed paths: " + fixed.reason;
    return out;
  }
  // ---- sec. 4.1 type of the unadjusted (synchronous) motion, classified once per call
  context.classification();
  plan = context.newResult(types::Strategy::TimeAdjustment);
  clock.skip();
  out.nominal = fixed.trajectories();
  out.fixed_kinds.clear();
  for (const fixed_paths::FixedPath& p : fixed.paths) out.fixed_kinds.push_back(p.kind);
  std::string path_note = fixed.note(options.profile);
  if (!path_note.empty()) path_note = "; " + path_note;
  for (int r = 0; r < scene.robotCount(); ++r)
    if (!(out.nominal[r].endTime() > 0.0))
      throw Error("problem " + problem.name + ": robot " + scene.robots()[r].name + " has a zero-length motion");
  std::vector<DisplacementBound> bounds;
  for (int r = 0; r < scene.robotCount(); ++r)
    bounds.push_back(groupBound(scene, {r}, out.nominal, out.nominal[r].endTime()));
  clock.lap(plan.report, "paths");
  collision::CollisionWorld& world = context.world();
  // Workers' worlds (copies share the geometry) and the pairs that can interact at all.
  const int threads = resolveThreads(options.threads);
  std::vector<std::unique_ptr<collision::CollisionWorld>> copies;
  PassResources resources;
  resources.worlds.push_back(&world);
  for (int w = 1; w < threads; ++w) {
    copies.push_back(std::make_unique<collision::CollisionWorld>(world));
    resources.worlds.push_back(copies.back().get());
  }
  {
    const std::vector<Eigen::AlignedBox3d> boxes = certification::sweptBoxes(world, out.nominal);
    const int n = scene.robotCount();
    resources.interacts.assign(n, std::vector<bool>(n, false));
    for (const auto& [a, b] : certification::interactingPairs(boxes, scene.safetyDistance()))
      resources.interacts[a][b] = resources.interacts[b][a] = true;
  }

  // ---- prioritized coordination over the orders to try
  std::string reason;
  // Impossible when the first failure was a pass that proved no schedule exists (a blocked map);
  // GaveUp when it was a candidate that did not certify.
  types::Outcome failure = types::Outcome::Impossible;
  bool any = false;
  Candidate best;
  // Stopped before every order was tried: nothing is proved, the run gave up.
  bool stopped = false;
  const types::Deadline& deadline = context.deadline();
  const types::CertificationSettings certification = context.certification();
  auto stopNow = [&]() {
    if (deadline.passed()) {
      stopped = true;
      failure = types::Outcome::GaveUp;
      reason = types::timeLimitReason(deadline, "time adjustment") + (reason.empty() ? "" : " after: " + reason);
      return true;
    }
    if (!context.stopRequested()) return false;
    stopped = true;
    failure = types::Outcome::GaveUp;
    reason = reason.empty() ? "stopped by the termination condition"
                            : "stopped by the termination condition after: " + reason;
    return true;
  };
  // More robots than every order is tried for: leaders first (from the pairs' maps) before the
  // scene order and its reverse, and the first order that certifies is the plan.
  const bool first_wins = options.priority.empty() && scene.robotCount() > kAllOrdersUpTo;
  if (first_wins) {
    long queries = 0;
    std::vector<int> leaders =
        leadersFirst(scene, resources, out.nominal, bounds, options, deadline, clock, plan.report, queries);
    stats.addQueries("priority_order", queries);
    orders.erase(std::remove(orders.begin(), orders.end(), leaders), orders.end());
    orders.insert(orders.begin(), std::move(leaders));
  }
  // Every order is tried (up to kAllOrdersUpTo robots): with several threads their passes run side
  // by side first, then are certified in order as below. Beyond, the first order that certifies
  // wins, so one pass at a time (its maps on every thread).
  std::vector<Pass> passes;
  std::vector<char> ran;
  if (!first_wins && threads > 1 && orders.size() > 1)
    passes = runOrders(scene, resources, orders, out.nominal, bounds, options, deadline, clock, plan.report, ran);
  // The metrics of a candidate that would become the plan are computed beside its certification
  // (kept if it certifies): the same call either way.
  std::optional<types::PlanReport> best_metrics;
  const auto metricsStep = [](double makespan) { return std::max(1e-3, makespan / 400.0); };
  for (std::size_t k = 0; k < orders.size(); ++k) {
    const std::vector<int>& order = orders[k];
    if (stopped || stopNow() || (first_wins && any)) break;
    Pass pass = k < ran.size() && ran[k]
                    ? std::move(passes[k])
                    : runOrder(scene, resources, order, out.nominal, bounds, options, deadline, clock, plan.report);
    stats.addQueries("collision_map", pass.queries);
    stats.addQueries("delay_refinement", pass.refine_queries);
    if (pass.outcome == types::Outcome::GaveUp) {
      // Nothing is proved: the run gave up (never no_solution on a map cut short).
      stopped = true;
      failure = types::Outcome::GaveUp;
      reason = pass.reason + (reason.empty() ? "" : " after: " + reason);
      if (!any) out.steps = std::move(pass.steps), out.order = order;
      break;
    }
    if (pass.outcome == types::Outcome::Impossible) {
      if (reason.empty()) reason = pass.reason;
      if (!any) out.steps = std::move(pass.steps), out.order = order;
      continue;
    }
    // Certify the candidates best first; keep the first that passes.
    for (Candidate& c : pass.finals) {
      if (stopNow()) break;
      certification::CertificationResult cert;
      std::optional<types::PlanReport> metrics;
      if (options.certification.enabled) {
        const bool side = threads > 1 && (!any || c.makespan < best.makespan);
        if (side) metrics.emplace();
        parallelFor(2, side ? 2 : 1, [&](int task, int) {
          if (task == 0) cert = certification::certifyTrajectories(world, c.trajs, certification);
          if (task == 1 && side) types::fillTrajectoryMetrics(scene, c.trajs, *metrics, metricsStep(c.makespan));
        });
        stats.addQueries("certification", cert.distance_queries);
      } else {
        cert.certified = true;
        cert.min_clearance_m = std::numeric_limits<double>::quiet_NaN();
      }
      clock.lap(plan.report, "certification");
      if (cert.timed_out) {
        stopped = true;
        failure = types::Outcome::GaveUp;
        reason = "certification: " + cert.violation + (reason.empty() ? "" : " after: " + reason);
        break;
      }
      if (!cert.certified) {
        if (reason.empty()) {
          reason = "certification failed: " + cert.violation;
          failure = types::Outcome::GaveUp;
        }
        continue;
      }
      if (!any || c.makespan < best.makespan) {
        any = true;
        best = c;
        best_metrics = std::move(metrics);
        plan.report.min_clearance_m = cert.min_clearance_m;
        plan.report.certified = options.certification.enabled;
        out.steps = pass.steps;
        out.order = order;
        if (!out.steps.empty()) out.steps.back().chosen = c.schedule;
      }
      break;
    }
  }

  if (any) {
    plan.status = types::PlanStatus::Solved;
    plan.trajectories = best.trajs;
    out.time_scale = best.scale;
    std::string method;
    for (const CoordinationStep& s : out.steps) method += (method.empty() ? "" : "+") + s.chosen.method;
    plan.report.method = (method.empty() ? "nominal" : method) + path_note;
    if (best_metrics) {
      types::copyTrajectoryMetrics(*best_metrics, plan.report);
    } else {
      types::fillTrajectoryMetrics(scene, plan.trajectories, plan.report, metricsStep(best.makespan));
    }
    for (const tr::JointTrajectory& t : plan.trajectories) plan.report.start_delays_s.push_back(firstMotionTime(t));
  } else {
    const bool proved = failure == types::Outcome::Impossible;
    plan.status = types::planStatus(failure);
    std::ostringstream why;
    if (proved && plan.collision_type != collision::CollisionType::None) {
      why << collision::toString(plan.collision_type) << " collision (thesis sec. 4.1)";
      if (!collision::timeAdjustable(plan.collision_type)) why << ", which timing alone cannot avoid";
      why << ": ";
    }
    why << reason;
    plan.reason = why.str() + path_note;
  }
  if (options.keep_collision_map) plan.coordination = std::make_shared<const std::vector<CoordinationStep>>(out.steps);
  return out;
}

TimeAdjustmentResult timeAdjust(const scene::Scene& scene, const scene::Problem& problem,
                                const types::PlanOptions& options) {
  fixed_paths::PlanContext context(scene, problem, options);
  TimeAdjustmentResult out = timeAdjust(context);
  context.finish(out.plan);
  return out;
}

std::optional<CoordinationStep> fixedPathCollisionMap(const scene::Scene& scene, const scene::Problem& problem,
                                                      const types::PlanOptions& options) {
  if (scene.robotCount() < 2) return std::nullopt;
  fixed_paths::PlanContext context(scene, problem, options);
  const fixed_paths::FixedPathsResult& fixed = context.fixedPaths();
  if (!fixed.ok()) throw Error("collision map of problem " + problem.name + ": fixed paths: " + fixed.reason);
  const tr::RobotTrajectories nominal = fixed.trajectories();
  std::vector<DisplacementBound> bounds;
  for (int r = 0; r < scene.robotCount(); ++r) bounds.push_back(groupBound(scene, {r}, nominal, nominal[r].endTime()));
  types::PlanReport report;
  // The map of an analysis (check, the collision-map output), not of a planning call: no deadline.
  PassResources resources;  // one thread, every pair: the map is drawn even when the paths never meet
  resources.worlds.push_back(&context.world());
  Pass pass = runOrder(scene, resources, {0, 1}, nominal, bounds, options, types::Deadline{}, context.clock(), report);
  if (pass.steps.empty() || !pass.steps.front().map) return std::nullopt;
  return std::move(pass.steps.front());
}

types::PlanResult planTimeAdjustment(const scene::Scene& scene, const scene::Problem& problem,
                                     const types::PlanOptions& options) {
  return timeAdjust(scene, problem, options).plan;
}

}  // namespace multiarm::planning::time_adjustment
