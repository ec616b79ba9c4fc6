#include "multiarm/planning/time_adjustment/time_adjustment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>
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

constexpr int kBoundSamples = 256;  // samples of a displacement bound along a path
constexpr int kRefineCells = 8;
constexpr int kAllOrdersUpTo = 4;  // default priority: every order up to this many robots     // delay refinement
                                   // searches this many map cells below the map's delay

// A(s), s = t / T: displacement bound of the robots in @p group following @p trajs over [0, T].
// Between samples δ apart a joint moves at most |Δq| + â δ² (â its peak acceleration).
DisplacementBound groupBound(const scene::Scene& scene, const std::vector<int>& group,
                             const tr::RobotTrajectories& trajs, double T) {
  std::vector<double> A(kBoundSamples + 1, 0.0);
  const double dt = T / kBoundSamples;
  for (int r : group) {
    const scene::Robot& robot = scene.robots()[r];
    const tr::JointTrajectory& traj = trajs[r];
    const Eigen::VectorXd pad = traj.peakAccelerations() * dt * dt;
    Eigen::VectorXd prev(robot.dof()), cur(robot.dof());
    for (int j = 0; j < robot.dof(); ++j) prev[j] = traj.joint(j).position(0.0);
    double acc = 0.0;
    for (int k = 1; k <= kBoundSamples; ++k) {
      for (int j = 0; j < robot.dof(); ++j) cur[j] = traj.joint(j).position(k * dt);
      acc += certification::robotMotionBoundForDelta(robot, (cur - prev).cwiseAbs() + pad);
      A[k] += acc;
      prev = cur;
    }
  }
  return DisplacementBound::fromSamples(std::move(A));
}

double endTime(const std::vector<int>& group, const tr::RobotTrajectories& trajs) {
  double T = 0.0;
  for (int r : group) T = std::max(T, trajs[r].endTime());
  return T;
}

// The trajectory of a robot whose nominal trajectory runs on the timing polyline (t, tau).
tr::JointTrajectory retimed(const tr::JointTrajectory& nominal, const std::vector<double>& t,
                            const std::vector<double>& tau, double window) {
  const tr::PiecewisePolynomial timing = smoothTiming(t, tau, window);
  std::vector<tr::PiecewisePolynomial> joints;
  joints.reserve(nominal.dof());
  for (int j = 0; j < nominal.dof(); ++j) joints.push_back(composeTiming(nominal.joint(j), timing));
  return tr::JointTrajectory(std::move(joints));
}

// First time any joint leaves its start value [s].
double firstMotionTime(const tr::JointTrajectory& traj) {
  for (int s = 0; s < traj.segmentCount(); ++s)
    for (int j = 0; j < traj.dof(); ++j) {
      const Eigen::VectorXd& c = traj.joint(j).coefficients(s);
      if (c.size() > 1 && c.tail(c.size() - 1).cwiseAbs().maxCoeff() > 1e-12) return traj.joint(j).segmentStart(s);
    }
  return traj.endTime();
}

struct Candidate {
  Schedule schedule;
  tr::RobotTrajectories trajs;  // all robots, scene order
  double makespan = 0.0;
  double scale = 1.0;
};

tr::TimeScalingRequest limitsOf(const scene::Robot& robot) {
  tr::TimeScalingRequest req;
  req.max_velocity = robot.velocity;
  req.max_acceleration = robot.acceleration;
  return req;
}

// Uniform slow-down of the scheduled robots when the retiming broke an acceleration limit.
void scaleToLimits(const scene::Scene& scene, const std::vector<int>& scheduled, Candidate& c) {
  double k = 1.0;
  for (int r : scheduled) k = std::max(k, tr::requiredUniformFactor(c.trajs[r], limitsOf(scene.robots()[r])));
  if (k > 1.0 + 1e-12) {
    k *= 1.0 + 1e-9;  // land strictly inside the limits
    for (int r : scheduled) c.trajs[r] = c.trajs[r].timeScaled(k);
    c.scale = k;
  }
  c.makespan = endTime(scheduled, c.trajs);
}

std::string robotList(const scene::Scene& scene, const std::vector<int>& robots) {
  std::string s;
  for (int r : robots) s += (s.empty() ? "" : ", ") + scene.robots()[r].name;
  return s;
}

// One full prioritized pass with a given order. Returns the candidates of the last step
// sorted by makespan (the earlier steps keep their shortest candidate), or a reason.
struct Pass {
  // Done: finals holds the candidates. Impossible: a step's map admits no schedule for this order
  // (reason). GaveUp: the deadline passed, the pass proves nothing (reason says where).
  types::Outcome outcome = types::Outcome::Impossible;
  std::string reason;
  std::vector<CoordinationStep> steps;
  std::vector<Candidate> finals;  // candidates for the whole set, best first
  long queries = 0;               // collision maps
  long refine_queries = 0;        // delay refinement
};

