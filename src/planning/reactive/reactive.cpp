#include "multiarm/planning/reactive/reactive.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/planning/fixed_paths/profiled_paths.hpp"
#include "multiarm/planning/repair/conflict_window.hpp"
#include "multiarm/planning/types/tool_orientation.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::planning::reactive {
namespace {

namespace tr = multiarm::trajectory;

/// Share of the velocity / acceleration headroom the deviation may use (keeps round-off inside the limits).
constexpr double kHeadroomShare = 0.95;
/// Shortest final settling quintic [s].
constexpr double kMinSettleDuration = 0.5;
/// Settling durations tried: kMinSettleDuration · 1.5^k for k below this (up to 19 s).
constexpr int kSettleAttempts = 10;
/// A direction shorter than this is not a direction [m].
constexpr double kTinyDistance = 1e-9;

/// Coefficients of p on the interval [u0, u1] in powers of τ − u0 (p clamped outside its
/// range). The segment is the one holding the interval's middle, so a knot of p that is a
/// rounding error away from u0 cannot select its neighbour; the coefficients are that
/// segment's Taylor coefficients about u0, c_k = p_s^(k)(u0) / k! (well conditioned, unlike
/// re-expanding the stored coefficients over a long shift).
Eigen::VectorXd coefficientsOn(const tr::PiecewisePolynomial& p, double u0, double u1) {
  const double mid = 0.5 * (u0 + u1);
  if (mid >= p.endTime()) {
    Eigen::VectorXd c(1);
    c[0] = p.position(p.endTime());
    return c;
  }
  const int s = p.segmentIndex(mid);
  const Eigen::VectorXd& cs = p.coefficients(s);
  const double x = u0 - p.segmentStart(s);
  Eigen::VectorXd c(cs.size());
  double factorial = 1.0;
  for (Eigen::Index k = 0; k < cs.size(); ++k) {
    if (k > 0) factorial *= static_cast<double>(k);
    c[k] = tr::poly::evaluate(tr::poly::derivative(cs, static_cast<int>(k)), x) / factorial;
  }
  return c;
}

/// a + b on the union of their knots (both start at the same time).
tr::PiecewisePolynomial sum(const tr::PiecewisePolynomial& a, const tr::PiecewisePolynomial& b) {
  std::vector<double> knots;
  std::merge(a.knots().begin(), a.knots().end(), b.knots().begin(), b.knots().end(), std::back_inserter(knots));
  const double end = std::max(a.endTime(), b.endTime());
  std::vector<double> unique;
  for (double k : knots) {
    if (k > end) continue;
    if (unique.empty() || k - unique.back() > 1e-12) unique.push_back(k);
  }
  if (end - unique.back() > 1e-12) unique.push_back(end);
  std::vector<Eigen::VectorXd> coefficients;
  for (size_t i = 0; i + 1 < unique.size(); ++i) {
    const Eigen::VectorXd ca = coefficientsOn(a, unique[i], unique[i + 1]);
    const Eigen::VectorXd cb = coefficientsOn(b, unique[i], unique[i + 1]);
    Eigen::VectorXd c = Eigen::VectorXd::Zero(std::max(ca.size(), cb.size()));
    c.head(ca.size()) += ca;
    c.head(cb.size()) += cb;
    coefficients.push_back(std::move(c));
  }
  return tr::PiecewisePolynomial(std::move(unique), std::move(coefficients));
}

/// Exact max of |d^order p/dτ^order| over [t0, t1] (ends, interior knots and the roots of the next
/// derivative); p is at rest outside its range.
double peakOver(const tr::PiecewisePolynomial& p, int order, double t0, double t1) {
  t1 = std::min(t1, p.endTime());
  t0 = std::max(t0, p.startTime());
  double peak = 0.0;
  for (int s = p.segmentIndex(t0); t0 <= t1 && s < p.segmentCount() && p.segmentStart(s) <= t1; ++s) {
    const Eigen::VectorXd& c = p.coefficients(s);
    const double start = p.segmentStart(s);
    const double lo = std::max(t0, start) - start;
    const double hi = std::min(t1, start + p.segmentDuration(s)) - start;
    if (hi < lo) continue;
    peak = std::max(
        {peak, std::abs(tr::poly::derivativeAt(c, order, lo)), std::abs(tr::poly::derivativeAt(c, order, hi))});
    for (double x : tr::poly::realRootsIn(tr::poly::derivative(c, order + 1), lo, hi))
      peak = std::max(peak, std::abs(tr::poly::derivativeAt(c, order, x)));
  }
  return peak;
}

/// The quintic from (p, v, a) to rest at 0 in time D (ascending coefficients).
Eigen::VectorXd quinticToRest(double p, double v, double a, double D) {
  Eigen::VectorXd c(6);
  c << p, v, 0.5 * a, (-20.0 * p - 12.0 * v * D - 3.0 * a * D * D) / (2.0 * D * D * D),
      (30.0 * p + 16.0 * v * D + 3.0 * a * D * D) / (2.0 * D * D * D * D),
      (-12.0 * p - 6.0 * v * D - a * D * D) / (2.0 * D * D * D * D * D);
  return c;
}

/// A quintic settling of the deviation to rest: its duration and whether it keeps every joint
/// within kHeadroomShare of its velocity and acceleration limits (with the reference at rest).
struct Settle {
  double duration = 0.0;
  bool fits = false;
};

/// The shortest of the tried durations whose quintic from (d, dv, da) to rest fits the limits;
/// when none does, the one that breaks them least (relative to the limit). A longer quintic is not
/// always gentler: a start acceleration away from rest is held for a share of the duration, so
/// the speed it reaches grows with the duration.
Settle settleDeviation(const scene::Robot& robot, const Eigen::VectorXd& d, const Eigen::VectorXd& dv,
                       const Eigen::VectorXd& da) {
  Settle best;
  double best_excess = std::numeric_limits<double>::infinity();
  double D = kMinSettleDuration;
  for (int attempt = 0; attempt < kSettleAttempts; ++attempt, D *= 1.5) {
    double excess = 0.0;  // largest peak / allowed over the joints
    for (int j = 0; j < robot.dof(); ++j) {
      const tr::PiecewisePolynomial p({0.0, D}, {quinticToRest(d[j], dv[j], da[j], D)});
      excess = std::max({excess, p.maxAbsDerivative(1) / (kHeadroomShare * robot.velocity[j]),
                         p.maxAbsDerivative(2) / (kHeadroomShare * robot.acceleration[j])});
    }
    if (excess <= 1.0) return {D, true};
    if (excess < best_excess) {
      best_excess = excess;
      best.duration = D;
    }
  }
  return best;
}

void check(bool ok, const std::string& what, double value) {
  if (!ok) throw Error("reactive option " + what + ": " + formatValue(value));
}

}  // namespace

