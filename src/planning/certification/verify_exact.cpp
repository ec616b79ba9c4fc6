#include "multiarm/planning/certification/verify_exact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/planning/certification/certification.hpp"
#include "multiarm/planning/types/tool_orientation.hpp"

namespace multiarm::planning::certification {

namespace tr = multiarm::trajectory;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Step of the tool orientation check [s] (CertificationSettings' default).
constexpr double kOrientationStep_s = 1e-3;

/// Exact extremum of the order-th derivative of segment @p c over [0, T]: (value, time since the
/// segment's start) of its minimum (@p want_max false) or maximum.
std::pair<double, double> extremum(const Eigen::VectorXd& c, double T, int order, bool want_max) {
  const Eigen::VectorXd d = tr::poly::derivative(c, order);
  std::vector<double> at{0.0, T};
  if (d.size() > 1) {
    for (double x : tr::poly::realRootsIn(tr::poly::derivative(d, 1), 0.0, T)) at.push_back(x);
  }
  std::pair<double, double> best{d.size() ? tr::poly::evaluate(d, 0.0) : 0.0, 0.0};
  for (double x : at) {
    const double v = d.size() ? tr::poly::evaluate(d, x) : 0.0;
    if (want_max ? v > best.first : v < best.first) best = {v, x};
  }
  return best;
}

/// |order-th derivative| peak of segment c over [0, T]: (value, time since the segment's start).
std::pair<double, double> absolutePeak(const Eigen::VectorXd& c, double T, int order) {
  const auto hi = extremum(c, T, order, true), lo = extremum(c, T, order, false);
  return std::abs(hi.first) >= std::abs(lo.first) ? std::make_pair(std::abs(hi.first), hi.second)
                                                  : std::make_pair(std::abs(lo.first), lo.second);
}

void checkLimits(const scene::Robot& robot, const tr::JointTrajectory& traj, const VerificationSettings& settings,
                 bool check_jerk, TrajectoryVerification& out) {
  const double tol = settings.limit_tolerance;
  const bool has_acceleration = robot.acceleration.size() == robot.dof();
  const bool has_jerk = check_jerk && robot.jerk.size() == robot.dof();
  for (int j = 0; j < robot.dof(); ++j) {
    const tr::PiecewisePolynomial& p = traj.joint(j);
    for (int s = 0; s < p.segmentCount(); ++s) {
      const Eigen::VectorXd& c = p.coefficients(s);
      const double t0 = p.segmentStart(s), T = p.segmentDuration(s);
      const auto lo = extremum(c, T, 0, false), hi = extremum(c, T, 0, true);
      if (lo.first < robot.lower[j] - settings.position_tolerance) {
        out.position_limits.fail(
            jointViolation(robot, j, t0 + lo.second, "position below the lower limit", lo.first, robot.lower[j]));
      }
      if (hi.first > robot.upper[j] + settings.position_tolerance) {
        out.position_limits.fail(
            jointViolation(robot, j, t0 + hi.second, "position above the upper limit", hi.first, robot.upper[j]));
      }
      const auto v = absolutePeak(c, T, 1);
      if (v.first > robot.velocity[j] * (1.0 + tol)) {
        out.velocity_limits.fail(
            jointViolation(robot, j, t0 + v.second, "|velocity| exceeds the limit", v.first, robot.velocity[j]));
      }
      if (has_acceleration) {
        const auto a = absolutePeak(c, T, 2);
        if (a.first > robot.acceleration[j] * (1.0 + tol)) {
          out.acceleration_limits.fail(jointViolation(robot, j, t0 + a.second, "|acceleration| exceeds the limit",
                                                      a.first, robot.acceleration[j]));
        }
      }
      if (has_jerk) {
        const auto k = absolutePeak(c, T, 3);
        if (k.first > robot.jerk[j] * (1.0 + tol)) {
          out.jerk_limits.fail(
              jointViolation(robot, j, t0 + k.second, "|jerk| exceeds the limit", k.first, robot.jerk[j]));
        }
      }
    }
  }
}

void checkContinuity(const scene::Robot& robot, const tr::JointTrajectory& traj, double t_begin, double t_end,
                     const VerificationSettings& settings, CheckOutcome& out) {
  for (int j = 0; j < robot.dof(); ++j) {
    double at = 0.0;
    const std::string jump =
        continuityViolation(traj.joint(j), settings.position_tolerance, settings.limit_tolerance, at);
    if (!jump.empty()) {
      Violation v;
      v.robot = robot.name;
      v.joint = robot.jointNames()[static_cast<std::size_t>(j)];
      v.t = at;
      v.what = jump;
      out.fail(v);
    }
  }
  // A trajectory is held at its ends (clamped): it must be at rest where it starts after the
  // first robot or ends before the last.
  for (const auto& [t, before] : {std::make_pair(traj.startTime(), true), std::make_pair(traj.endTime(), false)}) {
    if (before ? !(t > t_begin) : !(t < t_end)) continue;
    for (int j = 0; j < robot.dof(); ++j) {
      const tr::PiecewisePolynomial& p = traj.joint(j);
      const int s = before ? 0 : p.segmentCount() - 1;
      const double x = before ? 0.0 : p.segmentDuration(s);
      const Eigen::VectorXd& c = p.coefficients(s);
      for (int order = 1; order <= 2; ++order) {
        const Eigen::VectorXd d = tr::poly::derivative(c, order);
        const double value = d.size() ? tr::poly::evaluate(d, x) : 0.0;
        if (std::abs(value) > 1e-9) {
          out.fail(jointViolation(robot, j, t,
                                  std::string(order == 1 ? "velocity" : "acceleration") +
                                      (before ? " not zero where the trajectory starts after another's start"
                                              : " not zero where the trajectory ends before another's end"),
                                  value, 0.0));
        }
      }
    }
  }
}

void checkSamples(const scene::Robot& robot, const tr::JointTrajectory& traj, const SampledTrajectory& s,
                  CheckOutcome& out) {
  tr::JointState state;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    traj.evaluate(s.t[k], state);
    const std::pair<const Eigen::VectorXd*, const Eigen::VectorXd*> rows[] = {
        {&s.positions[k], &state.positions},
        {&s.velocities[k], &state.velocities},
        {&s.accelerations[k], &state.accelerations}};
    static const char* names[] = {"position", "velocity", "acceleration"};
    for (int q = 0; q < 3; ++q) {
      for (int j = 0; j < robot.dof(); ++j) {
        const double a = (*rows[q].first)[j], b = (*rows[q].second)[j];
        if (std::abs(a - b) > 1e-9 * std::max(1.0, std::abs(b))) {
          out.fail(jointViolation(robot, j, s.t[k], std::string("sample ") + names[q] + " differs from the polynomial",
                                  a, b));
          break;
        }
      }
    }
  }
}

}  // namespace

