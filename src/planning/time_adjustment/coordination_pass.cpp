#include "coordination_pass.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/core/parallel.hpp"
#include "multiarm/planning/certification/motion_bound.hpp"
#include "multiarm/trajectory/time_scaling.hpp"

namespace multiarm::planning::time_adjustment {

namespace tr = multiarm::trajectory;

namespace {

constexpr int kBoundSamples = 256;  // samples of a displacement bound along a path
constexpr int kRefineCells = 8;     // delay refinement searches this many map cells below the map's delay

// The trajectory of a robot whose nominal trajectory runs on the timing polyline (t, tau).
tr::JointTrajectory retimed(const tr::JointTrajectory& nominal, const std::vector<double>& t,
                            const std::vector<double>& tau, double window) {
  const tr::PiecewisePolynomial timing = smoothTiming(t, tau, window);
  std::vector<tr::PiecewisePolynomial> joints;
  joints.reserve(nominal.dof());
  for (int j = 0; j < nominal.dof(); ++j) joints.push_back(composeTiming(nominal.joint(j), timing));
  return tr::JointTrajectory(std::move(joints));
}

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

}  // namespace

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
    std::vector<int> hint(static_cast<std::size_t>(robot.dof()), 0);  // samples in order: the segment moves forward
    for (int j = 0; j < robot.dof(); ++j) prev[j] = traj.joint(j).position(0.0, hint[static_cast<std::size_t>(j)]);
    double acc = 0.0;
    for (int k = 1; k <= kBoundSamples; ++k) {
      for (int j = 0; j < robot.dof(); ++j) cur[j] = traj.joint(j).position(k * dt, hint[static_cast<std::size_t>(j)]);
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
      // Each joint's last segment is the hint for the next query: neighbouring cells, mostly.
      return [&, world, queries, q = Eigen::VectorXd(q_base),
              hint = std::vector<int>(static_cast<std::size_t>(q_base.size()), 0)](double s1, double s2,
                                                                                   double needed) mutable {
        for (int g : partners) {
          const scene::Robot& rb = scene.robots()[g];
          for (int j = 0; j < rb.dof(); ++j)
            q[rb.offset + j] = current[g].joint(j).position(s1 * T1, hint[static_cast<std::size_t>(rb.offset + j)]);
        }
        const scene::Robot& rr = scene.robots()[robot];
        for (int j = 0; j < rr.dof(); ++j)
          q[rr.offset + j] = nominal[robot].joint(j).position(s2 * T2, hint[static_cast<std::size_t>(rr.offset + j)]);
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
    // The queries of one sequential build (a parallel one repeats a few), for any thread count.
    mreq.work = [&](int worker) { return worker_queries[static_cast<std::size_t>(worker)]; };
    if (timedOut("the collision map of " + scene.robots()[robot].name)) return pass;
    step.map.emplace(CollisionMap::compute(clearanceFor, b1, b2, mreq));
    takeQueries();
    pass.queries += step.map->work();
    clock.lap(report, "collision_map");
    if (step.map->timed_out()) {
      timedOut("the collision map of " + scene.robots()[robot].name);
      return pass;
    }
    const ClearanceFunction clearance = clearanceFor(0);  // the sequential steps' evaluations

    // ---- schedules
    const bool want_delay = ta.schedule != types::ScheduleMethod::SpaceTime;
    const bool want_st = ta.schedule != types::ScheduleMethod::MinimumDelay;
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
    }
    // The two searches are independent: with two threads the space-time search runs beside the
    // delay's refinement (which queries worker 0's world; the search queries none).
    const int searches = want_delay && want_st && resources.worlds.size() > 1 ? 2 : 1;
    parallelFor(2, searches, [&](int k, int) {
      if (k == 0 && want_delay) {
        step.delay = minimumDelaySchedule(*step.map, step.axis1, step.axis2);
        if (ta.delay_refinement_steps > 0)
          step.delay = refineDelay(step.delay, step.axis1, step.axis2, step.map->resolution(), clearance, b1, b2,
                                   ta.delay_refinement_steps, kRefineCells);
      }
      if (k == 1 && want_st) step.space_time = spaceTimeSchedule(*step.map, step.axis1, step.axis2, sreq);
    });
    if (want_delay) pass.refine_queries += takeQueries();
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

}  // namespace multiarm::planning::time_adjustment