double defaultTriggerDistance(const scene::Scene& scene, const ReactiveOptions& ro) {
  const int r2 = ro.reacting_robot;
  if (r2 < 0 || r2 >= scene.robotCount()) {
    throw Error("reactive option reacting_robot: " + std::to_string(r2) + " is not a robot of '" + scene.source() +
                "'");
  }
  // Largest prismatic velocity and smallest prismatic acceleration limit of a robot.
  auto limits = [&](const scene::Robot& robot, double& v, double& a) {
    v = 0.0;
    a = std::numeric_limits<double>::infinity();
    for (int j = 0; j < robot.dof(); ++j) {
      if (!robot.chain.dofJoints()[static_cast<size_t>(j)].prismatic) continue;
      v = std::max(v, robot.velocity[j]);
      a = std::min(a, robot.acceleration[j]);
    }
  };
  double v2 = 0.0, a2 = 0.0;
  limits(scene.robots()[static_cast<size_t>(r2)], v2, a2);
  double v1 = 0.0;
  for (int k = 0; k < scene.robotCount(); ++k) {
    if (k == r2) continue;
    double v = 0.0, a = 0.0;
    limits(scene.robots()[static_cast<size_t>(k)], v, a);
    v1 = std::max(v1, v);
  }
  const double closing = v1 + v2;
  double d = scene.safetyDistance() + closing * (ro.control_period_s + ro.response_time_s);
  if (std::isfinite(a2) && a2 > 0.0) d += closing * closing / (2.0 * a2);
  return d;
}