// What a pass shares: the workers' collision worlds (worker 0 is the plan's own) and which robot
// pairs can interact at all (swept_bounds.hpp); `interacts` empty: every pair may.
struct PassResources {
  std::vector<collision::CollisionWorld*> worlds;
  std::vector<std::vector<bool>> interacts;
  bool mayInteract(int a, int b) const { return interacts.empty() || interacts[a][b]; }
};

Pass runOrder(const scene::Scene& scene, const PassResources& resources, const std::vector<int>& order,
              const tr::RobotTrajectories& nominal, const std::vector<DisplacementBound>& nominal_bounds,
              const types::PlanOptions& options, const types::Deadline& deadline, types::PhaseClock& clock,
              types::PlanReport& report) {
  Pass pass;
  // Each phase of a step starts only within the time limit.
  auto timedOut = [&](const std::string& phase) {
    if (!deadline.passed()) return false;
    pass.outcome = types::Outcome::GaveUp;
    pass.reason = types::timeLimitReason(deadline, phase);
    return true;
  };
  const types::TimeAdjustmentOptions& ta = options.time_adjustment;
  const int n = scene.robotCount();
  Eigen::VectorXd q_base = Eigen::VectorXd::Zero(scene.totalDof());
  for (int r = 0; r < n; ++r)
    q_base.segment(scene.robots()[r].offset, scene.robots()[r].dof()) = nominal[r].evaluate(0.0).positions;

  tr::RobotTrajectories current = nominal;
  std::vector<int> scheduled{order[0]};
  for (std::size_t k = 1; k < order.size(); ++k) {
    const int robot = order[k];
    const bool pair = k == 1;
    CoordinationStep step;
    step.robot = robot;
    step.fixed = scheduled;

    // ---- pruning: only the scheduled robots whose swept volumes come near this robot's can
    // meet it, whatever the timings; with none there is nothing to coordinate (no map).
    std::vector<int> partners;
    for (int g : scheduled)
      if (resources.mayInteract(g, robot)) partners.push_back(g);
    std::vector<int> now_scheduled = scheduled;
    now_scheduled.push_back(robot);
    if (partners.empty()) {
      step.chosen.found = true;
      step.chosen.method = "free";
      step.chosen.reason = "no scheduled robot's swept volume comes within the safety distance";
      pass.steps.push_back(std::move(step));
      scheduled = now_scheduled;
      if (k + 1 == order.size()) {
        Candidate c;
        c.trajs = current;
        c.makespan = endTime(now_scheduled, c.trajs);
        pass.finals.push_back(std::move(c));
      }
      continue;
    }
    step.fixed = partners;
    const double T1 = endTime(partners, current), T2 = nominal[robot].endTime();
    step.axis1 = {T1, pair};
    step.axis2 = {T2, true};

    // ---- collision map: the partners along their (fixed or nominal) timing vs the robot's path
    const DisplacementBound b1 = pair ? nominal_bounds[order[0]] : groupBound(scene, partners, current, T1);
    const DisplacementBound& b2 = nominal_bounds[robot];
    const double safety = scene.safetyDistance();
    std::vector<long> worker_queries(resources.worlds.size(), 0);
    auto clearanceFor = [&](int worker) -> ClearanceFunction {
      collision::CollisionWorld* world = resources.worlds[static_cast<std::size_t>(worker)];
      long* queries = &worker_queries[static_cast<std::size_t>(worker)];
      return [&, world, queries, q = Eigen::VectorXd(q_base)](double s1, double s2, double needed) mutable {
        for (int g : partners) {
          const scene::Robot& rb = scene.robots()[g];
          for (int j = 0; j < rb.dof(); ++j) q[rb.offset + j] = current[g].joint(j).position(s1 * T1);
        }
        const scene::Robot& rr = scene.robots()[robot];
        for (int j = 0; j < rr.dof(); ++j) q[rr.offset + j] = nominal[robot].joint(j).position(s2 * T2);
        // The map is exactly "robot against each partner": one query per pair (robot masks), so
        // neither the fixed robots' clearance to each other (proved in earlier steps) nor robots
        // not yet scheduled (their own maps cover them) constrain it.
        collision::DistanceRequest req;
        req.self = false;
        req.obstacles = false;
        req.cap = safety + std::max(needed, 0.0);
        double d = std::numeric_limits<double>::infinity();
        for (int g : partners) {
          req.robots = (std::uint64_t{1} << robot) | (std::uint64_t{1} << g);
          ++*queries;
          d = std::min(d, world->distance(q, req).robot_robot.distance);
          if (d - safety <= 0.0) break;
        }
        return d - safety;
      };
    };
    auto takeQueries = [&]() {
      long sum = 0;
      for (long& n : worker_queries) sum += n, n = 0;
      return sum;
    };
    CollisionMapRequest mreq;
    mreq.max_depth = ta.map_depth;
    mreq.deadline = deadline;
    mreq.threads = static_cast<int>(resources.worlds.size());
    if (timedOut("the collision map of " + scene.robots()[robot].name)) return pass;
    step.map.emplace(CollisionMap::compute(clearanceFor, b1, b2, mreq));
    pass.queries += takeQueries();
    clock.lap(report, "collision_map");
    if (step.map->timed_out()) {
      timedOut("the collision map of " + scene.robots()[robot].name);
      return pass;
    }
    const ClearanceFunction clearance = clearanceFor(0);  // the sequential steps' evaluations

    // ---- schedules
    const bool want_delay = ta.schedule != types::ScheduleMethod::SpaceTime;
    const bool want_st = ta.schedule != types::ScheduleMethod::MinimumDelay;
    if (want_delay) {
      step.delay = minimumDelaySchedule(*step.map, step.axis1, step.axis2);
      if (ta.delay_refinement_steps > 0)
        step.delay = refineDelay(step.delay, step.axis1, step.axis2, step.map->resolution(), clearance, b1, b2,
                                 ta.delay_refinement_steps, kRefineCells);
      pass.refine_queries += takeQueries();
    }
    // Smoothing window: long enough to stop from the nominal speed at the acceleration limit.
    SpaceTimeRequest sreq;
    double window = 0.0;
    if (want_st) {
      const double h = std::min(T1, T2) / step.map->resolution();
      if (ta.smoothing_cells > 0) {
        sreq.margin_cells = ta.smoothing_cells;
      } else {
        double stop = 0.0;
        std::vector<int> movers{robot};
        if (pair) movers.push_back(order[0]);
        for (int r : movers) {
          const Eigen::VectorXd pv = nominal[r].peakVelocities();
          for (int j = 0; j < pv.size(); ++j) stop = std::max(stop, pv[j] / scene.robots()[r].acceleration[j]);
        }
        sreq.margin_cells = std::clamp(static_cast<int>(std::ceil(2.0 * stop / h)), 1, 64);
      }
      window = sreq.margin_cells * h;
      step.space_time = spaceTimeSchedule(*step.map, step.axis1, step.axis2, sreq);
    }
    clock.lap(report, "schedule");
    if (timedOut("the schedules of " + scene.robots()[robot].name)) return pass;

    // ---- candidates: retime, smooth, scale
    std::vector<Candidate> cands;
    for (const Schedule* s : {&step.delay, &step.space_time}) {
      if (!s->found) continue;
      // Smoothing and scaling only lengthen a schedule: skip one that cannot beat a candidate.
      if (!cands.empty() && s->makespan_s >= cands.front().makespan) continue;
      Candidate c;
      c.schedule = *s;
      c.trajs = current;
      const double w = s == &step.space_time ? window : 0.0;
      c.trajs[robot] = retimed(nominal[robot], s->t, s->tau2, w);
      if (pair) c.trajs[order[0]] = retimed(nominal[order[0]], s->t, s->tau1, w);
      scaleToLimits(scene, now_scheduled, c);
      cands.push_back(std::move(c));
    }
    clock.lap(report, "smoothing");
    if (timedOut("the smoothing of " + scene.robots()[robot].name + "'s schedule")) return pass;
    if (cands.empty()) {
      pass.reason = step.delay.found || !want_delay ? step.space_time.reason : step.delay.reason;
      if (pass.reason.empty()) pass.reason = step.delay.reason;
      pass.reason = "no schedule of " + scene.robots()[robot].name + " against " + robotList(scene, scheduled) + ": " +
                    pass.reason;
      pass.steps.push_back(std::move(step));
      return pass;
    }
    std::stable_sort(cands.begin(), cands.end(),
                     [](const Candidate& a, const Candidate& b) { return a.makespan < b.makespan; });
    step.chosen = cands.front().schedule;
    pass.steps.push_back(std::move(step));
    scheduled = now_scheduled;
    if (k + 1 == order.size()) {
      pass.finals = std::move(cands);
    } else {
      current = cands.front().trajs;
    }
  }
  if (order.size() == 1) {
    Candidate c;
    c.trajs = nominal;
    c.makespan = nominal[order[0]].endTime();
    pass.finals.push_back(std::move(c));
  }
  pass.outcome = types::Outcome::Done;
  return pass;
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
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      if (!resources.mayInteract(a, b) || deadline.passed()) continue;
      const Pass pair = runOrder(scene, resources, {a, b}, nominal, bounds, quick, deadline, clock, report);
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
  for (const std::vector<int>& order : orders) {
    if (stopped || stopNow() || (first_wins && any)) break;
    Pass pass = runOrder(scene, resources, order, out.nominal, bounds, options, deadline, clock, plan.report);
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
      if (options.certification.enabled) {
        cert = certification::certifyTrajectories(world, c.trajs, certification);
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
    types::fillTrajectoryMetrics(scene, plan.trajectories, plan.report, std::max(1e-3, best.makespan / 400.0));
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