TrajectoryVerification verifyExactTrajectories(const scene::Scene& scene, const tr::RobotTrajectories& trajectories,
                                               const VerificationSettings& settings, bool check_jerk,
                                               const std::vector<SampledTrajectory>* samples) {
  const std::size_t n = static_cast<std::size_t>(scene.robotCount());
  if (trajectories.size() != n) {
    throw Error("verifyExactTrajectories: " + std::to_string(trajectories.size()) + " trajectories for the " +
                std::to_string(n) + " robots of scene '" + scene.name() + "'");
  }
  for (std::size_t r = 0; r < n; ++r) {
    if (trajectories[r].dof() != scene.robots()[r].dof()) {
      throw Error("verifyExactTrajectories: robot '" + scene.robots()[r].name + "' has " +
                  std::to_string(scene.robots()[r].dof()) + " joints, its trajectory " +
                  std::to_string(trajectories[r].dof()));
    }
  }
  if (samples && samples->size() != n) throw Error("verifyExactTrajectories: samples of another robot count");
  const scene::Problem* problem = settings.problem ? &scene.problem(*settings.problem) : nullptr;
  TrajectoryVerification out;
  double t_begin = kInf, t_end = -kInf;
  for (const tr::JointTrajectory& t : trajectories) {
    t_begin = std::min(t_begin, t.startTime());
    t_end = std::max(t_end, t.endTime());
  }
  out.duration_s = t_end - t_begin;
  out.jerk_checked = check_jerk;
  out.samples_checked = samples != nullptr;
  for (std::size_t r = 0; r < n; ++r) {
    const scene::Robot& robot = scene.robots()[r];
    checkLimits(robot, trajectories[r], settings, check_jerk, out);
    checkContinuity(robot, trajectories[r], t_begin, t_end, settings, out.continuity);
    if (samples) checkSamples(robot, trajectories[r], (*samples)[r], out.samples_match);
    if (!problem) continue;
    const tr::JointState first = trajectories[r].evaluate(trajectories[r].startTime());
    const tr::JointState last = trajectories[r].evaluate(trajectories[r].endTime());
    const scene::ArmTask& task = problem->arms[r];
    for (int j = 0; j < robot.dof(); ++j) {
      if (std::abs(first.positions[j] - task.start[j]) > settings.endpoint_tolerance) {
        out.endpoints.fail(jointViolation(robot, j, trajectories[r].startTime(),
                                          "first position differs from the problem's start", first.positions[j],
                                          task.start[j]));
      }
      if (std::abs(last.positions[j] - task.goal[j]) > settings.endpoint_tolerance) {
        out.endpoints.fail(jointViolation(robot, j, trajectories[r].endTime(),
                                          "last position differs from the problem's goal", last.positions[j],
                                          task.goal[j]));
      }
    }
  }
  out.endpoints_checked = problem != nullptr;

  // Collision: the planner's certificate on the same polynomials. Limits and continuity are
  // checked above, each on its own; here only the collision stepping decides.
  collision::CollisionWorld world(scene);
  types::CertificationSettings certification;
  certification.limit_tolerance = kInf;
  certification.position_tolerance = kInf;
  const CertificationResult c = certifyTrajectories(world, trajectories, certification);
  out.collision.distance_queries = c.distance_queries;
  out.collision.segments_certified = c.time_steps;
  out.collision.min_clearance_m = c.min_clearance_m;
  if (!c.collision_free) {
    Violation v;
    v.t = c.first_violation_time_s;
    v.what = c.violation;
    out.collision.fail(v);
  }

  const types::ToolOrientationCheck orientation = types::checkToolOrientation(scene, trajectories, kOrientationStep_s);
  if (!orientation.ok) {
    Violation v;
    v.t = orientation.first_violation_time_s;
    v.what = orientation.violation;
    out.tool_orientation.fail(v);
  }
  for (const types::ToolOrientationStats& s : orientation.robots) {
    out.worst_tilt_deg.push_back(s.worst_tilt * 180.0 / M_PI);
    out.worst_yaw_deg.push_back(s.worst_yaw * 180.0 / M_PI);
  }
  out.ok = out.position_limits.ok() && out.velocity_limits.ok() && out.acceleration_limits.ok() &&
           out.jerk_limits.ok() && out.continuity.ok() && out.endpoints.ok() && out.collision.ok() &&
           out.tool_orientation.ok() && out.samples_match.ok();
  return out;
}

}  // namespace multiarm::planning::certification