ReactiveResult reactiveDeviation(const scene::Scene& scene, const scene::Problem& problem,
                                 const types::PlanOptions& options, const ReactiveOptions& ro) {
  // Any problem shaped for this scene is accepted (benchmarks make random ones); a mismatch
  // in robot or joint counts is rejected by profiledTrajectories() with the sizes named.
  if (problem.arms.size() != scene.robots().size()) {
    throw Error("reactive: problem '" + problem.name + "' has " + std::to_string(problem.arms.size()) +
                " arms, scene '" + scene.source() + "' has " + std::to_string(scene.robots().size()) + " robots");
  }
  if (ro.reacting_robot < 0 || ro.reacting_robot >= scene.robotCount() || scene.robotCount() < 2) {
    throw Error("reactive option reacting_robot: " + std::to_string(ro.reacting_robot) + " (scene '" + scene.source() +
                "' has " + std::to_string(scene.robotCount()) + " robots; the rule needs two)");
  }
  check(ro.control_period_s > 0.0 && std::isfinite(ro.control_period_s), "control_period_s", ro.control_period_s);
  check(ro.response_time_s > 0.0 && std::isfinite(ro.response_time_s), "response_time_s", ro.response_time_s);
  check(ro.clear_hysteresis_m >= 0.0, "clear_hysteresis_m", ro.clear_hysteresis_m);
  check(ro.return_gain > 0.0, "return_gain", ro.return_gain);
  check(ro.damping > 0.0, "damping", ro.damping);
  check(ro.max_settle_time_s >= 0.0, "max_settle_time_s", ro.max_settle_time_s);

  check(ro.trigger_distance_m >= 0.0 && std::isfinite(ro.trigger_distance_m), "trigger_distance_m",
        ro.trigger_distance_m);

  ReactiveResult result;
  const double trigger = ro.trigger_distance_m > 0.0             ? ro.trigger_distance_m
                         : scene.reactiveTriggerDistance() > 0.0 ? scene.reactiveTriggerDistance()
                                                                 : defaultTriggerDistance(scene, ro);
  if (trigger < scene.safetyDistance()) {
    throw Error("reactive trigger distance " + formatValue(trigger) + " m is below the safety distance " +
                formatValue(scene.safetyDistance()) + " m of '" + scene.source() + "'");
  }
  result.trigger_distance_m = trigger;
  const tr::RobotTrajectories reference = fixed_paths::profiledTrajectories(scene, problem, options.profile);
  const int r = ro.reacting_robot;
  const scene::Robot& robot = scene.robots()[static_cast<size_t>(r)];
  const int n = robot.dof();
  const tr::JointTrajectory& ref = reference[static_cast<size_t>(r)];
  double t_end = 0.0;
  for (const auto& t : reference) t_end = std::max(t_end, t.endTime());

  collision::CollisionWorld world(scene);
  collision::DistanceRequest request;
  request.self = false;
  request.obstacles = false;
  const double h = ro.control_period_s;
  kinematics::ForwardKinematicsResult fk = kinematics::makeForwardKinematicsResult(robot.chain);

  Eigen::VectorXd d = Eigen::VectorXd::Zero(n), dv = Eigen::VectorXd::Zero(n), da = Eigen::VectorXd::Zero(n);
  std::vector<double> knots{0.0};
  std::vector<std::vector<Eigen::VectorXd>> coefficients(static_cast<size_t>(n));
  bool deviating = false;
  bool last_zero = false;  // the last stored segment is an all-zero offset (extended instead of repeated)
  Eigen::Vector3d last_direction = Eigen::Vector3d::Zero();
  result.min_distance_m = std::numeric_limits<double>::infinity();
  Eigen::VectorXd q(scene.totalDof());
  tr::JointState js;
  Settle settle;
  double t = 0.0;
  for (;;) {
    if (ro.deadline.passed()) {
      result.certification.timed_out = true;
      result.certification.violation =
          types::timeLimitReason(ro.deadline, "the reactive simulation (at t = " + formatValue(t) + " s)");
      return result;
    }
    // Pose everything at t: the references, robot 2 offset by δ.
    for (int k = 0; k < scene.robotCount(); ++k) {
      reference[static_cast<size_t>(k)].evaluate(t, js);
      q.segment(scene.robots()[static_cast<size_t>(k)].offset, scene.robots()[static_cast<size_t>(k)].dof()) =
          js.positions;
    }
    ref.evaluate(t, js);
    const Eigen::VectorXd qr = js.positions + d;
    q.segment(robot.offset, n) = qr;
    // The closest pair between robot 2 and another robot (with more than two robots, the closest
    // pair of the whole scene may not involve robot 2: its points and link are not robot 2's).
    collision::PairDistance pair;
    for (int k = 0; k < scene.robotCount(); ++k) {
      if (k == r) continue;
      request.robots = (std::uint64_t{1} << r) | (std::uint64_t{1} << k);
      const collision::DistanceResult dist = world.distance(q, request);
      ++result.distance_queries;
      if (dist.robot_robot.distance < pair.distance) pair = dist.robot_robot;
    }
    result.min_distance_m = std::min(result.min_distance_m, pair.distance);
    const bool was = deviating;
    if (pair.distance < trigger)
      deviating = true;
    else if (pair.distance > trigger + ro.clear_hysteresis_m)
      deviating = false;
    if (deviating && !was) result.deviations.emplace_back(t, t);
    if (deviating) result.deviations.back().second = t + h;

    // Once the references are at rest and robot 2 is clear, the deviation settles to rest with a
    // quintic as soon as one fits the limits; until then the return below keeps running.
    if (t >= t_end && !deviating) {
      if (d.isZero(0.0) && dv.isZero(0.0) && da.isZero(0.0)) break;
      settle = settleDeviation(robot, d, dv, da);
      if (settle.fits) break;
    }
    if (t >= t_end + ro.max_settle_time_s) break;

    // Headroom the reference leaves over this control period and the next: δ's acceleration
    // ends this period at a_des and moves linearly from there through the next one, so a_des must
    // fit both (a cubic spline's acceleration peaks at its knots, inside a period).
    Eigen::VectorXd vroom(n), aroom(n);
    for (int j = 0; j < n; ++j) {
      vroom[j] = std::max(0.0, kHeadroomShare * (robot.velocity[j] - peakOver(ref.joint(j), 1, t, t + 2.0 * h)));
      aroom[j] = std::max(0.0, kHeadroomShare * (robot.acceleration[j] - peakOver(ref.joint(j), 2, t, t + 2.0 * h)));
    }
    Eigen::VectorXd v_des(n);
    if (deviating) {
      // Separating direction: from robot 1's nearest point to robot 2's (eq. 4.3's points).
      const bool self_is_a = pair.a.robot == r;
      const Eigen::Vector3d p_self = self_is_a ? pair.point_a : pair.point_b;
      const Eigen::Vector3d p_other = self_is_a ? pair.point_b : pair.point_a;
      Eigen::Vector3d dir = p_self - p_other;
      if (dir.norm() > kTinyDistance) {
        dir.normalize();
        last_direction = dir;
      } else if (last_direction.norm() > 0.0) {
        dir = last_direction;  // in contact: keep the last separating direction
      } else {
        world.setConfiguration(q);
        dir = world.tipPose(r).translation() - world.tipPose(self_is_a ? pair.b.robot : pair.a.robot).translation();
        dir = dir.norm() > kTinyDistance ? dir.normalized() : Eigen::Vector3d::UnitZ();
      }
      // Resolved rate at the nearest point: J_p θ̇ = v (damped least squares, eq. 5.3).
      const int link = self_is_a ? pair.a.link : pair.b.link;
      const int chain_link = robot.links[static_cast<size_t>(link)].chain_link;
      const int last_dof = robot.chain.links()[static_cast<size_t>(chain_link)].dof;
      kinematics::forwardKinematics(robot.chain, qr, fk);
      Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, n);
      for (int i = 0; i <= last_dof; ++i) {
        const kinematics::DofJoint& joint = robot.chain.dofJoints()[static_cast<size_t>(i)];
        const Eigen::Isometry3d frame = robot.base * fk.dof_frames[static_cast<size_t>(i)];
        const Eigen::Vector3d axis = frame.rotation() * joint.local_axis;
        J.col(i) = joint.prismatic ? axis : Eigen::Vector3d(axis.cross(p_self - frame.translation()));
      }
      const Eigen::Matrix3d JJt = J * J.transpose() + ro.damping * ro.damping * Eigen::Matrix3d::Identity();
      const Eigen::VectorXd rate = J.transpose() * JJt.ldlt().solve(dir);
      double s = std::numeric_limits<double>::infinity();
      for (int j = 0; j < n; ++j) {
        if (std::abs(rate[j]) > 0.0) s = std::min(s, vroom[j] / std::abs(rate[j]));
      }
      v_des = std::isfinite(s) ? Eigen::VectorXd(s * rate) : Eigen::VectorXd::Zero(n);
    } else {
      v_des = (-ro.return_gain * d).cwiseMax(-vroom).cwiseMin(vroom);
    }
    const Eigen::VectorXd a_des = ((v_des - dv) / ro.response_time_s).cwiseMax(-aroom).cwiseMin(aroom);
    const Eigen::VectorXd jerk = (a_des - da) / h;
    const bool zero = d.isZero(0.0) && dv.isZero(0.0) && da.isZero(0.0) && jerk.isZero(0.0);
    if (zero && last_zero) {
      knots.back() = t + h;
    } else {
      knots.push_back(t + h);
      for (int j = 0; j < n; ++j) {
        Eigen::VectorXd c(4);
        c << d[j], dv[j], 0.5 * da[j], jerk[j] / 6.0;
        coefficients[static_cast<size_t>(j)].push_back(std::move(c));
      }
    }
    last_zero = zero;
    d += dv * h + da * (h * h / 2.0) + jerk * (h * h * h / 6.0);
    dv += da * h + jerk * (h * h / 2.0);
    da += jerk * h;
    t += h;
  }

  // Settle δ to rest at 0 with the quintic found above (the references are at rest by now). When
  // the settle time ran out first, the quintic that breaks the limits least: certification then
  // reports the violation.
  if (!(d.isZero(0.0) && dv.isZero(0.0) && da.isZero(0.0))) {
    if (!settle.fits) settle = settleDeviation(robot, d, dv, da);
    const double D = settle.duration;
    knots.push_back(t + D);
    for (int j = 0; j < n; ++j) coefficients[static_cast<size_t>(j)].push_back(quinticToRest(d[j], dv[j], da[j], D));
  }

  // Robot 2's commanded trajectory: reference + δ (exact, on the union of the knots).
  result.trajectories = reference;
  if (knots.size() >= 2) {
    std::vector<tr::PiecewisePolynomial> joints;
    for (int j = 0; j < n; ++j) {
      const tr::PiecewisePolynomial offset(knots, coefficients[static_cast<size_t>(j)]);
      joints.push_back(sum(ref.joint(j), offset));
    }
    result.trajectories[static_cast<size_t>(r)] = tr::JointTrajectory(std::move(joints));
  }
  types::CertificationSettings certification = types::certificationFor(options);
  certification.deadline = ro.deadline;
  result.certification = certification::certifyTrajectories(world, result.trajectories, certification);
  return result;
}

types::PlanResult planReactive(const scene::Scene& scene, const scene::Problem& problem,
                               const types::PlanOptions& options, const ReactiveOptions& reactive) {
  const auto t0 = std::chrono::steady_clock::now();
  types::PlanResult plan;
  plan.scene = scene.name();
  plan.problem = problem.name;
  plan.profile = trajectory::profileTypeName(options.profile);
  for (const auto& robot : scene.robots()) plan.robot_names.push_back(robot.name);
  plan.report.strategy = types::strategyName(types::Strategy::Reactive);
  if (const std::string broken = types::problemToolOrientationViolation(scene, problem); !broken.empty()) {
    plan.status = types::PlanStatus::NoSolution;  // a start, knot or goal already breaks a tool tolerance
    plan.reason = broken;
    return plan;
  }
  ReactiveResult r = reactiveDeviation(scene, problem, options, reactive);  // checks reacting_robot first
  plan.report.method =
      "minimum-distance deviation of " + scene.robots()[static_cast<size_t>(reactive.reacting_robot)].name;
  const certification::CertificationResult& c = r.certification;
  plan.report.certified = c.certified;
  plan.report.min_clearance_m = c.min_clearance_m;
  plan.report.collision_checks = r.distance_queries + c.distance_queries;
  plan.report.method += " (trigger distance " + formatValue(r.trigger_distance_m) + " m), " +
                        std::to_string(r.deviations.size()) + " deviations";
  if (c.certified) {
    plan.status = types::PlanStatus::Solved;
    plan.trajectories = std::move(r.trajectories);
    types::fillTrajectoryMetrics(scene, plan.trajectories, plan.report, 0.02);
  } else if (c.timed_out) {
    plan.status = types::PlanStatus::Failed;
    plan.reason = c.violation;
  } else {
    plan.status = types::PlanStatus::Failed;
    plan.reason =
        "reactive deviation fails certification at t = " + formatValue(c.first_violation_time_s) + " s: " + c.violation;
  }
  plan.report.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

}  // namespace multiarm::planning::reactive
